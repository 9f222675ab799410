//! The `starts`, `targets` and `distances` checks: every move starts where
//! its UAV is, ends on its position, and claims its true length.

use super::context::Context;
use super::{close, verdict};
use crate::plan::report::{Check, CheckName, Problem};

/// Every move starts where its UAV is.
pub(super) fn starts(ctx: &Context<'_>) -> Check {
    let mut wrong = Vec::new();
    for m in &ctx.plan.moves {
        if let Some(&s) = ctx.start_of.get(m.uav.as_str())
            && m.from != s
        {
            wrong.push(Problem::uav(
                &m.uav,
                format!(
                    "{} from ({}, {}) but starts at ({}, {})",
                    m.uav, m.from.x, m.from.y, s.x, s.y
                ),
            ));
        }
    }
    verdict(
        CheckName::Starts,
        wrong,
        "every move starts where its UAV is".into(),
    )
}

/// Every move ends on its position.
pub(super) fn targets(ctx: &Context<'_>) -> Check {
    let mut wrong = Vec::new();
    for m in &ctx.plan.moves {
        if let Some(&p) = ctx.position_at.get(m.position.as_str())
            && m.to != p
        {
            wrong.push(
                Problem::uav(
                    &m.uav,
                    format!(
                        "{} to ({}, {}) but {} is at ({}, {})",
                        m.uav, m.to.x, m.to.y, m.position, p.x, p.y
                    ),
                )
                .at_position(&m.position),
            );
        }
    }
    verdict(
        CheckName::Targets,
        wrong,
        "every move ends on its position".into(),
    )
}

/// Every distance is the length of its move as the scenario says it must
/// be.
pub(super) fn distances(ctx: &Context<'_>) -> Check {
    let mut wrong = Vec::new();
    for m in &ctx.plan.moves {
        let (from, to) = ctx.derived(m);
        let length = from.distance(to);
        if !close(length, m.distance) {
            wrong.push(Problem::uav(
                &m.uav,
                format!(
                    "{}: distance {} but the move is {length} m",
                    m.uav, m.distance
                ),
            ));
        }
    }
    verdict(
        CheckName::Distances,
        wrong,
        "every distance matches its move".into(),
    )
}
