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
//!
//! Reading is lenient: fields this version does not know are ignored, so
//! later versions can extend the format without breaking older readers.

pub mod generate;
pub mod repair;
pub mod scenario;
pub mod verify;

use crate::barrier::potential_positions::{PotentialPosition, position_id};
use crate::barrier::region::Region;
use crate::flight::crossings::count_intersections;
use crate::geometry::{Point, Segment};
use crate::plan::scenario::Scenario;
use crate::solvers::{Assignment, Fate};
use serde::{Deserialize, Serialize};

/// The `format` field of every plan this version writes.
pub const PLAN_FORMAT: &str = "cofre-plan/1";

/// How departures and speeds are chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Timing {
    /// The paper's model: all depart at 0 and fly at the scenario's speed.
    SameSpeed,
    /// All depart at 0 and arrive together at `T = longest move / speed`,
    /// each at its own speed `distance / T`.
    Synchronized,
}

impl Timing {
    /// Both models, `--timing` order.
    pub const ALL: [Timing; 2] = [Timing::SameSpeed, Timing::Synchronized];

    /// The name used in plan files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Timing::SameSpeed => "same-speed",
            Timing::Synchronized => "synchronized",
        }
    }
}

impl std::str::FromStr for Timing {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Timing::ALL
            .into_iter()
            .find(|t| t.name() == s)
            .ok_or_else(|| format!("unknown timing \"{s}\" (expected same-speed or synchronized)"))
    }
}

/// A potential position as written in a plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
    /// How long the UAV waits at its start beyond its timing model's
    /// departure, to keep the safety distance (0 when it need not).
    #[serde(default)]
    pub delay: f64,
}

impl Move {
    /// The flight in time: waits at `from` until `depart`, arrives at `to`.
    pub fn trajectory(&self) -> crate::flight::motion::Trajectory {
        crate::flight::motion::Trajectory {
            from: Point::new(self.from[0], self.from[1]),
            to: Point::new(self.to[0], self.to[1]),
            depart: self.depart,
            arrive: self.arrive,
        }
    }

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
    /// The least distance between any two UAVs at any instant (idle ones
    /// included), as verified; `None` before verification.
    #[serde(default)]
    pub min_separation: Option<f64>,
    /// True when no two UAVs ever come closer than the safety distance.
    #[serde(default)]
    pub safe: bool,
    /// True when the sensing disks at the final positions cover both diagonals.
    #[serde(default)]
    pub barrier_covered: bool,
    /// How many UAVs wait at their starts to keep the safety distance.
    #[serde(default)]
    pub delayed: usize,
    /// True when the formation (the UAVs on positions) blocks every path
    /// from one side to another ([`crate::barrier::certificate`]).
    #[serde(default)]
    pub certified: bool,
    /// For `capt` plans: whether CAPT's collision-free guarantee applies
    /// (starts and positions pairwise more than √2 × the safety distance
    /// apart).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capt_guarantee: Option<bool>,
}

/// A whole plan file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
    /// The full verification report (see [`crate::plan::verify`]), as written by
    /// `cofre plan`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub verification: Option<serde_json::Value>,
    /// For plans made by `cofre repair`: which UAVs failed and where the
    /// survivors stood when the repair began (the moves start there).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub repair: Option<RepairOrigin>,
}

/// Where a repair plan starts from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RepairOrigin {
    /// The UAVs that dropped out (they take no further part).
    pub failed: Vec<String>,
    /// Every surviving UAV and where it stood.
    pub formation: Vec<Station>,
}

/// A UAV at a place.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Station {
    /// UAV id.
    pub uav: String,
    /// `[x, y]`, metres.
    pub at: [f64; 2],
}

