//! The `filled` check: every position hosts exactly one UAV and
//! `unfilled` lists the rest — or, after a failure with no spare, which
//! positions must stay empty.

use super::context::Context;
use super::{some, verdict};
use crate::barrier::potential_positions::position_id;
use crate::plan::report::{Check, CheckName, Problem, Status};
use std::collections::{HashMap, HashSet};

/// What the `filled` check found, for the summary check.
pub(super) struct Filling {
    /// The empty positions' ids.
    pub empty: Vec<String>,
    /// Per region: id, positions, filled.
    pub regions: Vec<(String, usize, usize)>,
}

/// Which positions host a UAV, against the plan's `unfilled`.
pub(super) fn check(ctx: &Context<'_>) -> (Check, Filling) {
    let (plan, positions) = (ctx.plan, &ctx.positions);
    let mut hosts: HashMap<&str, usize> = HashMap::new();
    let mut filled = Vec::new();
    for m in &plan.moves {
        if ctx.position_at.contains_key(m.position.as_str()) {
            *hosts.entry(m.position.as_str()).or_default() += 1;
        } else {
            filled.push(Problem::uav(
                &m.uav,
                format!("{} → unknown position {}", m.uav, m.position),
            ));
        }
    }
    let mut empty = Vec::new();
    for i in 0..positions.len() {
        let id = position_id(i);
        match hosts.get(id.as_str()).copied().unwrap_or(0) {
            0 => empty.push(id),
            1 => {}
            k => filled.push(Problem::position(&id, format!("{id} hosts {k} UAVs"))),
        }
    }
    // Per region: its positions and how many host a UAV, for the summary.
    let regions: Vec<(String, usize, usize)> = ctx
        .terrain
        .sites
        .iter()
        .enumerate()
        .map(|(k, site)| {
            let mine: Vec<usize> = (0..positions.len())
                .filter(|&i| positions[i].region() == k)
                .collect();
            let filled = mine
                .iter()
                .filter(|&&i| {
                    let id = position_id(i);
                    hosts.get(id.as_str()).is_some_and(|&c| c >= 1)
                })
                .count();
            (site.region.id.clone(), mine.len(), filled)
        })
        .collect();
    let listed_empty: HashSet<&str> = plan.unfilled.iter().map(String::as_str).collect();
    if listed_empty.len() != plan.unfilled.len()
        || listed_empty != empty.iter().map(String::as_str).collect()
    {
        filled.push(Problem::new(format!(
            "`unfilled` lists {} but {} are empty",
            if plan.unfilled.is_empty() {
                "none".to_string()
            } else {
                some(&plan.unfilled)
            },
            if empty.is_empty() {
                "none".to_string()
            } else {
                some(&empty)
            }
        )));
    }
    let empties: Vec<Problem> = empty
        .iter()
        .map(|e| Problem::position(e, format!("{e} empty")))
        .collect();
    let shortage = short_handed(ctx);
    let check = match shortage {
        Some(able) if filled.is_empty() && !empties.is_empty() => {
            // After a failure with no spare, positions must stay empty; the
            // certificate decides whether the barrier holds.
            let fleet = ctx.fleet.len();
            let texts: Vec<String> = empties.iter().map(|p| p.text.clone()).collect();
            Check::new(
                CheckName::Filled,
                Status::Info,
                format!(
                    "{} for {} positions after the failure: {}",
                    if able >= positions.len() {
                        format!(
                            "{fleet} UAVs, too few of them seeing as far as the positions need,"
                        )
                    } else if able == fleet {
                        format!("{able} UAVs")
                    } else {
                        format!("{able} (of {fleet}) able UAVs")
                    },
                    positions.len(),
                    some(&texts)
                ),
            )
        }
        _ => {
            let mut all = filled;
            all.extend(empties);
            verdict(
                CheckName::Filled,
                all,
                format!(
                    "every one of {} positions hosts exactly one UAV",
                    positions.len()
                ),
            )
        }
    };
    (check, Filling { empty, regions })
}

/// For a repair plan whose fleet cannot fill every position: how many of
/// its UAVs see as far as the least need (`None` when a complete
/// assignment exists, or for an ordinary plan).
///
/// Needs are thresholds, so one exists exactly when, for every need `t`,
/// the positions needing at least `t` are no more than the UAVs seeing at
/// least `t` (Hall's condition on nested neighbourhoods); with one range,
/// when there are no fewer UAVs than positions.
fn short_handed(ctx: &Context<'_>) -> Option<usize> {
    let mut needs: Vec<f64> = ctx.positions.iter().map(|p| ctx.spacing.need(p)).collect();
    needs.sort_by(|a, b| b.total_cmp(a));
    let mut ranges: Vec<f64> = ctx.fleet.iter().map(|u| ctx.scenario.range_of(u)).collect();
    ranges.sort_by(|a, b| b.total_cmp(a));
    let able = ranges
        .iter()
        .filter(|&&r| r >= needs.last().copied().unwrap_or(0.0))
        .count();
    let mut seeing = 0;
    let mut lacking = false;
    for (k, &t) in needs.iter().enumerate() {
        while seeing < ranges.len() && ranges[seeing] >= t {
            seeing += 1;
        }
        lacking |= seeing < k + 1;
    }
    (ctx.plan.repair.is_some() && lacking).then_some(able)
}
