//! What every check compares with, derived once from the scenario and the
//! fleet the plan starts from (never from the plan under test).

use crate::barrier::Terrain;
use crate::barrier::potential_positions::{PotentialPosition, Spacing, position_id};
use crate::geometry::Point;
use crate::plan::scenario::{MAX_EXTENT, Scenario, Uav};
use crate::plan::{Move, Plan};
use std::collections::HashMap;

/// The derived facts of one verification.
pub(super) struct Context<'a> {
    /// The scenario.
    pub scenario: &'a Scenario,
    /// The plan under test (its claims).
    pub plan: &'a Plan,
    /// The fleet the plan's moves start from: the scenario's, or where the
    /// base plans left it, less the failed UAVs.
    pub fleet: &'a [Uav],
    /// The regions and layouts.
    pub terrain: &'a Terrain,
    /// How far apart the positions are (the plan's claim where it names
    /// one of the fleet's ranges; checked in `scenario`).
    pub spacing: Spacing,
    /// The potential positions, from the scenario.
    pub positions: Vec<PotentialPosition>,
    /// Each position's place, by id.
    pub position_at: HashMap<String, Point>,
    /// Each UAV's start, by id.
    pub start_of: HashMap<&'a str, Point>,
    /// Each UAV's speed, by id.
    speed_of: HashMap<&'a str, f64>,
    /// Each UAV's sensing range, by id.
    range_of: HashMap<&'a str, f64>,
    /// The formation altitude (0 without one).
    pub altitude: f64,
}

impl<'a> Context<'a> {
    /// Derives the facts for `plan`, whose moves start from `fleet`.
    pub fn new(scenario: &'a Scenario, plan: &'a Plan, fleet: &'a [Uav]) -> Context<'a> {
        let spacing = scenario.spacing_of(plan);
        let positions = scenario.positions_at(&spacing);
        let position_at = positions
            .iter()
            .enumerate()
            .map(|(i, p)| (position_id(i), p.point))
            .collect();
        Context {
            scenario,
            plan,
            fleet,
            terrain: scenario.terrain(),
            spacing,
            positions,
            position_at,
            start_of: fleet.iter().map(|u| (u.id.as_str(), u.start())).collect(),
            speed_of: fleet
                .iter()
                .map(|u| (u.id.as_str(), scenario.speed_of(u)))
                .collect(),
            range_of: fleet
                .iter()
                .map(|u| (u.id.as_str(), scenario.range_of(u)))
                .collect(),
            altitude: scenario.altitude().unwrap_or(0.0),
        }
    }

    /// The speed `m`'s UAV may fly: its own, from the scenario (the
    /// scenario's for an unknown UAV, which fails the `uavs` check).
    pub fn own_speed(&self, m: &Move) -> f64 {
        self.speed_of
            .get(m.uav.as_str())
            .copied()
            .unwrap_or(self.scenario.speed())
    }

    /// The sensing range of UAV `id`, from the scenario (the scenario's
    /// for an unknown id).
    pub fn own_range(&self, id: &str) -> f64 {
        self.range_of
            .get(id)
            .copied()
            .unwrap_or(self.scenario.sensing_range())
    }

    /// Move `m` as the scenario says it must be: from its UAV's start to
    /// its position. Every check of what is flown (separation, coverage,
    /// the certificate) takes these, never the plan's copies, which the
    /// `starts` and `targets` checks compare exactly. Only for an id the
    /// scenario does not know (which fails its own check) is the plan's
    /// claim taken, and a claim beyond any valid coordinate (4 ×
    /// [`MAX_EXTENT`]) then stands at the origin.
    pub fn derived(&self, m: &Move) -> (Point, Point) {
        let sane = |claimed: Point| {
            let bound = 4.0 * MAX_EXTENT;
            if claimed.x.abs() <= bound && claimed.y.abs() <= bound {
                claimed
            } else {
                Point::new(0.0, 0.0)
            }
        };
        let from = self
            .start_of
            .get(m.uav.as_str())
            .copied()
            .unwrap_or_else(|| sane(m.from));
        let to = self
            .position_at
            .get(m.position.as_str())
            .copied()
            .unwrap_or_else(|| sane(m.to));
        (from, to)
    }
}
