//! The `summary` check: the plan's headline numbers must match the moves,
//! and no verdict may claim better than the truth (a `false` that is true
//! passes: plans from before a field existed read it as `false`).

use super::context::Context;
use super::crossings::segments;
use super::filled::Filling;
use super::{close, verdict};
use crate::geometry::Point;
use crate::plan::report::{Check, CheckName, Problem, Verification};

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
    // CAPT's guarantee, when claimed, must hold for these starts and goals.
    if s.capt_guarantee == Some(true) {
        let starts: Vec<Point> = plan.moves.iter().map(|m| m.from).collect();
        let goals: Vec<Point> = ctx.positions.iter().map(|p| p.point).collect();
        if !crate::solvers::capt::capt_condition(&starts, &goals, ctx.scenario.safety_distance()) {
            wrong.push(
                "capt_guarantee: true, but the starts and positions are not all more than √2 × the safety distance apart".into(),
            );
        }
    }
    verdict(
        CheckName::Summary,
        wrong.into_iter().map(Problem::new).collect(),
        "the summary's numbers and verdicts match what was verified".into(),
    )
}
