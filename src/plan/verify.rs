//! An independent check of a plan against its scenario (`cofre verify`).
//!
//! # What it trusts
//! Nothing the plan under test says. Every fact a check compares with is
//! derived from the scenario: the potential positions (re-derived by
//! Algorithm 1 or the layout), each UAV's start, the region, the sensing
//! range, the safety distance and the speed. The plan's own copies of those
//! facts, its moves, times, delays and summary are *claims*, each compared
//! with what was derived. The separation, the barrier and the certificate
//! are computed for the motion the plan describes (what would be flown if
//! it were loaded), against the scenario's safety distance, region and
//! range, with idle UAVs at their derived starts; a coordinate beyond any
//! valid one (4 × [`crate::plan::scenario::MAX_EXTENT`]) is replaced by the
//! derived value there, and fails its own check.
//!
//! A repair plan ([`crate::plan::repair`]) starts from where an earlier plan
//! left the fleet. That starting state is never read from the repair plan
//! itself: it is the final state of its *base* plans, each verified first
//! (the oldest against the scenario, every later one against the state the
//! previous left), passed as `bases`. The repair plan's recorded formation
//! must then equal that state minus its `failed` UAVs, and `failed` must be
//! non-empty and name UAVs of it. A plan with a `repair` block and no base
//! fails, saying the base is needed.
//!
//! # Tolerances
//! Coordinates, distances and times are compared with a relative tolerance
//! of [`TOLERANCE`] (plans are written with full `f64` precision, so an
//! honest plan matches to rounding). Barrier gaps shorter than
//! `TOLERANCE · D` are ignored. Separation is exact: a pair closer than the
//! safety distance by any amount fails.

use crate::barrier::potential_positions::{PotentialPosition, Spacing};
use crate::flight::motion::Trajectory;
use crate::flight::separation::separation;
use crate::geometry::{Point, Segment};
use crate::plan::report::{Check, CheckName, ClosestPair, Gap, Status, Verification};
use crate::plan::scenario::Outline;
use crate::plan::scenario::{Scenario, Uav, ranges_text};
use crate::plan::{Move, Plan};
use crate::solvers::Timing;
use std::collections::{HashMap, HashSet};

use crate::barrier::coverage::edge_gaps_mixed;
use crate::barrier::layout::LayoutKind;

/// Relative tolerance of the numeric comparisons (see the module docs).
pub const TOLERANCE: f64 = 1e-9;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TOLERANCE * (1.0 + a.abs().max(b.abs()))
}

fn close_point(a: Point, b: Point) -> bool {
    close(a.x, b.x) && close(a.y, b.y)
}

/// Lists at most a few items, then how many more.
fn some(items: &[String]) -> String {
    abbreviate(items, 5)
}

/// The first `shown` items, comma-separated, then `and N more`.
///
/// # Examples
/// ```
/// use cofre::plan::verify::abbreviate;
/// let items: Vec<String> = (1..=4).map(|i| format!("u{i}")).collect();
/// assert_eq!(abbreviate(&items, 2), "u1, u2 and 2 more");
/// ```
pub fn abbreviate(items: &[String], shown: usize) -> String {
    let more = items.len().saturating_sub(shown);
    let shown: Vec<&str> = items.iter().take(shown).map(String::as_str).collect();
    if more > 0 {
        format!("{} and {more} more", shown.join(", "))
    } else {
        shown.join(", ")
    }
}

fn check(name: CheckName, failures: Vec<String>, pass: String) -> Check {
    if failures.is_empty() {
        Check {
            name,
            status: Status::Pass,
            detail: pass,
        }
    } else {
        Check {
            name,
            status: Status::Fail,
            detail: format!("{} problem(s): {}", failures.len(), some(&failures)),
        }
    }
}

/// Verifies `plan` against `scenario` (see the module docs for what is
/// checked, what is trusted and with which tolerances). `bases` are the
/// plans a repair plan builds on, oldest first; empty for an ordinary plan.
///
/// # Examples
/// ```
/// use cofre::{plan::Plan, solvers::{Instance, Solver, Timing}, plan::verify::verify};
/// use cofre::plan::report::{CheckName, Status};
/// # use cofre::plan::generate::*;
/// let s = generate(&GenerateParams { width: 800.0, height: 800.0, sensing_range: 150.0,
///     uavs: None, seed: 2, safety_distance: 3.0, speed: 10.0, ..Default::default() }).unwrap();
/// let (positions, starts, field) = (s.positions(), s.starts(), s.field());
/// let instance = Instance { field: &field, starts: &starts, positions: &positions };
/// let plan = Plan::new(&s, &positions, "optimal", &Solver::Optimal.solve(&instance).unwrap(), Timing::SameSpeed);
/// let v = verify(&s, &plan, &[]);
/// assert_eq!(v.status(CheckName::Filled), Some(Status::Pass));
/// ```
pub fn verify(scenario: &Scenario, plan: &Plan, bases: &[Plan]) -> Verification {
    let mut fleet = scenario.uavs().to_vec();
    for (k, base) in bases.iter().enumerate() {
        let v = verify_from(scenario, base, &fleet, k > 0);
        if !v.passed {
            let which = if bases.len() == 1 {
                "the base plan".to_string()
            } else {
                format!("base plan {} of {}", k + 1, bases.len())
            };
            return Verification::from_checks(vec![Check {
                name: CheckName::Repair,
                status: Status::Fail,
                detail: format!("{which} does not verify (failed: {})", v.failed_names()),
            }]);
        }
        fleet = final_fleet(scenario, base, &fleet);
    }
    verify_from(scenario, plan, &fleet, !bases.is_empty())
}

