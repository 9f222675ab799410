//! An independent check of a plan against its scenario (`cofre verify`).
//!
//! # What it trusts
//! Nothing the plan under test says. Every fact a check compares with is
//! derived from the scenario: the potential positions (re-derived by
//! Algorithm 1 or the layout), each UAV's start, the region, the sensing
//! range, the safety distance and the speed. The plan's own copies of those
//! facts, its moves, times, delays and summary are *claims*, each compared
//! with what was derived. The separation, the barrier and the certificate
//! are computed from the scenario's own numbers — each move from its UAV's
//! start to its position as the scenario gives them, at the plan's times —
//! against the scenario's safety distance, region and range, with idle
//! UAVs at their starts; the plan's copies of those coordinates must equal
//! them exactly (plans are written with every bit), so that what is
//! verified is what an export flies.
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
//! # How it is built
//! A context derives the facts once (the positions, each UAV's start,
//! speed and range, each move as the scenario says it must be and as the
//! plan describes it); each check is then one function over the context,
//! in a module of its own, in report order ([`CheckName`]). A check returns
//! its [`Check`] (with a [`Problem`] per offender) and whatever later
//! checks need of what it found (the layers, the flights, the empty
//! positions).
//!
//! # Tolerances
//! The plan's copies of starts, positions and a repair's formation are
//! compared exactly. Distances, times, ranges and other derived numbers are
//! compared with a relative tolerance of [`TOLERANCE`] (plans are written
//! with full `f64` precision, so an honest plan matches to rounding).
//! A transit layer's height must be `k × layer_spacing` (`k ≥ 1`, to the
//! tolerance) above the formation altitude. Barrier gaps shorter than
//! `TOLERANCE · D` are ignored. Separation is exact: a pair closer than the
//! safety distance by any amount fails.

mod barrier;
mod certificate;
mod context;
mod crossings;
mod filled;
mod moves;
mod positions;
mod ranges;
mod repair;
mod scenario;
mod separation;
mod solver;
mod summary;
mod timing;
mod uavs;

use crate::geometry::Point;
use crate::plan::Plan;
use crate::plan::report::{Check, CheckName, Problem, Status, Verification};
use crate::plan::scenario::{Scenario, Uav};
use context::Context;
use std::collections::{HashMap, HashSet};

/// Relative tolerance of the numeric comparisons (see the module docs).
pub const TOLERANCE: f64 = 1e-9;

pub use solver::SOLVER_CHECK_LIMIT;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TOLERANCE * (1.0 + a.abs().max(b.abs()))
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

