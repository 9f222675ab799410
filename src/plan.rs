//! The plan file (`cofre-plan/1`): who flies where, when, and how it went.
//!
//! ```json
//! {"format": "cofre-plan/1", "solver": "greedy", "timing": "same-speed",
//!  "region": {"width": 1000, "height": 1000}, "sensing_range": 180,
//!  "safety_distance": 3.0, "speed": 10.0,
//!  "positions": [{"id": "p1", "x": 127.3, "y": 872.7, "barriers": [1]}],
//!  "moves": [{"uav": "u1", "position": "p3", "from": [12.5, 900.1],
//!             "to": [381.8, 618.2], "distance": 464.8, "depart": 0.0, "arrive": 46.48}],
//!  "unassigned": [], "idle": [], "unfilled": [],
//!  "summary": {"total_distance": 464.8, "max_distance": 464.8, "makespan": 46.48,
//!              "crossings": 0, "touching": 0, "complete": true}}
//! ```
//! One move per UAV that serves a position (zero-length moves included), in
//! UAV input order. `crossings` counts pairs of trajectories whose interiors
//! cross at one point; `touching` counts pairs that touch or overlap along a
//! line. With `same-speed` timing every UAV departs at 0 and arrives at
//! distance / speed.

use crate::crossings::count_intersections;
use crate::geometry::{Point, Segment};
use crate::potential_positions::{PotentialPosition, position_id};
use crate::region::Region;
use crate::scenario::Scenario;
use crate::solvers::{Assignment, Fate};
use serde::{Deserialize, Serialize};

/// The `format` field of every plan this version writes.
pub const PLAN_FORMAT: &str = "cofre-plan/1";

/// How departures and speeds are chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Timing {
    /// The paper's model: all depart at 0 and fly at the scenario's speed.
    SameSpeed,
}

impl Timing {
    /// The name used in plan files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Timing::SameSpeed => "same-speed",
        }
    }
}

/// A potential position as written in a plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanPosition {
    /// `p1`, `p2`, …
    pub id: String,
    /// x, metres.
    pub x: f64,
    /// y, metres.
    pub y: f64,
    /// Barrier numbers served (1 for L1, 2 for L2).
    pub barriers: Vec<u8>,
}

impl PlanPosition {
    /// The potential positions as plans (and `cofre positions`) list them.
    pub fn list(positions: &[PotentialPosition]) -> Vec<PlanPosition> {
        positions
            .iter()
            .enumerate()
            .map(|(i, p)| PlanPosition {
                id: position_id(i),
                x: p.point.x,
                y: p.point.y,
                barriers: p.barriers().iter().map(|b| b.number()).collect(),
            })
            .collect()
    }
}

/// One UAV's flight.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Move {
    /// UAV id.
    pub uav: String,
    /// Position id.
    pub position: String,
    /// Start `[x, y]`.
    pub from: [f64; 2],
    /// Position `[x, y]`.
    pub to: [f64; 2],
    /// Straight-line length, metres.
    pub distance: f64,
    /// Departure time, seconds.
    pub depart: f64,
    /// Arrival time, seconds.
    pub arrive: f64,
}

impl Move {
    /// The trajectory as a segment.
    pub fn segment(&self) -> Segment {
        Segment::new(
            Point::new(self.from[0], self.from[1]),
            Point::new(self.to[0], self.to[1]),
        )
    }
}

/// Headline numbers of a plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Summary {
    /// Sum of move distances, metres.
    pub total_distance: f64,
    /// Longest move, metres.
    pub max_distance: f64,
    /// Latest arrival, seconds.
    pub makespan: f64,
    /// Pairs of trajectories crossing properly.
    pub crossings: usize,
    /// Pairs of trajectories touching or overlapping.
    pub touching: usize,
    /// True when every position is filled.
    pub complete: bool,
}