/// The fleet as `plan` leaves it, given where it was when the plan began
/// (`start`, before any failure the plan records): failed UAVs gone, UAVs
/// that serve a position on it (the scenario's position, not the plan's
/// claim), the rest where they were.
///
/// The plan is assumed verified; unknown ids are skipped.
pub fn final_fleet(scenario: &Scenario, plan: &Plan, start: &[Uav]) -> Vec<Uav> {
    let positions = scenario.positions_spaced(&scenario.spacing_of(plan));
    let index: HashMap<String, usize> = (0..positions.len())
        .map(|i| (crate::barrier::potential_positions::position_id(i), i))
        .collect();
    let failed: HashSet<&str> = plan
        .repair
        .iter()
        .flat_map(|r| r.failed.iter().map(String::as_str))
        .collect();
    let to: HashMap<&str, Point> = plan
        .moves
        .iter()
        .filter_map(|m| {
            index
                .get(&m.position)
                .map(|&p| (m.uav.as_str(), positions[p].point))
        })
        .collect();
    start
        .iter()
        .filter(|u| !failed.contains(u.id.as_str()))
        .map(|u| match to.get(u.id.as_str()) {
            Some(p) => Uav {
                x: p.x,
                y: p.y,
                ..u.clone()
            },
            None => u.clone(),
        })
        .collect()
}

/// The `repair` check, and the fleet the plan's moves start from; `Err`
/// when the starting state cannot be known at all (then nothing else is
/// checked: every comparison would be against the wrong state).
fn repair_check(
    plan: &Plan,
    start: &[Uav],
    based: bool,
) -> Result<(Option<Check>, Vec<Uav>), Check> {
    let fail = |detail: String| Check {
        name: CheckName::Repair,
        status: Status::Fail,
        detail,
    };
    let Some(origin) = &plan.repair else {
        return if based {
            Err(fail(
                "base plans were given (--base), but this plan has no `repair` block".into(),
            ))
        } else {
            Ok((None, start.to_vec()))
        };
    };
    if !based {
        return Err(fail(
            "a repair plan starts where another plan left the fleet: give that plan with \
             --base BASE (repeat --base for chained repairs, oldest first)"
                .into(),
        ));
    }
    let place: HashMap<&str, Point> = start.iter().map(|u| (u.id.as_str(), u.start())).collect();
    let mut problems = Vec::new();
    if origin.failed.is_empty() {
        problems.push("`repair.failed` is empty: a repair needs a failed UAV".to_string());
    }
    let mut failed = HashSet::new();
    for id in &origin.failed {
        if !place.contains_key(id.as_str()) {
            problems.push(format!(
                "failed UAV \"{id}\" is not in the base plan's formation"
            ));
        } else if !failed.insert(id.as_str()) {
            problems.push(format!("failed UAV \"{id}\" is listed twice"));
        }
    }
    let mut listed = HashSet::new();
    for s in &origin.formation {
        let at = Point::new(s.at[0], s.at[1]);
        match place.get(s.uav.as_str()) {
            None => problems.push(format!("UAV \"{}\" is not in the base plan's fleet", s.uav)),
            Some(_) if failed.contains(s.uav.as_str()) => {
                problems.push(format!("UAV \"{}\" is listed as failed", s.uav))
            }
            Some(_) if !listed.insert(s.uav.as_str()) => {
                problems.push(format!("UAV \"{}\" is listed twice", s.uav))
            }
            Some(&p) if !close_point(at, p) => problems.push(format!(
                "UAV \"{}\" recorded at ({}, {}) but the base plan leaves it at ({}, {})",
                s.uav, at.x, at.y, p.x, p.y
            )),
            Some(_) => {}
        }
    }
    let survivors: Vec<Uav> = start
        .iter()
        .filter(|u| !failed.contains(u.id.as_str()))
        .cloned()
        .collect();
    let missing: Vec<String> = survivors
        .iter()
        .filter(|u| !listed.contains(u.id.as_str()))
        .map(|u| u.id.clone())
        .collect();
    if !missing.is_empty() {
        problems.push(format!(
            "{} surviving UAV(s) missing from `repair.formation`: {}",
            missing.len(),
            some(&missing)
        ));
    }
    let pass = format!(
        "repair of {} failed UAV(s) ({}) from the base plan's formation of {}",
        origin.failed.len(),
        some(&origin.failed),
        start.len()
    );
    Ok((Some(check(CheckName::Repair, problems, pass)), survivors))
}

