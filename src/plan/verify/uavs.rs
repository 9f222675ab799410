//! The `uavs` check: every UAV of the fleet appears exactly once, in a
//! move, `idle` or `unassigned`, and no unknown UAV does; and `unassigned`
//! (a UAV the solver could not place while positions were free) names no
//! UAV of a plan that leaves no position empty (a spare there is `idle`),
//! for the solvers that assign the whole fleet at once (all but `greedy`,
//! whose zones can leave a UAV unplaced while others fill every position).

use super::context::Context;
use super::filled::Filling;
use super::{some, verdict};
use crate::plan::report::{Check, CheckName, Problem};
use crate::solvers::Solver;
use std::collections::HashMap;

/// Every UAV of the fleet exactly once, none unknown, none mislabelled
/// (`filling`: what the `filled` check found).
pub(super) fn check(ctx: &Context<'_>, filling: &Filling) -> Check {
    let plan = ctx.plan;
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
        if !ctx.start_of.contains_key(id) {
            uavs.push(Problem::uav(id, format!("unknown UAV {id}")));
        } else if *count > 1 {
            uavs.push(Problem::uav(id, format!("{id} listed {count} times")));
        }
    }
    uavs.sort_by(|a, b| a.text.cmp(&b.text));
    let absent: Vec<String> = ctx
        .fleet
        .iter()
        .filter(|u| !seen.contains_key(u.id.as_str()))
        .map(|u| u.id.clone())
        .collect();
    if !absent.is_empty() {
        uavs.push(Problem::new(format!(
            "{} UAV(s) of the fleet in no move, `idle` or `unassigned`: {}",
            absent.len(),
            some(&absent)
        )));
    }
    // Greedy-Point-Movement places zone by zone: a UAV whose zone was full
    // is `unassigned` even when other zones' UAVs fill every position.
    let global = plan.solver.solver().is_some_and(|s| s != Solver::Greedy);
    if global && filling.empty.is_empty() && !plan.unassigned.is_empty() {
        uavs.push(Problem::new(format!(
            "{} UAV(s) listed `unassigned` though no position is empty (spares are `idle`): {}",
            plan.unassigned.len(),
            some(&plan.unassigned)
        )));
    }
    verdict(
        CheckName::Uavs,
        uavs,
        format!(
            "{} moves; each of the {} UAVs listed exactly once",
            plan.moves.len(),
            ctx.fleet.len()
        ),
    )
}
