//! The `crossings` and `layers` reports: the paper's crossing criterion,
//! and the transit layers the moves use (information only: safety is the
//! separation check's, in time and in 3-D).

use super::context::Context;
use super::some;
use crate::geometry::Segment;
use crate::plan::report::{Check, CheckName, Status};

/// The flights as segments, as the plan describes them.
pub(super) fn segments(ctx: &Context<'_>) -> Vec<Segment> {
    ctx.plan
        .moves
        .iter()
        .map(|m| {
            let (a, b) = ctx.derived(m);
            Segment::new(a, b)
        })
        .collect()
}

/// The paper's criterion, reported.
pub(super) fn check(ctx: &Context<'_>) -> Check {
    let counts = crate::flight::crossings::count_intersections(&segments(ctx));
    Check::new(
        CheckName::Crossings,
        Status::Info,
        format!(
            "{} proper crossings, {} touching (the paper's criterion; safety is checked in time below)",
            counts.crossings, counts.touching
        ),
    )
}

/// The layers used, reported when there are any (`heights` from the
/// timing check).
pub(super) fn layers(ctx: &Context<'_>, heights: &[f64]) -> Option<Check> {
    if heights.is_empty() {
        return None;
    }
    let shown: Vec<String> = heights.iter().map(|h| format!("{h:.3} m")).collect();
    Some(Check::new(
        CheckName::Layers,
        Status::Info,
        format!(
            "{} move(s) on {} transit layer(s) above the formation plane ({}); their safety is checked in 3-D below",
            ctx.plan
                .moves
                .iter()
                .filter(|m| m.waypoints.is_some())
                .count(),
            heights.len(),
            some(&shown)
        ),
    ))
}
