//! The `summary` check: the plan's headline numbers must match the moves,
//! and no verdict may claim better than the truth (a `false` that is true
//! passes: plans from before a field existed read it as `false`).

use super::context::Context;
use super::crossings::segments;
use super::filled::Filling;
use super::{TOLERANCE, close, verdict};
use crate::geometry::Point;
use crate::plan::pipeline::Deconfliction;
use crate::plan::report::{Check, CheckName, Problem, Status, Verification};
use crate::plan::{MadeBy, Plan};
use crate::solvers::capt::capt_condition;
use crate::solvers::{Solver, Timing};

/// The summary against what was verified so far (`v`) and what the
/// `filled` check found.
pub(super) fn check(ctx: &Context<'_>, v: &Verification, filling: &Filling) -> Check {
    let plan = ctx.plan;
    let s = &plan.summary;
    let mut wrong = Vec::new();
    let segments = segments(ctx);
    let total: f64 = segments.iter().map(|g| g.length()).sum();
    let longest = plan
        .moves
        .iter()
        .map(|m| {
            let (a, b) = ctx.derived(m);
            a.distance(b)
        })
        .fold(0.0, f64::max);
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
    let counts = crate::flight::crossings::count_intersections(&segments);
    if (s.crossings, s.touching) != (counts.crossings, counts.touching) {
        wrong.push(format!(
            "{} crossings and {} touching claimed, {} and {} found",
            s.crossings, s.touching, counts.crossings, counts.touching
        ));
    }
    let empty = &filling.empty;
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
    let truth = &filling.regions;
    if !s.regions.is_empty() {
        if s.regions.len() != truth.len() {
            wrong.push(format!(
                "regions: {} listed, the scenario has {}",
                s.regions.len(),
                truth.len()
            ));
        }
        for (k, (claimed, (id, count, filled))) in s.regions.iter().zip(truth).enumerate() {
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
    deconflicted(plan, v, &mut wrong);
    if s.capt_guarantee == Some(true) {
        capt_guarantee(ctx, v, &mut wrong);
    }
    verdict(
        CheckName::Summary,
        wrong.into_iter().map(Problem::new).collect(),
        "the summary's numbers and verdicts match what was verified".into(),
    )
}

/// The `deconflicted` block, the planner's record of how it resolved
/// conflicts: made `by` layers or a reassignment (delays alone are not
/// recorded), with the layers the moves use, a lower bound no larger, and
/// a finite extra distance (none for layers; not negative for the exact
/// solvers). Plans that use layers must say how.
fn deconflicted(plan: &Plan, v: &Verification, wrong: &mut Vec<String>) {
    let s = &plan.summary;
    let Some(d) = &s.deconflicted else {
        if v.layers > 0 {
            wrong.push(format!(
                "the moves use {} transit layer(s), but no `deconflicted` block says how",
                v.layers
            ));
        }
        return;
    };
    if !matches!(d.by, Deconfliction::Layers | Deconfliction::Reassign) {
        wrong.push(format!(
            "deconflicted.by: {}, but only `layers` and `reassign` are recorded",
            d.by.name()
        ));
    }
    if d.layers != v.layers {
        wrong.push(format!(
            "deconflicted.layers: {} claimed, the moves use {}",
            d.layers, v.layers
        ));
    }
    if d.layer_lower_bound > d.layers {
        wrong.push(format!(
            "deconflicted.layer_lower_bound: {} above the {} layer(s) used",
            d.layer_lower_bound, d.layers
        ));
    }
    let extra = d.extra_distance;
    let allowed = match d.by {
        // Beyond the solver's own assignment: never less than the optimum
        // (to rounding) for the exact solvers, whose `solver` check ties it
        // to that optimum; a heuristic's reassignment may fly less.
        Deconfliction::Reassign => {
            let exact = matches!(plan.solver.solver(), Some(Solver::Optimal | Solver::Ilp));
            extra.is_finite() && (!exact || extra >= -TOLERANCE * s.total_distance)
        }
        _ => extra == 0.0,
    };
    if !allowed {
        wrong.push(format!(
            "deconflicted.extra_distance: {extra} for `{}`",
            d.by.name()
        ));
    }
}

/// CAPT's guarantee ("provably collision-free", Turpin et al.) holds for
/// CAPT's assignment flown synchronized on straight legs, from starts and
/// to goals pairwise more than √2 × the safety distance apart. The claim
/// passes only on a `capt` plan with `synchronized` timing, no delay, no
/// layer and no reassignment, whose condition holds for the scenario's
/// starts and positions (that the assignment is CAPT's is the `solver`
/// check's).
fn capt_guarantee(ctx: &Context<'_>, v: &Verification, wrong: &mut Vec<String>) {
    let plan = ctx.plan;
    let mut not = Vec::new();
    if plan.solver != MadeBy::Solver(Solver::Capt) {
        not.push(format!("made by {}", plan.solver.name()));
    }
    if plan.timing != Timing::Synchronized {
        not.push(format!("flown {}", plan.timing.name()));
    }
    if plan.moves.iter().any(|m| m.delay > 0.0) {
        not.push("delayed".to_string());
    }
    if v.layers > 0 {
        not.push("layered".to_string());
    }
    if plan.summary.deconflicted.is_some() {
        not.push("deconflicted".to_string());
    }
    let starts: Vec<Point> = plan.moves.iter().map(|m| ctx.derived(m).0).collect();
    let goals: Vec<Point> = ctx.positions.iter().map(|p| p.point).collect();
    if !capt_condition(&starts, &goals, ctx.scenario.safety_distance()) {
        not.push(
            "its starts and positions are not all more than √2 × the safety distance apart".into(),
        );
    }
    if !not.is_empty() {
        wrong.push(format!(
            "capt_guarantee: true, but the plan is {}",
            not.join(", ")
        ));
    }
}

/// The plan's own `verification` block (as `cofre plan` wrote it) against
/// the one just made: it may not claim a check, a certificate or the whole
/// passed that did not, and its closest pair, conflict count and layers
/// must be these. A block this version cannot read is ignored (it is never
/// trusted).
pub(super) fn recorded(plan: &Plan, v: &Verification) -> Vec<Problem> {
    let Some(r) = &plan.verification else {
        return Vec::new();
    };
    let mut wrong = Vec::new();
    if r.passed && !v.passed {
        wrong.push("verification.passed: true, but it does not".to_string());
    }
    for c in &r.checks {
        if c.status == Status::Pass && v.status(c.name) == Some(Status::Fail) {
            wrong.push(format!(
                "verification: {} recorded as passed, but it fails",
                c.name
            ));
        }
    }
    match (&r.closest, &v.closest) {
        (Some(a), Some(b)) if !close(a.distance, b.distance) => wrong.push(format!(
            "verification.closest: {} m recorded, the closest pair is {} m apart",
            a.distance, b.distance
        )),
        (Some(_), None) | (None, Some(_)) => {
            wrong.push("verification.closest: recorded otherwise than found".to_string())
        }
        _ => {}
    }
    if r.conflict_count != v.conflict_count {
        wrong.push(format!(
            "verification.conflict_count: {} recorded, {} found",
            r.conflict_count, v.conflict_count
        ));
    }
    if r.layers != v.layers {
        wrong.push(format!(
            "verification.layers: {} recorded, the moves use {}",
            r.layers, v.layers
        ));
    }
    let certified = |c: &[crate::barrier::certificate::Certificate]| -> Vec<bool> {
        c.iter().map(|c| c.certified).collect()
    };
    let (claimed, truth) = (certified(&r.certificates), certified(&v.certificates));
    if claimed.len() != truth.len() || claimed.iter().zip(&truth).any(|(&c, &t)| c && !t) {
        wrong.push(format!(
            "verification.certificates: {claimed:?} recorded, {truth:?} found"
        ));
    }
    wrong.into_iter().map(Problem::new).collect()
}
