//! An independent check of a plan against its scenario. It shares nothing
//! with the planners but the geometry primitives and Algorithm 1: it
//! re-derives the positions, re-measures every move, re-times every flight,
//! checks every pair's closest approach, the barrier's coverage, and the
//! exact penetration certificate of the formation ([`crate::barrier::certificate`]).
//! A repair plan ([`crate::plan::repair`]) is checked against the formation it
//! records; positions it must leave empty for lack of UAVs are `INFO`.
//!
//! # Tolerances
//! Coordinates, distances and times are compared with a relative tolerance
//! of [`TOLERANCE`] (plans are written with full `f64` precision, so an
//! honest plan matches to rounding). Barrier gaps shorter than
//! `TOLERANCE · D` are ignored. Separation is exact: a pair closer than the
//! safety distance by any amount fails.

use crate::barrier::region::{Barrier, Region};
use crate::flight::motion::Trajectory;
use crate::flight::separation::separation;
use crate::geometry::{Point, Segment};
use crate::plan::Plan;
use crate::plan::scenario::Scenario;
use serde::Serialize;
use std::collections::{HashMap, HashSet};

/// Relative tolerance of the numeric comparisons (see the module docs).
pub const TOLERANCE: f64 = 1e-9;

/// The outcome of one check.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum Status {
    /// The plan keeps this property.
    Pass,
    /// It does not.
    Fail,
    /// Reported only (the paper's crossing criterion: flights in time may
    /// cross safely).
    Info,
}

/// One line of the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Check {
    /// Short name: `repair` (repair plans only), `positions`, `filled`,
    /// `uavs`, `starts`, `targets`, `distances`, `timing`, `crossings`,
    /// `separation`, `barrier`, `certificate`; `failures` when asked for.
    pub name: &'static str,
    /// Pass, fail or info.
    pub status: Status,
    /// The numbers, and the first offenders when it fails.
    pub detail: String,
}

/// The closest pair over the whole flight.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ClosestPair {
    /// One UAV id.
    pub first: String,
    /// The other.
    pub second: String,
    /// Their least distance, metres.
    pub distance: f64,
    /// When, seconds.
    pub time: f64,
}

/// A stretch of a barrier line no sensing disk covers.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Gap {
    /// 1 for L1, 2 for L2.
    pub barrier: u8,
    /// Arc length from the line's `S` corner where the gap starts, metres.
    pub from: f64,
    /// Where it ends.
    pub to: f64,
}

/// The whole report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Verification {
    /// True when no check failed.
    pub passed: bool,
    /// One entry per check, in a fixed order.
    pub checks: Vec<Check>,
    /// The closest approach of any two UAVs (idle ones included).
    pub closest: Option<ClosestPair>,
    /// Pairs closer than the safety distance: (first, second, distance, time).
    pub conflicts: Vec<ClosestPair>,
    /// Uncovered stretches of the diagonals.
    pub gaps: Vec<Gap>,
    /// The exact penetration certificate of the formation (the UAVs on
    /// positions), with a witness path when it fails.
    pub certificate: Option<crate::barrier::certificate::Certificate>,
    /// The failure analysis, when asked for (`cofre verify --failures K`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failures: Option<crate::barrier::failures::FailureReport>,
}

impl Verification {
    /// The status of the named check.
    pub fn status(&self, name: &str) -> Option<Status> {
        self.checks
            .iter()
            .find(|c| c.name == name)
            .map(|c| c.status)
    }

