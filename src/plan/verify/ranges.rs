//! The `ranges` check of a fleet of mixed sensing ranges (see
//! [`CheckName::Ranges`]): who stands on a position sees at least what it
//! needs (the largest spacing of the edges it serves); the moves' and the
//! summary's ranges are the scenario's.

use super::context::Context;
use super::verdict;
use crate::barrier::potential_positions::position_id;
use crate::geometry::Num;
use crate::plan::RangeUse;
use crate::plan::report::{Check, CheckName, Problem};
use crate::plan::scenario::Uav;
use std::collections::{HashMap, HashSet};

/// True when the check is made: a mixed fleet, or a plan making range
/// claims a one-range plan must not make.
pub(super) fn applies(ctx: &Context<'_>) -> bool {
    ctx.scenario.mixed_ranges()
        || !ctx.plan.summary.ranges.is_empty()
        || ctx.plan.moves.iter().any(|m| m.sensing_range.is_some())
}

/// The ranges check.
pub(super) fn check(ctx: &Context<'_>) -> Check {
    let (scenario, plan, spacing) = (ctx.scenario, ctx.plan, &ctx.spacing);
    let mut wrong = Vec::new();
    let by_id: HashMap<&str, &Uav> = ctx.fleet.iter().map(|u| (u.id.as_str(), u)).collect();
    let index: HashMap<String, usize> = (0..ctx.positions.len())
        .map(|i| (position_id(i), i))
        .collect();
    let mixed = scenario.mixed_ranges();
    for m in &plan.moves {
        let Some(u) = by_id.get(m.uav.as_str()) else {
            continue;
        };
        let range = scenario.range_of(u);
        let need = index
            .get(&m.position)
            .map_or(spacing.base, |&p| spacing.need(&ctx.positions[p]));
        if range < need {
            wrong.push(
                Problem::uav(
                    &m.uav,
                    format!(
                        "{} (range {} m) serves {}, whose neighbours stand {} m off",
                        m.uav,
                        Num(range),
                        m.position,
                        Num(need)
                    ),
                )
                .at_position(&m.position),
            );
        }
        let copy = mixed.then_some(range);
        if m.sensing_range != copy {
            let shown = |r: Option<f64>| r.map_or("absent".to_string(), |r| Num(r).to_string());
            wrong.push(Problem::uav(
                &m.uav,
                format!(
                    "{}: sensing_range {} but the scenario's is {}{}",
                    m.uav,
                    shown(m.sensing_range),
                    Num(range),
                    if copy.is_none() {
                        " (one range for the fleet: no copy)"
                    } else {
                        ""
                    }
                ),
            ));
        }
    }
    let serving: HashSet<&str> = plan.moves.iter().map(|m| m.uav.as_str()).collect();
    let truth = if mixed {
        RangeUse::tally(
            scenario,
            ctx.fleet
                .iter()
                .map(|u| (u, serving.contains(u.id.as_str()))),
        )
    } else {
        Vec::new()
    };
    if plan.summary.ranges != truth {
        wrong.push(Problem::new(format!(
            "the summary's ranges {} but the plan's are {}",
            serde_json::to_string(&plan.summary.ranges).unwrap_or_default(),
            serde_json::to_string(&truth).unwrap_or_default()
        )));
    }
    let uses: Vec<String> = truth
        .iter()
        .map(|c| format!("{} of {} at {} m", c.serving, c.uavs, Num(c.range)))
        .collect();
    verdict(
        CheckName::Ranges,
        wrong,
        format!(
            "positions {} m apart{}, each served by a UAV seeing at least that far ({} serve)",
            Num(spacing.base),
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
                            ctx.terrain.sites[k].region.id,
                            e + 1,
                            Num(r)
                        ))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            },
            uses.join(", ")
        ),
    )
}