/// A check that passes with `pass` when there are no `problems`, and
/// otherwise fails listing the first few.
fn verdict(name: CheckName, problems: Vec<Problem>, pass: String) -> Check {
    if problems.is_empty() {
        Check::new(name, Status::Pass, pass)
    } else {
        let texts: Vec<String> = problems.iter().map(|p| p.text.clone()).collect();
        Check {
            name,
            status: Status::Fail,
            detail: format!("{} problem(s): {}", problems.len(), some(&texts)),
            problems,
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
/// let (positions, starts) = (s.positions(), s.starts());
/// let instance = Instance { terrain: s.terrain(), starts: &starts, positions: &positions };
/// let plan = Plan::new(&s, &positions, Solver::Optimal.into(), &Solver::Optimal.solve(&instance).unwrap(), Timing::SameSpeed);
/// let v = verify(&s, &plan, &[]);
/// assert_eq!(v.status(CheckName::Filled), Some(Status::Pass));
/// ```
pub fn verify(scenario: &Scenario, plan: &Plan, bases: &[Plan]) -> Verification {
    verify_with(scenario, plan, bases, Failed::Missing, true)
}

/// [`verify`] for a repair plan: `failed` lists every UAV that has failed
/// since the first plan of the chain, as the operator knows it (never as
/// the plan says). The failures the repair plans record, the bases' and
/// this one's, must be exactly these; the checks fly the fleet less the
/// operator's failures, so a healthy UAV the plan calls failed is still in
/// the separation check.
///
/// # Examples
/// ```
/// use cofre::{Planner, Scenario, plan::{repair::repair, verify::verify_repair}};
/// let s = Scenario::load("data/demo-scenario.json".as_ref()).unwrap();
/// let base = Planner::new(&s).plan().unwrap().plan;
/// let lost = vec![base.moves[0].uav.clone()];
/// let fixed = repair(&s, &base, &[], &lost).unwrap().plan;
/// let bases = [base];
/// assert!(verify_repair(&s, &fixed, &bases, &lost).passed);
/// // One more name than failed: a healthy UAV would be left out.
/// let claimed = vec![lost[0].clone(), bases[0].moves[1].uav.clone()];
/// assert!(!verify_repair(&s, &fixed, &bases, &claimed).passed);
/// // Without the operator's list a repair plan does not pass.
/// assert!(!cofre::plan::verify::verify(&s, &fixed, &bases).passed);
/// ```
pub fn verify_repair(
    scenario: &Scenario,
    plan: &Plan,
    bases: &[Plan],
    failed: &[String],
) -> Verification {
    verify_with(scenario, plan, bases, Failed::Given(failed), true)
}

/// [`verify`] for the planner, which made the assignment and the repair
/// itself: every check but the `solver` label's re-solve, with the failures
/// its repair records.
pub(crate) fn verify_as_planned(scenario: &Scenario, plan: &Plan, bases: &[Plan]) -> Verification {
    verify_with(scenario, plan, bases, Failed::Recorded, false)
}

/// Where the failed UAVs of a repair plan come from.
#[derive(Clone, Copy)]
enum Failed<'a> {
    /// The operator's list (`--failed`): every failure of the chain.
    Given(&'a [String]),
    /// Not given: a repair plan fails, saying so.
    Missing,
    /// The plan's own record (the planner's plans, and bases, whose
    /// records are then checked against the operator's list).
    Recorded,
}

/// [`verify`], with the `solver` check when `full` (never for bases).
fn verify_with(
    scenario: &Scenario,
    plan: &Plan,
    bases: &[Plan],
    failed: Failed<'_>,
    full: bool,
) -> Verification {
    let mut fleet = scenario.uavs().to_vec();
    let mut earlier: Vec<&str> = Vec::new();
    for (k, base) in bases.iter().enumerate() {
        let v = verify_from(
            scenario,
            base,
            &fleet,
            k > 0,
            &repair::Expect::Recorded,
            false,
        );
        if !v.passed {
            let which = if bases.len() == 1 {
                "the base plan".to_string()
            } else {
                format!("base plan {} of {}", k + 1, bases.len())
            };
            return Verification::from_checks(vec![Check::new(
                CheckName::Repair,
                Status::Fail,
                format!("{which} does not verify (failed: {})", v.failed_names()),
            )]);
        }
        earlier.extend(
            base.repair
                .iter()
                .flat_map(|r| r.failed.iter().map(String::as_str)),
        );
        fleet = final_fleet(scenario, base, &fleet);
    }
    let expect = match failed {
        Failed::Recorded => repair::Expect::Recorded,
        Failed::Missing => repair::Expect::Missing,
        Failed::Given(list) => repair::Expect::given(list, &earlier),
    };
    verify_from(scenario, plan, &fleet, !bases.is_empty(), &expect, full)
}

/// The `scenario` check alone: whether `plan` was made for `scenario` (its
/// copies of the regions, frame, altitude, sensing range, safety distance,
/// speed and spacing), for the commands that take a plan's formation
/// without verifying it all (`certify`, `intrude`).
///
/// # Examples
/// ```
/// use cofre::{Planner, Scenario, plan::{report::Status, verify::made_for}};
/// let s = Scenario::load("data/demo-scenario.json".as_ref()).unwrap();
/// let mut plan = Planner::new(&s).plan().unwrap().plan;
/// assert_eq!(made_for(&s, &plan).status, Status::Pass);
/// plan.altitude = Some(100.0);
/// assert_eq!(made_for(&s, &plan).status, Status::Fail);
/// ```
pub fn made_for(scenario: &Scenario, plan: &Plan) -> Check {
    scenario::check(&Context::new(scenario, plan, scenario.uavs()))
}

/// The fleet as `plan` leaves it, given where it was when the plan began
/// (`start`, before any failure the plan records): failed UAVs gone, UAVs
/// that serve a position on it (the scenario's position, not the plan's
/// claim), the rest where they were.
///
/// The plan is assumed verified; unknown ids are skipped.
pub fn final_fleet(scenario: &Scenario, plan: &Plan, start: &[Uav]) -> Vec<Uav> {
    let positions = scenario.positions_at(scenario.spacing_of(plan));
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

/// Verifies one plan from the fleet state `start` (`based`: the state comes
/// from base plans, so the plan must be a repair plan): every check, in
/// report order (the `solver` check only when `full`), with the failures
/// a repair plan must record (`expect`).
fn verify_from(
    scenario: &Scenario,
    plan: &Plan,
    start: &[Uav],
    based: bool,
    expect: &repair::Expect,
    full: bool,
) -> Verification {
    let mut checks = Vec::new();
    let (repair, fleet) = match repair::check(plan, start, based, expect) {
        Ok(found) => found,
        Err(fatal) => return Verification::from_checks(vec![fatal]),
    };
    checks.extend(repair);
    let ctx = Context::new(scenario, plan, &fleet);
    checks.push(scenario::check(&ctx));
    checks.push(positions::check(&ctx));
    let (filled, filling) = filled::check(&ctx);
    checks.push(filled);
    checks.push(uavs::check(&ctx, &filling));
    checks.push(moves::starts(&ctx));
    checks.push(moves::targets(&ctx));
    checks.push(moves::distances(&ctx));
    let (timing, heights) = timing::check(&ctx);
    checks.push(timing);
    checks.push(crossings::check(&ctx));
    if let Some(layers) = crossings::layers(&ctx, &heights) {
        checks.push(layers);
    }
    let flights = separation::flights(&ctx);
    let (separation, report) = separation::check(&ctx, &flights);
    checks.push(separation);
    if ranges::applies(&ctx) {
        checks.push(ranges::check(&ctx));
    }
    let (barrier, gaps) = barrier::check(&ctx, &flights);
    checks.push(barrier);
    let (certificate, certificates) = certificate::check(&ctx);
    checks.push(certificate);

    let mut v = Verification {
        passed: true,
        checks,
        closest: report.closest,
        conflicts: report.conflicts,
        conflict_count: report.conflict_count,
        gaps,
        certificate: (certificates.len() == 1).then(|| certificates[0].clone()),
        certificates,
        failures: None,
        layers: heights.len(),
    };
    let summary = summary::check(&ctx, &v, &filling);
    v.checks.push(summary);
    if full {
        v.checks.push(solver::check(&ctx));
    }
    if !plan.unknown_fields.is_empty() {
        // Reported, not failed: a plan from a later version still verifies
        // on everything this one knows, and the line says what it did not.
        let named: Vec<String> = plan
            .unknown_fields
            .iter()
            .map(|f| format!("`{f}`"))
            .collect();
        v.checks.push(Check::new(
            CheckName::Fields,
            Status::Info,
            format!(
                "{} field(s) this version does not read, so nothing here checks them: {}",
                named.len(),
                abbreviate(&named, 8)
            ),
        ));
    }
    v.passed = v.checks.iter().all(|c| c.status != Status::Fail);
    // The plan's recorded verification, against this one once complete:
    // its problems join the summary's.
    let recorded = summary::recorded(plan, &v);
    if !recorded.is_empty()
        && let Some(k) = v.checks.iter().position(|c| c.name == CheckName::Summary)
    {
        let mut problems = std::mem::take(&mut v.checks[k].problems);
        problems.extend(recorded);
        v.checks[k] = verdict(CheckName::Summary, problems, String::new());
        v.passed = false;
    }
    v
}

#[cfg(test)]
mod tests;