    /// One line per check: `PASS name: detail`.
    pub fn report(&self) -> String {
        let mut out = String::new();
        for c in &self.checks {
            let tag = match c.status {
                Status::Pass => "PASS",
                Status::Fail => "FAIL",
                Status::Info => "INFO",
            };
            out.push_str(&format!("{tag} {}: {}\n", c.name, c.detail));
        }
        out.push_str(if self.passed {
            "verified: every check passed\n"
        } else {
            "NOT verified: some check failed\n"
        });
        out
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TOLERANCE * (1.0 + a.abs().max(b.abs()))
}

fn close_point(a: [f64; 2], b: Point) -> bool {
    close(a[0], b.x) && close(a[1], b.y)
}

/// Lists at most a few items, then how many more.
fn some(items: &[String]) -> String {
    abbreviate(items, 5)
}

/// The first `shown` items, comma-separated, then `and N more`.
pub fn abbreviate(items: &[String], shown: usize) -> String {
    let more = items.len().saturating_sub(shown);
    let shown: Vec<&str> = items.iter().take(shown).map(String::as_str).collect();
    if more > 0 {
        format!("{} and {more} more", shown.join(", "))
    } else {
        shown.join(", ")
    }
}

fn check(name: &'static str, failures: Vec<String>, pass: String) -> Check {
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

/// The uncovered stretches of one diagonal, given disk centres and radius.
pub fn diagonal_gaps(
    region: &Region,
    barrier: Barrier,
    centres: &[Point],
    r: f64,
) -> Vec<(f64, f64)> {
    let d = region.diagonal_length();
    let (s, t) = (region.start(barrier), region.end(barrier));
    let dir = ((t.x - s.x) / d, (t.y - s.y) / d);
    let mut intervals: Vec<(f64, f64)> = centres
        .iter()
        .filter_map(|c| {
            let (ox, oy) = (c.x - s.x, c.y - s.y);
            let arc = ox * dir.0 + oy * dir.1;
            let h = (ox * dir.1 - oy * dir.0).abs();
            (h <= r).then(|| {
                let half = (r * r - h * h).sqrt();
                ((arc - half).max(0.0), (arc + half).min(d))
            })
        })
        .filter(|(a, b)| a <= b)
        .collect();
    intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
    let slack = TOLERANCE * d;
    let mut gaps = Vec::new();
    let mut covered = 0.0f64;
    for (a, b) in intervals {
        if a > covered + slack {
            gaps.push((covered, a));
        }
        covered = covered.max(b);
    }
    if covered < d - slack {
        gaps.push((covered, d));
    }
    gaps
}

/// Verifies `plan` against `scenario` (see the module docs for what is
/// checked and with which tolerances).
///
/// # Examples
/// ```
/// use cofre::{plan::{Plan, Timing}, solvers::{Instance, Solver}, plan::verify::verify};
/// # use cofre::plan::generate::*;
/// let s = generate(&GenerateParams { width: 800.0, height: 800.0, sensing_range: 150.0,
///     uavs: None, seed: 2, safety_distance: 3.0, speed: 10.0 }).unwrap();
/// let (positions, starts) = (s.positions(), s.starts());
/// let instance = Instance { region: s.region, starts: &starts, positions: &positions };
/// let plan = Plan::new(&s, &positions, "optimal", &Solver::Optimal.solve(&instance).unwrap(), Timing::SameSpeed);
/// let v = verify(&s, &plan);
/// assert_eq!(v.status("filled"), Some(cofre::plan::verify::Status::Pass));
/// ```
pub fn verify(scenario: &Scenario, plan: &Plan) -> Verification {
    let mut checks = Vec::new();
    // A repair plan starts from its recorded formation, not the scenario's
    // starts; a formation that does not fit the scenario fails here.
    let standing;
    let scenario = match crate::plan::repair::starting_scenario(scenario, plan) {
        Ok(s) => {
            if let Some(origin) = &plan.repair {
                checks.push(check(
                    "repair",
                    Vec::new(),
                    format!(
                        "repair of {} failed UAV(s) ({}) from a formation of {}",
                        origin.failed.len(),
                        some(&origin.failed),
                        origin.formation.len()
                    ),
                ));
            }
            standing = s;
            &standing
        }
        Err(e) => {
            checks.push(check("repair", vec![e.to_string()], String::new()));
            scenario
        }
    };
    let positions = scenario.positions();
    let mut wrong = Vec::new();
    if plan.positions.len() != positions.len() {
        wrong.push(format!(
            "{} positions listed, Algorithm 1 gives {}",
            plan.positions.len(),
            positions.len()
        ));
    }
    for (i, (listed, p)) in plan.positions.iter().zip(&positions).enumerate() {
        if listed.id != crate::barrier::potential_positions::position_id(i)
            || !close_point([listed.x, listed.y], p.point)
        {
            wrong.push(format!("{} at ({}, {})", listed.id, listed.x, listed.y));
        }
    }
    checks.push(check(
        "positions",
        wrong,
        format!("{} positions, as Algorithm 1 gives", positions.len()),
    ));

    let position_at: HashMap<&str, Point> = plan
        .positions
        .iter()
        .map(|p| (p.id.as_str(), Point::new(p.x, p.y)))
        .collect();
    let start_of: HashMap<&str, Point> = scenario
        .uavs
        .iter()
        .map(|u| (u.id.as_str(), u.start()))
        .collect();

    // Filled exactly once.
    let mut hosts: HashMap<&str, usize> = HashMap::new();
    let mut unknown_positions = Vec::new();
    for m in &plan.moves {
        if position_at.contains_key(m.position.as_str()) {
            *hosts.entry(m.position.as_str()).or_default() += 1;
        } else {
            unknown_positions.push(format!("{} → unknown position {}", m.uav, m.position));
        }
    }
    let mut filled = unknown_positions;
    for p in &plan.positions {
        match hosts.get(p.id.as_str()).copied().unwrap_or(0) {
            0 => filled.push(format!("{} empty", p.id)),
            1 => {}
            k => filled.push(format!("{} hosts {k} UAVs", p.id)),
        }
    }
    let short_handed = plan.repair.is_some() && scenario.uavs.len() < plan.positions.len();
    checks.push(if short_handed && !filled.is_empty() {
        // After a failure with no spare, positions must stay empty; the
        // certificate below decides whether the barrier holds.
        Check {
            name: "filled",
            status: Status::Info,
            detail: format!(
                "{} UAVs for {} positions after the failure: {}",
                scenario.uavs.len(),
                plan.positions.len(),
                some(&filled)
            ),
        }
    } else {
        check(
            "filled",
            filled,
            format!(
                "every one of {} positions hosts exactly one UAV",
                plan.positions.len()
            ),
        )
    });

    // UAVs used at most once, all known.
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
    checks.push(check(
        "uavs",
        uavs,
        format!("{} moves, each UAV at most once", plan.moves.len()),
    ));

    // Starts, targets, distances, timing.
    let (mut starts, mut targets, mut distances, mut timing) = (vec![], vec![], vec![], vec![]);
    let mut fastest = 0.0f64;
    for m in &plan.moves {
        if let Some(&s) = start_of.get(m.uav.as_str())
            && !close_point(m.from, s)
        {
            starts.push(format!(
                "{} from ({}, {}) but starts at ({}, {})",
                m.uav, m.from[0], m.from[1], s.x, s.y
            ));
        }
        if let Some(&p) = position_at.get(m.position.as_str())
            && !close_point(m.to, p)
        {
            targets.push(format!(
                "{} to ({}, {}) but {} is at ({}, {})",
                m.uav, m.to[0], m.to[1], m.position, p.x, p.y
            ));
        }
        let length = Point::new(m.from[0], m.from[1]).distance(Point::new(m.to[0], m.to[1]));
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
        } else if length > 0.0 {
            let speed = if flight > 0.0 {
                length / flight
            } else {
                f64::INFINITY
            };
            fastest = fastest.max(speed);
            if speed > plan.speed.min(scenario.speed) * (1.0 + TOLERANCE) {
                timing.push(format!(
                    "{}: {speed:.3} m/s above the limit {}",
                    m.uav, scenario.speed
                ));
            }
        }
    }
    checks.push(check(
        "starts",
        starts,
        "every move starts where its UAV is".into(),
    ));
    checks.push(check(
        "targets",
        targets,
        "every move ends on its position".into(),
    ));
    checks.push(check(
        "distances",
        distances,
        "every distance matches its move".into(),
    ));
    checks.push(check(
        "timing",
        timing,
        format!("fastest flight {fastest:.3} m/s, limit {}", scenario.speed),
    ));

    // The paper's criterion, reported.
    let segments: Vec<Segment> = plan.moves.iter().map(|m| m.segment()).collect();
    let counts = crate::flight::crossings::count_intersections(&scenario.region, &segments);
    checks.push(Check {
        name: "crossings",
        status: Status::Info,
        detail: format!("{} proper crossings, {} touching (the paper's criterion; safety is checked in time below)", counts.crossings, counts.touching),
    });

    // Separation in time, idle and unassigned UAVs included.
    let moved: HashSet<&str> = plan.moves.iter().map(|m| m.uav.as_str()).collect();
    let mut ids = Vec::new();
    let mut fleet = Vec::new();
    for m in &plan.moves {
        ids.push(m.uav.clone());
        fleet.push(m.trajectory());
    }
    for u in &scenario.uavs {
        if !moved.contains(u.id.as_str()) {
            ids.push(u.id.clone());
            fleet.push(Trajectory::stationary(u.start()));
        }
    }
    let report = separation(&fleet, scenario.safety_distance);
    let pair = |e: &crate::flight::separation::Encounter| ClosestPair {
        first: ids[e.first].clone(),
        second: ids[e.second].clone(),
        distance: e.distance,
        time: e.time,
    };
    let closest = report.closest.as_ref().map(pair);
    let conflicts: Vec<ClosestPair> = report.conflicts.iter().map(pair).collect();
    checks.push(match &closest {
        Some(c) if !conflicts.is_empty() => Check {
            name: "separation",
            status: Status::Fail,
            detail: format!(
                "{} pair(s) closer than {} m; closest {} and {} at {:.4} m, t = {:.3} s",
                conflicts.len(),
                scenario.safety_distance,
                c.first,
                c.second,
                c.distance,
                c.time
            ),
        },
        Some(c) => Check {
            name: "separation",
            status: Status::Pass,
            detail: format!(
                "closest {} and {} at {:.4} m (t = {:.3} s), safety {} m",
                c.first, c.second, c.distance, c.time, scenario.safety_distance
            ),
        },
        None => Check {
            name: "separation",
            status: Status::Pass,
            detail: "fewer than two UAVs".into(),
        },
    });

    // The barrier: disks at every UAV's final location.
    let finals: Vec<Point> = fleet.iter().map(|t| t.to).collect();
    let mut gaps = Vec::new();
    for b in Barrier::BOTH {
        for (from, to) in diagonal_gaps(&scenario.region, b, &finals, scenario.sensing_range) {
            gaps.push(Gap {
                barrier: b.number(),
                from,
                to,
            });
        }
    }
    let gap_text: Vec<String> = gaps
        .iter()
        .map(|g| {
            format!(
                "L{} uncovered from {:.3} to {:.3} m",
                g.barrier, g.from, g.to
            )
        })
        .collect();
    checks.push(check(
        "barrier",
        gap_text,
        format!(
            "both diagonals covered by the {} sensing disks (r = {} m)",
            finals.len(),
            scenario.sensing_range
        ),
    ));

    let certificate = certificate_check(scenario, plan, &mut checks);

    Verification {
        passed: checks.iter().all(|c| c.status != Status::Fail),
        checks,
        closest,
        conflicts,
        gaps,
        certificate,
        failures: None,
    }
}

/// The `certificate` check: the formation's exact penetration certificate.
fn certificate_check(
    scenario: &Scenario,
    plan: &Plan,
    checks: &mut Vec<Check>,
) -> Option<crate::barrier::certificate::Certificate> {
    let formation = plan.formation();
    let radius = scenario.sensing_range * (1.0 + crate::barrier::certificate::SENSING_TOLERANCE);
    match crate::barrier::certificate::certify(&scenario.region, &formation, radius) {
        Ok(c) => {
            checks.push(Check {
                name: "certificate",
                status: if c.certified {
                    Status::Pass
                } else {
                    Status::Fail
                },
                detail: crate::barrier::certificate::describe(&c, formation.len()),
            });
            Some(c)
        }
        Err(e) => {
            checks.push(check("certificate", vec![e.to_string()], String::new()));
            None
        }
    }
}
