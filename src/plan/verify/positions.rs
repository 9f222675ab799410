//! The `positions` check: the plan lists the potential positions the
//! scenario gives, in order, with their places, edges and regions.

use super::context::Context;
use super::verdict;
use crate::barrier::potential_positions::position_id;
use crate::geometry::Point;
use crate::plan::report::{Check, CheckName, Problem};

/// The plan's position list against the scenario's.
pub(super) fn check(ctx: &Context<'_>) -> Check {
    let (plan, positions) = (ctx.plan, &ctx.positions);
    let mut wrong = Vec::new();
    if plan.positions.len() != positions.len() {
        wrong.push(Problem::new(format!(
            "{} positions listed, the scenario gives {}",
            plan.positions.len(),
            positions.len()
        )));
    }
    for (i, (listed, p)) in plan.positions.iter().zip(positions).enumerate() {
        let region = &ctx.terrain.sites[p.region()].region.id;
        if listed.id != position_id(i)
            || Point::new(listed.x, listed.y) != p.point
            || listed.barriers != p.barriers()
            || listed.region.as_ref().is_some_and(|r| r != region)
            || listed.edge.is_some_and(|e| e != p.origins[0].edge + 1)
        {
            wrong.push(Problem::position(
                &listed.id,
                format!("{} at ({}, {})", listed.id, listed.x, listed.y),
            ));
        }
    }
    verdict(
        CheckName::Positions,
        wrong,
        format!("{} positions, as the scenario gives", positions.len()),
    )
}