/// The `ranges` check of a mixed fleet (see [`CheckName::Ranges`]): who
/// stands on a position sees at least what it needs (the largest spacing
/// of the edges it serves); the moves' and the summary's ranges are the
/// scenario's.
fn ranges_check(
    scenario: &Scenario,
    plan: &Plan,
    fleet: &[Uav],
    (spacing, positions): (&Spacing, &[PotentialPosition]),
) -> Check {
    let mut wrong = Vec::new();
    let by_id: HashMap<&str, &Uav> = fleet.iter().map(|u| (u.id.as_str(), u)).collect();
    let index: HashMap<String, usize> = (0..positions.len())
        .map(|i| (crate::barrier::potential_positions::position_id(i), i))
        .collect();
    let field = scenario.field();
    let mixed = scenario.mixed_ranges();
    for m in &plan.moves {
        let Some(u) = by_id.get(m.uav.as_str()) else {
            continue;
        };
        let range = scenario.range_of(u);
        let need = index
            .get(&m.position)
            .map_or(spacing.base, |&p| spacing.need(&positions[p]));
        if range < need {
            wrong.push(format!(
                "{} (range {} m) serves {}, whose neighbours stand {} m off",
                m.uav,
                crate::geometry::Num(range),
                m.position,
                crate::geometry::Num(need)
            ));
        }
        let copy = mixed.then_some(range);
        if m.sensing_range != copy {
            let shown = |r: Option<f64>| {
                r.map_or("absent".to_string(), |r| {
                    crate::geometry::Num(r).to_string()
                })
            };
            wrong.push(format!(
                "{}: sensing_range {} but the scenario's is {}{}",
                m.uav,
                shown(m.sensing_range),
                crate::geometry::Num(range),
                if copy.is_none() {
                    " (one range for the fleet: no copy)"
                } else {
                    ""
                }
            ));
        }
    }
    let serving: HashSet<&str> = plan.moves.iter().map(|m| m.uav.as_str()).collect();
    let truth = if mixed {
        crate::plan::RangeUse::tally(
            scenario,
            fleet.iter().map(|u| (u, serving.contains(u.id.as_str()))),
        )
    } else {
        Vec::new()
    };
    if plan.summary.ranges != truth {
        wrong.push(format!(
            "the summary's ranges {} but the plan's are {}",
            serde_json::to_string(&plan.summary.ranges).unwrap_or_default(),
            serde_json::to_string(&truth).unwrap_or_default()
        ));
    }
    let uses: Vec<String> = truth
        .iter()
        .map(|c| {
            format!(
                "{} of {} at {} m",
                c.serving,
                c.uavs,
                crate::geometry::Num(c.range)
            )
        })
        .collect();
    check(
        CheckName::Ranges,
        wrong,
        format!(
            "positions {} m apart{}, each served by a UAV seeing at least that far ({} serve)",
            crate::geometry::Num(spacing.base),
            if spacing.is_uniform() {
                String::new()
            } else {
                format!(
                    " ({} edge(s) otherwise: {})",
                    spacing.edges.len(),
                    spacing
                        .edges
                        .iter()
                        .map(|&(k, e, r)| format!(
                            "region {} edge {} at {} m",
                            field.sites[k].region.id,
                            e + 1,
                            crate::geometry::Num(r)
                        ))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            },
            uses.join(", ")
        ),
    )
}

/// The plan's copies of scenario facts, and its delays against its times.
fn scenario_check(scenario: &Scenario, plan: &Plan) -> Check {
    let mut wrong = Vec::new();
    let (region, regions) = scenario.resolved_outlines();
    if (&plan.region, &plan.regions) != (&region, &regions) {
        let shown = |r: &Option<Outline>, rs: &Option<Vec<Outline>>| {
            serde_json::to_string(&(r, rs)).unwrap_or_default()
        };
        wrong.push(format!(
            "regions {} but the scenario's are {}",
            shown(&plan.region, &plan.regions),
            shown(&region, &regions)
        ));
    }
    for (field, claimed, truth) in [
        (
            "sensing_range",
            plan.sensing_range,
            scenario.sensing_range(),
        ),
        (
            "safety_distance",
            plan.safety_distance,
            scenario.safety_distance(),
        ),
        ("speed", plan.speed, scenario.speed()),
    ] {
        if !close(claimed, truth) {
            wrong.push(format!("{field} {claimed} but the scenario's is {truth}"));
        }
    }
    let frames_agree = match (&plan.frame, &scenario.frame()) {
        (None, None) => true,
        // Derived from the same regions by the same arithmetic: equal to
        // within a micrometre (1e-11°), not the relative tolerance, which
        // would let a plan shift its frame by decimetres.
        (Some(a), Some(b)) => {
            (a.longitude - b.longitude).abs() <= 1e-11
                && (a.latitude - b.latitude).abs() <= 1e-11
                && (a.height - b.height).abs() <= 1e-6
        }
        _ => false,
    };
    if !frames_agree {
        let shown = |f: &Option<crate::geometry::frame::GeoFrame>| {
            serde_json::to_string(f).unwrap_or_default()
        };
        wrong.push(format!(
            "frame {} but the scenario's is {}",
            shown(&plan.frame),
            shown(&scenario.frame())
        ));
    }
    let (claimed, truth) = (
        plan.altitude.unwrap_or(0.0),
        scenario.altitude().unwrap_or(0.0),
    );
    if !close(claimed, truth) {
        wrong.push(format!("altitude {claimed} but the scenario's is {truth}"));
    }
    let classes = scenario.range_classes();
    let mixed = scenario.mixed_ranges();
    // Longest first: found by bisection (a plan may list many claims).
    let is_class = |r: f64| classes.binary_search_by(|c| r.total_cmp(c)).is_ok();
    match plan.spacing {
        None if mixed => wrong.push(format!(
            "no spacing, but the fleet's ranges are mixed ({})",
            ranges_text(&classes)
        )),
        Some(s) if mixed && !is_class(s) => wrong.push(format!(
            "spacing {} is not one of the fleet's ranges ({})",
            crate::geometry::Num(s),
            ranges_text(&classes)
        )),
        Some(s) if !mixed => wrong.push(format!(
            "spacing {} but the fleet has one range, {} (a one-range plan records none)",
            crate::geometry::Num(s),
            scenario.sensing_range()
        )),
        _ => {}
    }
    // Edge spacings: each names an edge of the scenario, once, at another
    // of the fleet's ranges; a one-range fleet has none.
    let field = scenario.field();
    let edges_of: HashMap<&str, usize> = field
        .sites
        .iter()
        .map(|s| (s.region.id.as_str(), s.layout.edges.len()))
        .collect();
    let mut seen: HashSet<(&str, usize)> = HashSet::new();
    for claim in &plan.edge_spacings {
        let edges = edges_of.get(claim.region.as_str()).copied();
        let problem = if !mixed {
            Some("the fleet has one range".to_string())
        } else if edges.is_none_or(|n| !(1..=n).contains(&claim.edge)) {
            Some("no such edge in the scenario".to_string())
        } else if !is_class(claim.spacing) {
            Some(format!(
                "not one of the fleet's ranges ({})",
                ranges_text(&classes)
            ))
        } else if plan.spacing == Some(claim.spacing) {
            Some("the plan's own spacing".to_string())
        } else if !seen.insert((claim.region.as_str(), claim.edge)) {
            Some("given twice".to_string())
        } else {
            None
        };
        if let Some(why) = problem {
            wrong.push(format!(
                "edge spacing {} for region {:?} edge {}: {why}",
                crate::geometry::Num(claim.spacing),
                claim.region.chars().take(40).collect::<String>(),
                claim.edge
            ));
        }
    }
    if plan.timing.parse::<Timing>().is_err() {
        wrong.push(format!(
            "timing \"{}\" is not same-speed or synchronized",
            plan.timing
        ));
    }
    for m in &plan.moves {
        if !(m.delay.is_finite() && m.delay >= 0.0 && close(m.depart, m.delay)) {
            wrong.push(format!(
                "{}: delay {} but it departs at {}",
                m.uav, m.delay, m.depart
            ));
        }
    }
    check(
        CheckName::Scenario,
        wrong,
        "region, frame, altitude, range, safety distance, speed and timing model as in the scenario; delays match departures".into(),
    )
}

/// Verifies one plan from the fleet state `start` (`based`: the state comes
/// from base plans, so the plan must be a repair plan).
fn verify_from(scenario: &Scenario, plan: &Plan, start: &[Uav], based: bool) -> Verification {
    let mut checks = Vec::new();
    let (repair, fleet) = match repair_check(plan, start, based) {
        Ok(found) => found,
        Err(fatal) => return Verification::from_checks(vec![fatal]),
    };
    checks.extend(repair);
    checks.push(scenario_check(scenario, plan));

    let spacing = scenario.spacing_of(plan);
    let positions = scenario.positions_spaced(&spacing);
    let mut wrong = Vec::new();
    if plan.positions.len() != positions.len() {
        wrong.push(format!(
            "{} positions listed, the scenario gives {}",
            plan.positions.len(),
            positions.len()
        ));
    }
    let field = scenario.field();
    for (i, (listed, p)) in plan.positions.iter().zip(&positions).enumerate() {
        let region = &field.sites[p.region()].region.id;
        if listed.id != crate::barrier::potential_positions::position_id(i)
            || !close_point(Point::new(listed.x, listed.y), p.point)
            || listed.barriers != p.barriers()
            || listed.region.as_ref().is_some_and(|r| r != region)
            || listed.edge.is_some_and(|e| e != p.origins[0].edge + 1)
        {
            wrong.push(format!("{} at ({}, {})", listed.id, listed.x, listed.y));
        }
    }
    checks.push(check(
        CheckName::Positions,
        wrong,
        format!("{} positions, as the scenario gives", positions.len()),
    ));

    // Facts by id, from the scenario alone.
    let position_at: HashMap<String, Point> = positions
        .iter()
        .enumerate()
        .map(|(i, p)| (crate::barrier::potential_positions::position_id(i), p.point))
        .collect();
    let start_of: HashMap<&str, Point> = fleet.iter().map(|u| (u.id.as_str(), u.start())).collect();
    let speed_of: HashMap<&str, f64> = fleet
        .iter()
        .map(|u| (u.id.as_str(), scenario.speed_of(u)))
        .collect();
    // A move of an unknown UAV (which fails the uavs check) is held to the
    // scenario's speed.
    let own_speed = |m: &Move| {
        speed_of
            .get(m.uav.as_str())
            .copied()
            .unwrap_or(scenario.speed())
    };

    // Filled exactly once, and `unfilled` lists the rest.
    let mut hosts: HashMap<&str, usize> = HashMap::new();
    let mut filled = Vec::new();
    for m in &plan.moves {
        if position_at.contains_key(m.position.as_str()) {
            *hosts.entry(m.position.as_str()).or_default() += 1;
        } else {
            filled.push(format!("{} → unknown position {}", m.uav, m.position));
        }
    }
    let mut empty = Vec::new();
    for i in 0..positions.len() {
        let id = crate::barrier::potential_positions::position_id(i);
        match hosts.get(id.as_str()).copied().unwrap_or(0) {
            0 => empty.push(id),
            1 => {}
            k => filled.push(format!("{id} hosts {k} UAVs")),
        }
    }
    // Per region: its positions and how many host a UAV, for the summary.
    let region_truth: Vec<(String, usize, usize)> = field
        .sites
        .iter()
        .enumerate()
        .map(|(k, site)| {
            let mine: Vec<usize> = (0..positions.len())
                .filter(|&i| positions[i].region() == k)
                .collect();
            let filled = mine
                .iter()
                .filter(|&&i| {
                    let id = crate::barrier::potential_positions::position_id(i);
                    hosts.get(id.as_str()).is_some_and(|&c| c >= 1)
                })
                .count();
            (site.region.id.clone(), mine.len(), filled)
        })
        .collect();
    let listed_empty: HashSet<&str> = plan.unfilled.iter().map(String::as_str).collect();
    if listed_empty.len() != plan.unfilled.len()
        || listed_empty != empty.iter().map(String::as_str).collect()
    {
        filled.push(format!(
            "`unfilled` lists {} but {} are empty",
            if plan.unfilled.is_empty() {
                "none".to_string()
            } else {
                some(&plan.unfilled)
            },
            if empty.is_empty() {
                "none".to_string()
            } else {
                some(&empty)
            }
        ));
    }
    // Short-handed: no complete assignment exists. Needs are thresholds,
    // so one does exactly when, for every need `t`, the positions needing
    // at least `t` are no more than the UAVs seeing at least `t` (Hall's
    // condition on nested neighbourhoods); with one range, when there are
    // fewer UAVs than positions.
    let mut needs: Vec<f64> = positions.iter().map(|p| spacing.need(p)).collect();
    needs.sort_by(|a, b| b.total_cmp(a));
    let mut ranges: Vec<f64> = fleet.iter().map(|u| scenario.range_of(u)).collect();
    ranges.sort_by(|a, b| b.total_cmp(a));
    let able = ranges
        .iter()
        .filter(|&&r| r >= needs.last().copied().unwrap_or(0.0))
        .count();
    let mut seeing = 0;
    let mut lacking = false;
    for (k, &t) in needs.iter().enumerate() {
        while seeing < ranges.len() && ranges[seeing] >= t {
            seeing += 1;
        }
        lacking |= seeing < k + 1;
    }
    let short_handed = plan.repair.is_some() && lacking;
    let empties: Vec<String> = empty.iter().map(|e| format!("{e} empty")).collect();
    checks.push(
        if short_handed && filled.is_empty() && !empties.is_empty() {
            // After a failure with no spare, positions must stay empty; the
            // certificate below decides whether the barrier holds.
            Check {
                name: CheckName::Filled,
                status: Status::Info,
                detail: format!(
                    "{} for {} positions after the failure: {}",
                    if able >= positions.len() {
                        format!(
                            "{} UAVs, too few of them seeing as far as the positions need,",
                            fleet.len()
                        )
                    } else if able == fleet.len() {
                        format!("{able} UAVs")
                    } else {
                        format!("{able} (of {}) able UAVs", fleet.len())
                    },
                    positions.len(),
                    some(&empties)
                ),
            }
        } else {
            let mut all = filled;
            all.extend(empties);
            check(
                CheckName::Filled,
                all,
                format!(
                    "every one of {} positions hosts exactly one UAV",
                    positions.len()
                ),
            )
        },
    );

    // Every UAV of the fleet exactly once, none unknown.
    let mut seen: HashMap<&str, usize> = HashMap::new();
    for id in plan
        .moves
        .iter()
        .map(|m| m.uav.as_str())
        .chain(plan.idle.iter().map(String::as_str))
        .chain(plan.unassigned.iter().map(String::as_str))
    {
        *seen.entry(id).or_default() += 1;
    }
    let mut uavs = Vec::new();
    for (id, count) in &seen {
        if !start_of.contains_key(id) {
            uavs.push(format!("unknown UAV {id}"));
        } else if *count > 1 {
            uavs.push(format!("{id} listed {count} times"));
        }
    }
    uavs.sort();
    let absent: Vec<String> = fleet
        .iter()
        .filter(|u| !seen.contains_key(u.id.as_str()))
        .map(|u| u.id.clone())
        .collect();
    if !absent.is_empty() {
        uavs.push(format!(
            "{} UAV(s) of the fleet in no move, `idle` or `unassigned`: {}",
            absent.len(),
            some(&absent)
        ));
    }
    checks.push(check(
        CheckName::Uavs,
        uavs,
        format!(
            "{} moves; each of the {} UAVs listed exactly once",
            plan.moves.len(),
            fleet.len()
        ),
    ));

    // Each move as the scenario says it must be: from the UAV's start to
    // its position (the plan's claims where an id is unknown; those fail).
    let derived = |m: &Move| -> (Point, Point) {
        let from = start_of.get(m.uav.as_str()).copied().unwrap_or(m.from);
        let to = position_at
            .get(m.position.as_str())
            .copied()
            .unwrap_or(m.to);
        (from, to)
    };
    // Each move as the plan describes it (see the module docs).
    let sane = |claimed: Point, truth: Point| {
        let bound = 4.0 * crate::plan::scenario::MAX_EXTENT;
        if claimed.x.abs() <= bound && claimed.y.abs() <= bound {
            claimed
        } else {
            truth
        }
    };
    let motion = |m: &Move| -> (Point, Point) {
        let (from, to) = derived(m);
        (sane(m.from, from), sane(m.to, to))
    };
    let (mut starts, mut targets, mut distances, mut timing) = (vec![], vec![], vec![], vec![]);
    let mut fastest = 0.0f64;
    let mut fastest_vertical = 0.0f64;
    let mut heights: Vec<f64> = Vec::new();
    let altitude = scenario.altitude().unwrap_or(0.0);
    let model: Option<Timing> = plan.timing.parse().ok();
    let longest = plan
        .moves
        .iter()
        .map(|m| {
            let (a, b) = derived(m);
            a.distance(b)
        })
        .fold(0.0, f64::max);
    let latest = plan
        .moves
        .iter()
        .map(|m| {
            let (a, b) = derived(m);
            a.distance(b) / own_speed(m)
        })
        .fold(0.0, f64::max);
    for m in &plan.moves {
        let (from, to) = derived(m);
        if let Some(&s) = start_of.get(m.uav.as_str())
            && !close_point(m.from, s)
        {
            starts.push(format!(
                "{} from ({}, {}) but starts at ({}, {})",
                m.uav, m.from.x, m.from.y, s.x, s.y
            ));
        }
        if let Some(&p) = position_at.get(m.position.as_str())
            && !close_point(m.to, p)
        {
            targets.push(format!(
                "{} to ({}, {}) but {} is at ({}, {})",
                m.uav, m.to.x, m.to.y, m.position, p.x, p.y
            ));
        }
        let length = from.distance(to);
        if !close(length, m.distance) {
            distances.push(format!(
                "{}: distance {} but the move is {length} m",
                m.uav, m.distance
            ));
        }
        let flight = m.arrive - m.depart;
        if !(m.depart >= 0.0 && m.depart.is_finite() && m.arrive.is_finite() && flight >= 0.0) {
            timing.push(format!(
                "{}: depart {} arrive {}",
                m.uav, m.depart, m.arrive
            ));
            continue;
        }
        // A move on a layer: its shape, its vertical speed, and its climb
        // and descent in the flight time.
        let mut climbs = 0.0;
        if let Some(w) = &m.waypoints {
            match crate::plan::layer_of(w, m.from, m.to, m.depart, m.arrive, altitude) {
                Ok((h, c)) => {
                    let vertical = h.abs() / c;
                    fastest_vertical = fastest_vertical.max(vertical);
                    if vertical > scenario.vertical_speed() * (1.0 + TOLERANCE) {
                        timing.push(format!(
                            "{}: climbs at {vertical:.3} m/s, above the limit {}",
                            m.uav,
                            scenario.vertical_speed()
                        ));
                    }
                    climbs = 2.0 * c;
                    heights.push(h);
                }
                Err(e) => {
                    timing.push(format!("{}: {e}", m.uav));
                    continue;
                }
            }
        }
        let flight = flight - climbs;
        let expected = match model {
            Some(Timing::SameSpeed) => Some(length / own_speed(m)),
            Some(Timing::Synchronized) => Some(latest),
            None => None,
        };
        if let Some(e) = expected
            && !close(flight, e)
        {
            timing.push(format!(
                "{}: flies {flight} s, but {} timing gives {e} s",
                m.uav, plan.timing
            ));
        }
        if length > 0.0 {
            let speed = if flight > 0.0 {
                length / flight
            } else {
                f64::INFINITY
            };
            fastest = fastest.max(speed);
            if speed > own_speed(m) * (1.0 + TOLERANCE) {
                timing.push(format!(
                    "{}: {} m/s above the limit {}",
                    m.uav,
                    crate::geometry::Num(speed),
                    own_speed(m)
                ));
            }
        }
    }
    checks.push(check(
        CheckName::Starts,
        starts,
        "every move starts where its UAV is".into(),
    ));
    checks.push(check(
        CheckName::Targets,
        targets,
        "every move ends on its position".into(),
    ));
    checks.push(check(
        CheckName::Distances,
        distances,
        "every distance matches its move".into(),
    ));
    // The layers: distinct heights (to the tolerance).
    heights.sort_by(f64::total_cmp);
    heights.dedup_by(|a, b| close(*a, *b));
    let layers = heights.len();
    checks.push(check(
        CheckName::Timing,
        timing,
        if layers == 0 {
            format!(
                "{} timing; fastest flight {fastest:.3} m/s, limit {}",
                plan.timing,
                scenario.fastest()
            )
        } else {
            format!(
                "{} timing; fastest flight {fastest:.3} m/s, limit {}; fastest climb {fastest_vertical:.3} m/s, limit {}; every layered move ends at the formation altitude",
                plan.timing,
                scenario.fastest(),
                scenario.vertical_speed()
            )
        },
    ));

    // The paper's criterion, reported.
    let segments: Vec<Segment> = plan
        .moves
        .iter()
        .map(|m| {
            let (a, b) = motion(m);
            Segment::new(a, b)
        })
        .collect();
    let counts = crate::flight::crossings::count_intersections(&segments);
    checks.push(Check {
        name: CheckName::Crossings,
        status: Status::Info,
        detail: format!(
            "{} proper crossings, {} touching (the paper's criterion; safety is checked in time below)",
            counts.crossings, counts.touching
        ),
    });
    if layers > 0 {
        let shown: Vec<String> = heights.iter().map(|h| format!("{h:.3} m")).collect();
        checks.push(Check {
            name: CheckName::Layers,
            status: Status::Info,
            detail: format!(
                "{} move(s) on {layers} transit layer(s) above the formation plane ({}); their safety is checked in 3-D below",
                plan.moves.iter().filter(|m| m.waypoints.is_some()).count(),
                some(&shown)
            ),
        });
    }

    // Separation in time, idle and unassigned UAVs included.
    let moved: HashSet<&str> = plan.moves.iter().map(|m| m.uav.as_str()).collect();
    let mut ids = Vec::new();
    let mut flights = Vec::new();
    for m in &plan.moves {
        let (from, to) = motion(m);
        ids.push(m.uav.clone());
        let mut flight = Trajectory::planar(from, to, m.depart, m.arrive);
        if let Some(Ok((layer, climb))) = m
            .waypoints
            .as_deref()
            .map(|w| crate::plan::layer_of(w, m.from, m.to, m.depart, m.arrive, altitude))
        {
            flight.layer = layer;
            flight.climb = climb;
        }
        flights.push(flight);
    }
    for u in &fleet {
        if !moved.contains(u.id.as_str()) {
            ids.push(u.id.clone());
            flights.push(Trajectory::stationary(u.start()));
        }
    }
    // Times that failed the timing check cannot be flown; the separation
    // is then computed with them clamped into a valid order.
    for t in &mut flights {
        if !(t.depart.is_finite() && t.depart >= 0.0) {
            t.depart = 0.0;
        }
        if !(t.arrive.is_finite() && t.arrive >= t.depart) {
            t.arrive = t.depart;
        }
    }
    let report = separation(&flights, scenario.safety_distance());
    let pair = |e: &crate::flight::separation::Encounter| ClosestPair {
        first: ids[e.first].clone(),
        second: ids[e.second].clone(),
        distance: e.distance,
        time: e.time,
    };
    let closest = report.closest.as_ref().map(pair);
    let conflicts: Vec<ClosestPair> = report.conflicts.iter().map(pair).collect();
    checks.push(match &closest {
        Some(c) if report.conflict_count > 0 => Check {
            name: CheckName::Separation,
            status: Status::Fail,
            detail: format!(
                "{} pair(s) closer than {} m; closest {} and {} at {:.4} m, t = {:.3} s",
                report.conflict_count,
                scenario.safety_distance(),
                c.first,
                c.second,
                c.distance,
                c.time
            ),
        },
        Some(c) => Check {
            name: CheckName::Separation,
            status: Status::Pass,
            detail: format!(
                "closest {} and {} at {:.4} m (t = {:.3} s), safety {} m",
                c.first,
                c.second,
                c.distance,
                c.time,
                scenario.safety_distance()
            ),
        },
        None => Check {
            name: CheckName::Separation,
            status: Status::Pass,
            detail: "fewer than two UAVs".into(),
        },
    });

    // The barrier: disks at every UAV's final location cover every layout
    // edge of every region.
    let finals: Vec<Point> = flights.iter().map(|t| t.to).collect();
    // Each UAV's own range, from the scenario (an unknown id's: the
    // scenario's range).
    let range_of_id: HashMap<&str, f64> = fleet
        .iter()
        .map(|u| (u.id.as_str(), scenario.range_of(u)))
        .collect();
    let own_range = |id: &str| -> f64 {
        range_of_id
            .get(id)
            .copied()
            .unwrap_or(scenario.sensing_range())
    };
    let final_ranges: Vec<f64> = ids.iter().map(|id| own_range(id)).collect();
    // A mixed fleet's ranges, and range claims a one-range plan must not make.
    if scenario.mixed_ranges()
        || !plan.summary.ranges.is_empty()
        || plan.moves.iter().any(|m| m.sensing_range.is_some())
    {
        checks.push(ranges_check(scenario, plan, &fleet, (&spacing, &positions)));
    }
    let paper = field.sites.len() == 1
        && field.sites[0].layout.kind == LayoutKind::Diagonals
        && field.sites[0].region.is_rectangle();
    let mut gaps = Vec::new();
    for site in &field.sites {
        for (k, edge) in site.layout.edges.iter().enumerate() {
            for (from, to) in edge_gaps_mixed(edge, &finals, &final_ranges) {
                gaps.push(Gap {
                    region: site.region.id.clone(),
                    barrier: k + 1,
                    from,
                    to,
                });
            }
        }
    }
    let gap_text: Vec<String> = gaps
        .iter()
        .map(|g| {
            if paper {
                format!(
                    "L{} uncovered from {:.3} to {:.3} m",
                    g.barrier, g.from, g.to
                )
            } else {
                format!(
                    "region {} edge {} uncovered from {:.3} to {:.3} m",
                    g.region, g.barrier, g.from, g.to
                )
            }
        })
        .collect();
    let radius_text = if scenario.mixed_ranges() {
        format!(
            "each its UAV's range: {} m",
            ranges_text(&scenario.range_classes())
        )
    } else {
        format!("r = {} m", scenario.sensing_range())
    };
    checks.push(check(
        CheckName::Barrier,
        gap_text,
        if paper {
            format!(
                "both diagonals covered by the {} sensing disks ({radius_text})",
                finals.len(),
            )
        } else {
            format!(
                "every layout edge of {} region(s) covered by the {} sensing disks ({radius_text})",
                field.sites.len(),
                finals.len(),
            )
        },
    ));

    // The certificates: the formation is where the moves end.
    let formation: Vec<Point> = plan.moves.iter().map(|m| motion(m).1).collect();
    let radii: Vec<f64> = plan
        .moves
        .iter()
        .map(|m| own_range(&m.uav) * (1.0 + crate::barrier::certificate::SENSING_TOLERANCE))
        .collect();
    let certificates = certificate_check(field, &formation, &radii, &mut checks);

    let mut v = Verification {
        passed: true,
        checks,
        closest,
        conflicts,
        conflict_count: report.conflict_count,
        gaps,
        certificate: (certificates.len() == 1).then(|| certificates[0].clone()),
        certificates,
        failures: None,
        layers,
    };
    let goals: Vec<Point> = positions.iter().map(|p| p.point).collect();
    let claims = Truth {
        segments: &segments,
        empty: &empty,
        longest,
        regions: &region_truth,
        goals: &goals,
        safety: scenario.safety_distance(),
    };
    let summary = summary_check(plan, &v, &claims);
    v.checks.push(summary);
    v.passed = v.checks.iter().all(|c| c.status != Status::Fail);
    v
}

/// The plan's summary against what was derived: the headline numbers must
/// match, and no verdict may claim better than the truth (a `false` that
/// is true passes: plans from before a field existed read it as `false`).
/// What the summary is checked against, all derived from the scenario and
/// the verified moves.
struct Truth<'a> {
    segments: &'a [Segment],
    empty: &'a [String],
    longest: f64,
    /// Per region: id, positions, filled.
    regions: &'a [(String, usize, usize)],
    /// The scenario's positions.
    goals: &'a [Point],
    safety: f64,
}