/// A whole plan file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// Always [`PLAN_FORMAT`].
    pub format: String,
    /// The solver's name.
    pub solver: String,
    /// The timing model's name.
    pub timing: String,
    /// The region.
    pub region: Region,
    /// Sensing range.
    pub sensing_range: f64,
    /// Safety distance.
    pub safety_distance: f64,
    /// Speed.
    pub speed: f64,
    /// Every potential position.
    pub positions: Vec<PlanPosition>,
    /// The flights.
    pub moves: Vec<Move>,
    /// UAVs the solver could not place.
    pub unassigned: Vec<String>,
    /// UAVs not needed.
    pub idle: Vec<String>,
    /// Positions nobody fills.
    pub unfilled: Vec<String>,
    /// Headline numbers.
    pub summary: Summary,
}

impl Plan {
    /// Builds the plan of `assignment` for `scenario`, whose potential
    /// positions are `positions`, with same-speed timing.
    ///
    /// # Panics
    /// When `assignment` does not have one fate per UAV or names a position
    /// out of range (a solver bug).
    pub fn new(
        scenario: &Scenario,
        positions: &[PotentialPosition],
        solver: &str,
        assignment: &Assignment,
    ) -> Plan {
        assert_eq!(
            assignment.fates.len(),
            scenario.uavs.len(),
            "one fate per UAV"
        );
        let speed = scenario.speed;
        let mut moves = Vec::new();
        let mut unassigned = Vec::new();
        let mut idle = Vec::new();
        for (uav, fate) in scenario.uavs.iter().zip(&assignment.fates) {
            match *fate {
                Fate::Serves(p) => {
                    let to = positions[p].point;
                    let distance = uav.start().distance(to);
                    moves.push(Move {
                        uav: uav.id.clone(),
                        position: position_id(p),
                        from: [uav.x, uav.y],
                        to: [to.x, to.y],
                        distance,
                        depart: 0.0,
                        arrive: distance / speed,
                    });
                }
                Fate::Unassigned => unassigned.push(uav.id.clone()),
                Fate::Idle => idle.push(uav.id.clone()),
            }
        }
        let unfilled: Vec<String> = assignment
            .hosts(positions.len())
            .iter()
            .enumerate()
            .filter(|(_, h)| h.is_none())
            .map(|(p, _)| position_id(p))
            .collect();
        let segments: Vec<Segment> = moves.iter().map(Move::segment).collect();
        let counts = count_intersections(&scenario.region, &segments);
        let summary = Summary {
            total_distance: moves.iter().map(|m| m.distance).sum(),
            max_distance: moves.iter().map(|m| m.distance).fold(0.0, f64::max),
            makespan: moves.iter().map(|m| m.arrive).fold(0.0, f64::max),
            crossings: counts.crossings,
            touching: counts.touching,
            complete: unfilled.is_empty(),
        };
        Plan {
            format: PLAN_FORMAT.to_string(),
            solver: solver.to_string(),
            timing: Timing::SameSpeed.name().to_string(),
            region: scenario.region,
            sensing_range: scenario.sensing_range,
            safety_distance: scenario.safety_distance,
            speed,
            positions: PlanPosition::list(positions),
            moves,
            unassigned,
            idle,
            unfilled,
            summary,
        }
    }

    /// The plan as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a plan always serializes")
    }

    /// A one-line human summary.
    pub fn summary_line(&self) -> String {
        let s = &self.summary;
        format!(
            "{}: {} moves, total {:.1} m, max {:.1} m, makespan {:.1} s, {} crossings, {} touching, {} unfilled, {} unassigned, {} idle{}",
            self.solver,
            self.moves.len(),
            s.total_distance,
            s.max_distance,
            s.makespan,
            s.crossings,
            s.touching,
            self.unfilled.len(),
            self.unassigned.len(),
            self.idle.len(),
            if s.complete {
                ""
            } else {
                " — INCOMPLETE barrier"
            }
        )
    }
}