impl Plan {
    /// Builds the plan of `assignment` for `scenario`, whose potential
    /// positions are `positions`, flown with `timing` (no delays yet; see
    /// [`crate::flight::schedule`]). The summary's verification fields are left for
    /// [`Plan::record_verification`].
    ///
    /// # Panics
    /// When `assignment` does not have one fate per UAV or names a position
    /// out of range (a solver bug).
    pub fn new(
        scenario: &Scenario,
        positions: &[PotentialPosition],
        solver: &str,
        assignment: &Assignment,
        timing: Timing,
    ) -> Plan {
        assert_eq!(
            assignment.fates.len(),
            scenario.uavs.len(),
            "one fate per UAV"
        );
        let speed = scenario.speed;
        let longest = assignment
            .fates
            .iter()
            .zip(&scenario.uavs)
            .filter_map(|(f, u)| match f {
                Fate::Serves(p) => Some(u.start().distance(positions[*p].point)),
                _ => None,
            })
            .fold(0.0, f64::max);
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
                        arrive: match timing {
                            Timing::SameSpeed => distance / speed,
                            Timing::Synchronized => longest / speed,
                        },
                        delay: 0.0,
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
            min_separation: None,
            safe: false,
            barrier_covered: false,
            delayed: 0,
            certified: false,
            capt_guarantee: None,
        };
        Plan {
            format: PLAN_FORMAT.to_string(),
            solver: solver.to_string(),
            timing: timing.name().to_string(),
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
            verification: None,
            repair: None,
        }
    }

    /// The formation: where each UAV that serves a position ends, in move
    /// order (idle and unassigned UAVs are spares, not part of it).
    pub fn formation(&self) -> Vec<Point> {
        self.moves
            .iter()
            .map(|m| Point::new(m.to[0], m.to[1]))
            .collect()
    }

    /// The radius the barrier checks use: the sensing range enlarged by
    /// [`crate::barrier::certificate::SENSING_TOLERANCE`].
    pub fn sensing_radius(&self) -> f64 {
        self.sensing_range * (1.0 + crate::barrier::certificate::SENSING_TOLERANCE)
    }

    /// What `cofre plan` does: solves with `solver`, builds the plan flown
    /// with `timing`, verifies it and repairs its timing
    /// ([`Plan::verify_and_repair`]), and for `capt` records whether CAPT's
    /// guarantee applies. Returns the plan and the solver's own time in
    /// seconds (assignment only, without plan building or verification).
    ///
    /// # Errors
    /// The solver's [`crate::solvers::SolveError`].
    pub fn solve(
        scenario: &Scenario,
        positions: &[PotentialPosition],
        solver: crate::solvers::Solver,
        timing: Timing,
    ) -> Result<(Plan, f64), crate::solvers::SolveError> {
        let starts = scenario.starts();
        let instance = crate::solvers::Instance {
            region: scenario.region,
            starts: &starts,
            positions,
        };
        let started = std::time::Instant::now();
        let assignment = solver.solve(&instance)?;
        let seconds = started.elapsed().as_secs_f64();
        let mut plan = Plan::new(scenario, positions, solver.name(), &assignment, timing);
        plan.verify_and_repair(scenario);
        if solver == crate::solvers::Solver::Capt {
            let flying: Vec<Point> = plan
                .moves
                .iter()
                .map(|m| Point::new(m.from[0], m.from[1]))
                .collect();
            let goals: Vec<Point> = positions.iter().map(|p| p.point).collect();
            plan.summary.capt_guarantee = Some(crate::solvers::capt::capt_condition(
                &flying,
                &goals,
                scenario.safety_distance,
            ));
        }
        Ok((plan, seconds))
    }

    /// Verifies the plan against `scenario`; when UAVs come too close,
    /// delays departures ([`crate::flight::schedule::delay_departures`]) and, if that
    /// resolves every conflict, keeps the delays and verifies again; then
    /// records the verdicts ([`Plan::record_verification`]).
    /// The assignment and distances never change. Returns the final report.
    pub fn verify_and_repair(&mut self, scenario: &Scenario) -> crate::plan::verify::Verification {
        let mut v = crate::plan::verify::verify(scenario, self);
        if !v.conflicts.is_empty() {
            let movers: Vec<crate::flight::motion::Trajectory> =
                self.moves.iter().map(Move::trajectory).collect();
            let moved: std::collections::HashSet<&str> =
                self.moves.iter().map(|m| m.uav.as_str()).collect();
            // A repair plan's UAVs start where its formation stood.
            let standing = crate::plan::repair::starting_scenario(scenario, self)
                .unwrap_or_else(|_| scenario.clone());
            let stationary: Vec<Point> = standing
                .uavs
                .iter()
                .filter(|u| !moved.contains(u.id.as_str()))
                .map(|u| u.start())
                .collect();
            let schedule = crate::flight::schedule::delay_departures(
                &movers,
                &stationary,
                scenario.safety_distance,
                scenario.speed,
            );
            // A repair that leaves conflicts is not applied: the plan keeps
            // its timing model's departures and is reported unsafe.
            if schedule.unresolved.is_empty() {
                for (m, d) in self.moves.iter_mut().zip(&schedule.delays) {
                    m.depart += d;
                    m.arrive += d;
                    m.delay = *d;
                }
                v = crate::plan::verify::verify(scenario, self);
            }
        }
        self.record_verification(&v);
        v
    }

    /// Copies a verification's verdicts into the summary and keeps the full
    /// report in the plan.
    pub fn record_verification(&mut self, v: &crate::plan::verify::Verification) {
        use crate::plan::verify::Status;
        self.summary.min_separation = v.closest.as_ref().map(|c| c.distance);
        self.summary.safe = v.status("separation") == Some(Status::Pass);
        self.summary.barrier_covered = v.status("barrier") == Some(Status::Pass);
        self.summary.certified = v.status("certificate") == Some(Status::Pass);
        self.summary.delayed = self.moves.iter().filter(|m| m.delay > 0.0).count();
        self.summary.makespan = self.moves.iter().map(|m| m.arrive).fold(0.0, f64::max);
        self.verification =
            Some(serde_json::to_value(v).expect("a verification always serializes"));
    }

    /// The plan as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a plan always serializes")
    }

    /// A one-line human summary.
    pub fn summary_line(&self) -> String {
        let s = &self.summary;
        format!(
            "{}: {} moves, total {:.1} m, max {:.1} m, makespan {:.1} s, {} crossings, {} touching, {} unfilled, {} unassigned, {} idle, {} delayed, min separation {}{}{}{}",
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
            s.delayed,
            s.min_separation
                .map_or("-".to_string(), |d| format!("{d:.3} m")),
            match (s.complete, s.certified, self.repair.is_some()) {
                (true, _, _) => "",
                (false, true, true) => " — positions empty, barrier still certified",
                (false, true, false) => " — INCOMPLETE barrier (still certified)",
                (false, false, _) => " — INCOMPLETE barrier",
            },
            if s.safe || s.min_separation.is_none() {
                ""
            } else {
                " — UNSAFE"
            },
            if s.certified || s.min_separation.is_none() {
                ""
            } else {
                " — NOT certified"
            }
        )
    }
}