fn summary_check(plan: &Plan, v: &Verification, truth: &Truth<'_>) -> Check {
    let (segments, empty, longest) = (truth.segments, truth.empty, truth.longest);
    let s = &plan.summary;
    let mut wrong = Vec::new();
    let total: f64 = segments.iter().map(|g| g.length()).sum();
    let makespan = plan.moves.iter().map(|m| m.arrive).fold(0.0, f64::max);
    for (field, claimed, truth) in [
        ("total_distance", s.total_distance, total),
        ("max_distance", s.max_distance, longest),
        ("makespan", s.makespan, makespan),
    ] {
        if !close(claimed, truth) {
            wrong.push(format!("{field} {claimed} but the moves give {truth}"));
        }
    }
    let counts = crate::flight::crossings::count_intersections(segments);
    if (s.crossings, s.touching) != (counts.crossings, counts.touching) {
        wrong.push(format!(
            "{} crossings and {} touching claimed, {} and {} found",
            s.crossings, s.touching, counts.crossings, counts.touching
        ));
    }
    if s.complete != empty.is_empty() {
        wrong.push(format!(
            "complete: {} but {} position(s) are empty",
            s.complete,
            empty.len()
        ));
    }
    for (field, claimed, truth) in [
        ("safe", s.safe, v.passes(CheckName::Separation)),
        (
            "barrier_covered",
            s.barrier_covered,
            v.passes(CheckName::Barrier),
        ),
        ("certified", s.certified, v.passes(CheckName::Certificate)),
    ] {
        if claimed && !truth {
            wrong.push(format!("{field}: true, but it is not"));
        }
    }
    let delayed = plan.moves.iter().filter(|m| m.delay > 0.0).count();
    if s.delayed != delayed {
        wrong.push(format!("delayed: {} but {delayed} moves wait", s.delayed));
    }
    if let (Some(claimed), Some(c)) = (s.min_separation, &v.closest)
        && !close(claimed, c.distance)
    {
        wrong.push(format!(
            "min_separation {claimed} but the closest pair is {} m apart",
            c.distance
        ));
    }
    // Per region, when the summary lists them (plans from before regions
    // do not).
    if !s.regions.is_empty() {
        if s.regions.len() != truth.regions.len() {
            wrong.push(format!(
                "regions: {} listed, the scenario has {}",
                s.regions.len(),
                truth.regions.len()
            ));
        }
        for (k, (claimed, (id, count, filled))) in s.regions.iter().zip(truth.regions).enumerate() {
            let certified = v.certificates.get(k).is_some_and(|c| c.certified);
            if claimed.id != *id
                || claimed.positions != *count
                || claimed.filled != *filled
                || (claimed.certified && !certified)
            {
                wrong.push(format!(
                    "regions[{k}]: {:?} with {} positions, {} filled, certified {} claimed; the plan gives {id:?} with {count}, {filled}, {certified}",
                    claimed.id, claimed.positions, claimed.filled, claimed.certified
                ));
            }
        }
    }
    if s.layers != v.layers {
        wrong.push(format!(
            "layers: {} claimed, the moves use {}",
            s.layers, v.layers
        ));
    }
    // CAPT's guarantee, when claimed, must hold for these starts and goals.
    if s.capt_guarantee == Some(true) {
        let starts: Vec<Point> = plan.moves.iter().map(|m| m.from).collect();
        if !crate::solvers::capt::capt_condition(&starts, truth.goals, truth.safety) {
            wrong.push(
                "capt_guarantee: true, but the starts and positions are not all more than √2 × the safety distance apart".into(),
            );
        }
    }
    check(
        CheckName::Summary,
        wrong,
        "the summary's numbers and verdicts match what was verified".into(),
    )
}

