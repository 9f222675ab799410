//! The `separation` check: no two UAVs — flying, waiting, idle or
//! unassigned — ever closer than the safety distance, computed exactly for
//! the motion the plan describes ([`crate::flight::separation`]), in 3-D
//! for moves on transit layers.

use super::context::Context;
use crate::flight::motion::Trajectory;
use crate::flight::separation::{Encounter, separation};
use crate::plan::layer_of;
use crate::plan::report::{Check, CheckName, ClosestPair, Problem, Status};
use std::collections::HashSet;

/// Every UAV of the fleet in time: the movers (in move order) as the plan
/// describes their flights, then the UAVs that stay at their starts.
pub(super) struct Flights {
    /// Each trajectory's UAV.
    pub ids: Vec<String>,
    /// The trajectories.
    pub trajectories: Vec<Trajectory>,
}

/// The fleet's flights (see [`Flights`]); times that cannot be flown (they
/// fail the timing check) are clamped into a valid order.
pub(super) fn flights(ctx: &Context<'_>) -> Flights {
    let plan = ctx.plan;
    let moved: HashSet<&str> = plan.moves.iter().map(|m| m.uav.as_str()).collect();
    let mut ids = Vec::new();
    let mut trajectories = Vec::new();
    for m in &plan.moves {
        let (from, to) = ctx.derived(m);
        ids.push(m.uav.clone());
        let mut flight = Trajectory::planar(from, to, m.depart, m.arrive);
        if let Some(Ok((layer, climb))) = m
            .waypoints
            .as_deref()
            .map(|w| layer_of(w, m.from, m.to, m.depart, m.arrive, ctx.altitude))
        {
            flight.layer = layer;
            flight.climb = climb;
        }
        trajectories.push(flight);
    }
    for u in ctx.fleet {
        if !moved.contains(u.id.as_str()) {
            ids.push(u.id.clone());
            trajectories.push(Trajectory::stationary(u.start()));
        }
    }
    for t in &mut trajectories {
        if !(t.depart.is_finite() && t.depart >= 0.0) {
            t.depart = 0.0;
        }
        if !(t.arrive.is_finite() && t.arrive >= t.depart) {
            t.arrive = t.depart;
        }
    }
    Flights { ids, trajectories }
}

/// What the separation check found, for the report.
pub(super) struct Found {
    /// The closest pair over the whole flight.
    pub closest: Option<ClosestPair>,
    /// The first conflicts.
    pub conflicts: Vec<ClosestPair>,
    /// How many pairs conflict in all.
    pub conflict_count: usize,
}

/// Separation in time, idle and unassigned UAVs included.
pub(super) fn check(ctx: &Context<'_>, flights: &Flights) -> (Check, Found) {
    let safety = ctx.scenario.safety_distance();
    let report = separation(&flights.trajectories, safety);
    let pair = |e: &Encounter| ClosestPair {
        first: flights.ids[e.first].clone(),
        second: flights.ids[e.second].clone(),
        distance: e.distance,
        time: e.time,
    };
    let closest = report.closest.as_ref().map(pair);
    let conflicts: Vec<ClosestPair> = report.conflicts.iter().map(pair).collect();
    let check = match &closest {
        Some(c) if report.conflict_count > 0 => Check {
            problems: conflicts
                .iter()
                .map(|p| {
                    Problem::uav(
                        &p.first,
                        format!(
                            "{} and {} at {:.4} m, t = {:.3} s",
                            p.first, p.second, p.distance, p.time
                        ),
                    )
                    .at_time(p.time)
                })
                .collect(),
            ..Check::new(
                CheckName::Separation,
                Status::Fail,
                format!(
                    "{} pair(s) closer than {} m; closest {} and {} at {:.4} m, t = {:.3} s",
                    report.conflict_count, safety, c.first, c.second, c.distance, c.time
                ),
            )
        },
        Some(c) => Check::new(
            CheckName::Separation,
            Status::Pass,
            format!(
                "closest {} and {} at {:.4} m (t = {:.3} s), safety {} m",
                c.first, c.second, c.distance, c.time, safety
            ),
        ),
        None => Check::new(CheckName::Separation, Status::Pass, "fewer than two UAVs"),
    };
    (
        check,
        Found {
            closest,
            conflicts,
            conflict_count: report.conflict_count,
        },
    )
}
