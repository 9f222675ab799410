//! The `solver` check: a plan that names a solver has that solver's
//! defining property, re-solved from the scenario.
//!
//! | label | property | compared with |
//! |---|---|---|
//! | `optimal`, `ilp` | least total distance | the exact optimum (`optimal`) |
//! | `bottleneck` | least longest flight time, then least total | `bottleneck`'s answer |
//! | `capt` | least total squared distance | CAPT's assignment |
//!
//! Each is measured on the scenario's moves (each UAV's start to its
//! position, [`Context::derived`]), never on the plan's numbers, and must
//! be no worse than the re-solved answer to the relative [`TOLERANCE`]; the
//! plan must also fill as many positions. A plan reassigned by the
//! deconfliction ([`crate::plan::Deconflicted`]) flies more than the
//! optimum on purpose: its `extra_distance` must then be exactly what it
//! flies beyond it (for `optimal`; the others are reported unchecked).
//!
//! Reported, not checked (INFO): `greedy` (Algorithm 2 has no optimum to
//! compare with), repair plans, fleets of mixed sensing ranges (placed by
//! range class), and fleets above [`SOLVER_CHECK_LIMIT`] UAVs, where the
//! re-solve would cost as much as planning.

use super::context::Context;
use super::{close, verdict};
use crate::geometry::Point;
use crate::plan::pipeline::Deconfliction;
use crate::plan::report::{Check, CheckName, Problem, Status};
use crate::solvers::{Fate, Instance, Solver};

/// The largest fleet whose plan's solver label is checked by re-solving.
pub const SOLVER_CHECK_LIMIT: usize = 5_000;

/// What a solver minimises, lexicographically.
fn measure(solver: Solver, legs: &[(Point, Point, f64)]) -> (f64, f64) {
    let total: f64 = legs.iter().map(|(a, b, _)| a.distance(*b)).sum();
    match solver {
        Solver::Bottleneck => {
            let longest = legs
                .iter()
                .map(|(a, b, speed)| a.distance(*b) / speed)
                .fold(0.0, f64::max);
            (longest, total)
        }
        Solver::Capt => (
            legs.iter().map(|(a, b, _)| a.distance_squared(*b)).sum(),
            0.0,
        ),
        _ => (total, 0.0),
    }
}

/// The solver label against a re-solve (see the module docs).
pub(super) fn check(ctx: &Context<'_>) -> Check {
    let plan = ctx.plan;
    let info = |detail: String| Check::new(CheckName::Solver, Status::Info, detail);
    let Some(solver) = plan.solver.solver() else {
        return info("a repair plan: no solver's property to check".into());
    };
    let reassigned = plan
        .summary
        .deconflicted
        .as_ref()
        .filter(|d| d.by == Deconfliction::Reassign);
    let unchecked = match solver {
        Solver::Greedy => Some("Algorithm 2 has no optimum to compare with".to_string()),
        _ if ctx.scenario.mixed_ranges() => {
            Some("a fleet of mixed ranges is placed by range class, not re-solved".into())
        }
        _ if ctx.fleet.len() > SOLVER_CHECK_LIMIT => Some(format!(
            "not re-solved above {SOLVER_CHECK_LIMIT} UAVs ({})",
            ctx.fleet.len()
        )),
        Solver::Bottleneck | Solver::Capt if reassigned.is_some() => {
            Some("reassigned to deconflict: the flown assignment is not the solver's".into())
        }
        _ => None,
    };
    if let Some(why) = unchecked {
        return info(format!("{} not checked: {why}", solver.name()));
    }
    // The plan's legs, as the scenario says they are.
    let legs: Vec<(Point, Point, f64)> = plan
        .moves
        .iter()
        .map(|m| {
            let (a, b) = ctx.derived(m);
            (a, b, ctx.own_speed(m))
        })
        .collect();
    // The re-solve, from the scenario.
    let starts: Vec<Point> = ctx.fleet.iter().map(|u| u.start()).collect();
    let speeds: Vec<f64> = ctx.fleet.iter().map(|u| ctx.scenario.speed_of(u)).collect();
    let instance = Instance {
        terrain: ctx.terrain,
        starts: &starts,
        positions: &ctx.positions,
    };
    let by = match solver {
        Solver::Ilp => Solver::Optimal,
        other => other,
    };
    let answer = match by.solve_fleet(&instance, &speeds) {
        Ok(a) => a,
        Err(e) => return info(format!("{} not checked: {e}", solver.name())),
    };
    let best: Vec<(Point, Point, f64)> = answer
        .fates
        .iter()
        .zip(&starts)
        .zip(&speeds)
        .filter_map(|((fate, &s), &speed)| match fate {
            Fate::Serves(p) => Some((s, ctx.positions[*p].point, speed)),
            _ => None,
        })
        .collect();
    let (claimed, truth) = (measure(solver, &legs), measure(solver, &best));
    let mut problems = Vec::new();
    if legs.len() != best.len() {
        problems.push(format!(
            "{} fills {} position(s), {} fills {}",
            plan.solver.name(),
            legs.len(),
            by.name(),
            best.len()
        ));
    }
    let worse = |a: f64, b: f64| a > b && !close(a, b);
    let what = match solver {
        Solver::Bottleneck => "longest flight time",
        Solver::Capt => "total squared distance",
        _ => "total distance",
    };
    if let Some(d) = reassigned {
        // Reassigned `optimal`: it flies the optimum plus its extra.
        if !close(claimed.0 - d.extra_distance, truth.0) || worse(truth.0, claimed.0) {
            problems.push(format!(
                "{what} {} with extra_distance {} claimed beyond the optimum {}",
                claimed.0, d.extra_distance, truth.0
            ));
        }
    } else if worse(claimed.0, truth.0) || (close(claimed.0, truth.0) && worse(claimed.1, truth.1))
    {
        problems.push(format!(
            "{what} {} (total {:.3} m), but {} gives {} (total {:.3} m)",
            claimed.0,
            legs.iter().map(|(a, b, _)| a.distance(*b)).sum::<f64>(),
            by.name(),
            truth.0,
            best.iter().map(|(a, b, _)| a.distance(*b)).sum::<f64>(),
        ));
    }
    let unit = match solver {
        Solver::Bottleneck => "s",
        Solver::Capt => "m²",
        _ => "m",
    };
    verdict(
        CheckName::Solver,
        problems.into_iter().map(Problem::new).collect(),
        format!(
            "{}: {what} {:.3} {unit}, the least, as re-solved from the scenario",
            plan.solver.name(),
            claimed.0
        ),
    )
}