/// The `certificate` check: the formation's exact penetration certificate,
/// one per region; the check passes when every region is certified.
fn certificate_check(
    field: &crate::barrier::Field,
    formation: &[Point],
    radii: &[f64],
    checks: &mut Vec<Check>,
) -> Vec<crate::barrier::certificate::Certificate> {
    let mut certificates = Vec::new();
    let mut problems = Vec::new();
    for site in &field.sites {
        match crate::barrier::certificate::certify_mixed(&site.region, formation, radii) {
            Ok(c) => certificates.push(c),
            Err(e) => problems.push(format!("region {}: {e}", site.region.id)),
        }
    }
    if !problems.is_empty() {
        checks.push(check(CheckName::Certificate, problems, String::new()));
        return certificates;
    }
    let describe = |c: &crate::barrier::certificate::Certificate| {
        crate::barrier::certificate::describe(c, formation.len())
    };
    let detail = if certificates.len() == 1 {
        describe(&certificates[0])
    } else {
        certificates
            .iter()
            .map(|c| format!("{}: {}", c.region, describe(c)))
            .collect::<Vec<_>>()
            .join("; ")
    };
    checks.push(Check {
        name: CheckName::Certificate,
        status: if certificates.iter().all(|c| c.certified) {
            Status::Pass
        } else {
            Status::Fail
        },
        detail,
    });
    certificates
}
