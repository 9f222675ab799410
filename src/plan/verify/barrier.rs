//! The `barrier` check: the sensing disks of the formation — the UAVs that
//! move to a position, each at its final place with its own range, from
//! the scenario — cover every layout edge of every region
//! ([`crate::barrier::coverage`]). Idle and unassigned UAVs do not count:
//! they are spares, flown nowhere (exports give them no mission), as the
//! certificate does not count them either.

use super::context::Context;
use super::separation::Flights;
use super::verdict;
use crate::barrier::coverage::edge_gaps;
use crate::barrier::layout::LayoutKind;
use crate::geometry::Point;
use crate::plan::report::{Check, CheckName, Gap, Problem};
use crate::plan::scenario::ranges_text;
use std::collections::HashSet;

/// The barrier check, and the uncovered stretches.
pub(super) fn check(ctx: &Context<'_>, flights: &Flights) -> (Check, Vec<Gap>) {
    let (scenario, field) = (ctx.scenario, ctx.terrain);
    let serving: HashSet<&str> = ctx.plan.moves.iter().map(|m| m.uav.as_str()).collect();
    let (finals, final_ranges): (Vec<Point>, Vec<f64>) = flights
        .trajectories
        .iter()
        .zip(&flights.ids)
        .filter(|(_, id)| serving.contains(id.as_str()))
        .map(|(t, id)| (t.to, ctx.own_range(id)))
        .unzip();
    let paper = field.sites.len() == 1
        && field.sites[0].layout.kind == LayoutKind::Diagonals
        && field.sites[0].region.is_rectangle();
    let mut gaps = Vec::new();
    for site in &field.sites {
        for (k, edge) in site.layout.edges.iter().enumerate() {
            for (from, to) in edge_gaps(edge, &finals, &final_ranges) {
                gaps.push(Gap {
                    region: site.region.id.clone(),
                    barrier: k + 1,
                    from,
                    to,
                });
            }
        }
    }
    let problems: Vec<Problem> = gaps
        .iter()
        .map(|g| {
            Problem::new(if paper {
                format!(
                    "L{} uncovered from {:.3} to {:.3} m",
                    g.barrier, g.from, g.to
                )
            } else {
                format!(
                    "region {} edge {} uncovered from {:.3} to {:.3} m",
                    g.region, g.barrier, g.from, g.to
                )
            })
        })
        .collect();
    let radius_text = if scenario.mixed_ranges() {
        format!(
            "each its UAV's range: {} m",
            ranges_text(&scenario.range_classes())
        )
    } else {
        format!("r = {} m", scenario.sensing_range())
    };
    let pass = if paper {
        format!(
            "both diagonals covered by the {} sensing disks ({radius_text})",
            finals.len(),
        )
    } else {
        format!(
            "every layout edge of {} region(s) covered by the {} sensing disks ({radius_text})",
            field.sites.len(),
            finals.len(),
        )
    };
    (verdict(CheckName::Barrier, problems, pass), gaps)
}
