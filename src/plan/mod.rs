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
pub mod input;
mod made_by;
pub mod pipeline;
pub mod repair;
pub mod report;
pub mod scenario;
pub mod verify;

use crate::barrier::Terrain;
use crate::barrier::potential_positions::{PotentialPosition, position_id};
use crate::flight::crossings::count_intersections;
use crate::geometry::frame::GeoFrame;
use crate::geometry::{Point, Segment};
use crate::plan::report::{CheckName, Verification};
use crate::plan::scenario::Outline;
use crate::plan::scenario::Scenario;
use crate::solvers::{Assignment, Fate, Timing};
use serde::{Deserialize, Serialize};

pub use made_by::{MadeBy, UnknownMaker};

/// The `format` field of every plan this version writes.
pub const PLAN_FORMAT: &str = "cofre-plan/1";

/// Why a plan file cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum PlanFileError {
    /// The file could not be read.
    #[error(transparent)]
    Input(#[from] input::InputError),
    /// The file is not a plan (syntax, missing field, wrong type).
    #[error("{path}: {error}")]
    Parse {
        /// The file.
        path: String,
        /// What is wrong, naming the field.
        error: input::JsonError,
    },
    /// The file is a plan of another format.
    #[error("{path}: field `format`: expected \"{PLAN_FORMAT}\", got \"{found}\"")]
    Format {
        /// The file.
        path: String,
        /// The format it names.
        found: String,
    },
}

/// Why the barrier a plan claims is none.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ClaimError {
    /// The claimed regions, range or layouts break a scenario rule.
    #[error(transparent)]
    Invalid(crate::plan::scenario::Invalidity),
    /// A move's claimed sensing range is not a range.
    #[error(
        "field `moves[{index}].sensing_range`: {} is not a range in (0, {}] m",
        crate::geometry::Num(*.range), crate::plan::scenario::MAX_EXTENT
    )]
    Range {
        /// The move.
        index: usize,
        /// Its claimed range.
        range: f64,
    },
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
    /// Layout edges served, numbered from 1 within the region (on the
    /// paper's layout: 1 for L1, 2 for L2).
    pub barriers: Vec<usize>,
    /// The region's id (absent in plans from before regions).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub region: Option<String>,
    /// The edge the position was generated on (1-based; absent in plans
    /// from before layouts).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge: Option<usize>,
}

impl PlanPosition {
    /// The potential positions of `field` as plans (and `cofre positions`)
    /// list them.
    pub fn list(terrain: &Terrain, positions: &[PotentialPosition]) -> Vec<PlanPosition> {
        positions
            .iter()
            .enumerate()
            .map(|(i, p)| PlanPosition {
                id: position_id(i),
                x: p.point.x,
                y: p.point.y,
                barriers: p.barriers(),
                region: Some(terrain.sites[p.region()].region.id.clone()),
                edge: Some(p.origins[0].edge + 1),
            })
            .collect()
    }
}

/// One region's line in a plan's summary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RegionSummary {
    /// The region's id.
    pub id: String,
    /// Its potential positions.
    pub positions: usize,
    /// How many of them host a UAV.
    pub filled: usize,
    /// Whether the formation certifies the region (after verification).
    #[serde(default)]
    pub certified: bool,
}

/// One layout edge's spacing in a plan of mixed spacings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EdgeSpacing {
    /// The region's id.
    pub region: String,
    /// The edge, numbered from 1 within its region (as positions' `edge`).
    pub edge: usize,
    /// How far apart its positions are, metres.
    pub spacing: f64,
}

/// One range class of a mixed fleet, in a plan's summary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RangeUse {
    /// The sensing range, metres.
    pub range: f64,
    /// UAVs with this range.
    pub uavs: usize,
    /// How many of them serve a position.
    pub serving: usize,
}

/// One UAV's flight.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Move {
    /// UAV id.
    pub uav: String,
    /// Position id.
    pub position: String,
    /// Start, written `[x, y]`.
    #[serde(with = "crate::geometry::xy")]
    pub from: Point,
    /// Position, written `[x, y]`.
    #[serde(with = "crate::geometry::xy")]
    pub to: Point,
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
    /// For a move on a transit layer only: its timed path `[x, y, z, t]`
    /// (`z` in metres above the frame's height, as the scenario's
    /// `altitude`): up over the start, the leg, down over the position —
    /// `[from, altitude, depart]`, `[from, altitude + h, depart + c]`,
    /// `[to, altitude + h, arrive − c]`, `[to, altitude, arrive]` (see
    /// [`crate::flight::layers`]). Absent for moves in the plane.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub waypoints: Option<Vec<[f64; 4]>>,
    /// In a fleet of mixed sensing ranges: this UAV's range, metres (a
    /// copy of the scenario's, for drawing; verification takes it from
    /// the scenario). Absent when the fleet has one range.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensing_range: Option<f64>,
}

/// Why a move's waypoints are not a layered move's.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LayerError {
    /// Not four waypoints.
    #[error("{0} waypoints; a layered move has 4 (up, leg, leg, down)")]
    Count(usize),
    /// Four waypoints of another shape.
    #[error(
        "waypoints {waypoints:?} are not up over the start at {}, a level leg, and down over the position at {} from the formation altitude {}",
        crate::geometry::Num(*.depart),
        crate::geometry::Num(*.arrive),
        crate::geometry::Num(*.altitude)
    )]
    Shape {
        /// The waypoints.
        waypoints: Vec<[f64; 4]>,
        /// The move's departure.
        depart: f64,
        /// Its arrival.
        arrive: f64,
        /// The formation altitude.
        altitude: f64,
    },
}

/// A layered move's waypoints, checked: `(layer height h, climb time c)`
/// when `waypoints` have the shape [`Move::waypoints`] describes for a
/// move from `from` to `to`, `depart` to `arrive`, at formation altitude
/// `altitude`; otherwise what is wrong.
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::plan::layer_of;
/// let (a, b) = (Point::new(0.0, 0.0), Point::new(10.0, 0.0));
/// let w = [[0.0, 0.0, 40.0, 0.0], [0.0, 0.0, 43.0, 1.5], [10.0, 0.0, 43.0, 2.5], [10.0, 0.0, 40.0, 4.0]];
/// assert_eq!(layer_of(&w, a, b, 0.0, 4.0, 40.0), Ok((3.0, 1.5)));
/// assert!(layer_of(&w[..3], a, b, 0.0, 4.0, 40.0).is_err());
/// ```
pub fn layer_of(
    waypoints: &[[f64; 4]],
    from: Point,
    to: Point,
    depart: f64,
    arrive: f64,
    altitude: f64,
) -> Result<(f64, f64), LayerError> {
    let [w0, w1, w2, w3] = waypoints else {
        return Err(LayerError::Count(waypoints.len()));
    };
    let near = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()));
    let at = |w: &[f64; 4], p: Point| near(w[0], p.x) && near(w[1], p.y);
    let (h, c) = (w1[2] - w0[2], w1[3] - w0[3]);
    let ok = at(w0, from)
        && at(w1, from)
        && at(w2, to)
        && at(w3, to)
        && near(w0[2], altitude)
        && near(w3[2], altitude)
        && near(w2[2], w1[2])
        && near(w0[3], depart)
        && near(w3[3], arrive)
        && near(w3[3] - w2[3], c)
        && h.is_finite()
        && h != 0.0
        && c.is_finite()
        && c > 0.0
        && w2[3] >= w1[3];
    if ok {
        Ok((h, c))
    } else {
        Err(LayerError::Shape {
            waypoints: waypoints.to_vec(),
            depart,
            arrive,
            altitude,
        })
    }
}

impl Move {
    /// The flight in time: waits at `from` until `depart`, arrives at `to`.
    ///
    /// A move with waypoints of the layered shape flies on its layer;
    /// waypoints of any other shape are ignored here (`verify` fails them).
    pub fn trajectory(&self) -> crate::flight::motion::Trajectory {
        let planar =
            crate::flight::motion::Trajectory::planar(self.from, self.to, self.depart, self.arrive);
        match self.waypoints.as_deref().and_then(|w| {
            let altitude = w.first()?[2];
            layer_of(w, self.from, self.to, self.depart, self.arrive, altitude).ok()
        }) {
            Some((layer, climb)) => crate::flight::motion::Trajectory {
                layer,
                climb,
                ..planar
            },
            None => planar,
        }
    }

    /// Puts the move on `trajectory`'s layer (or back in the plane), at
    /// formation altitude `altitude`: sets its times and waypoints.
    pub fn fly(&mut self, trajectory: &crate::flight::motion::Trajectory, altitude: f64) {
        self.depart = trajectory.depart;
        self.arrive = trajectory.arrive;
        self.waypoints = (trajectory.layer != 0.0).then(|| {
            let (f, t, top) = (self.from, self.to, altitude + trajectory.layer);
            vec![
                [f.x, f.y, altitude, trajectory.depart],
                [f.x, f.y, top, trajectory.depart + trajectory.climb],
                [t.x, t.y, top, trajectory.arrive - trajectory.climb],
                [t.x, t.y, altitude, trajectory.arrive],
            ]
        });
    }

    /// The trajectory as a segment.
    pub fn segment(&self) -> Segment {
        Segment::new(self.from, self.to)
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
    /// Per region: positions, how many are filled, certified.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub regions: Vec<RegionSummary>,
    /// Transit layers used (moves off the formation plane); absent when
    /// every move stays in the plane.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub layers: usize,
    /// How the planner resolved conflicts, when it had to (its record, not
    /// a verdict: `verify` derives safety and layers itself).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deconflicted: Option<Deconflicted>,
    /// In a fleet of mixed sensing ranges: per range, longest first, how
    /// many UAVs have it and how many serve. Absent for one range.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub ranges: Vec<RangeUse>,
}

/// How a plan's conflicts were resolved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Deconflicted {
    /// `layers` or `reassign` (delays alone show in `delayed`).
    pub by: crate::plan::pipeline::Deconfliction,
    /// Transit layers used.
    #[serde(default)]
    pub layers: usize,
    /// The largest clique of conflicting lifted moves: no colouring uses
    /// fewer layers ([`crate::flight::layers`]).
    #[serde(default)]
    pub layer_lower_bound: usize,
    /// For `reassign`: metres flown beyond the unconstrained assignment.
    #[serde(default)]
    pub extra_distance: f64,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// A whole plan file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// Always [`PLAN_FORMAT`].
    pub format: String,
    /// What made it: a solver, or `repair`.
    pub solver: MadeBy,
    /// The timing model.
    pub timing: Timing,
    /// The region (one-region scenarios), as the scenario gives it, with
    /// its layout when that is not the paper's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub region: Option<Outline>,
    /// The regions (several-region scenarios).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub regions: Option<Vec<Outline>>,
    /// Sensing range.
    pub sensing_range: f64,
    /// In a fleet of mixed sensing ranges: how far apart the positions
    /// are (Algorithm 1 with this range; one of the fleet's ranges, and
    /// only UAVs with at least this range serve). Absent for one range:
    /// the positions are `sensing_range` apart.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing: Option<f64>,
    /// In a fleet of mixed ranges: the layout edges whose positions are
    /// spaced otherwise than `spacing` (each another of the fleet's
    /// ranges; only UAVs seeing at least the largest spacing of the edges
    /// a position serves stand on it). Absent when every edge keeps
    /// `spacing`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub edge_spacings: Vec<EdgeSpacing>,
    /// Safety distance.
    pub safety_distance: f64,
    /// Speed.
    pub speed: f64,
    /// Where the metres are on the Earth, when the scenario says
    /// ([`crate::geometry::frame`]).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::plan::input::optional_object"
    )]
    pub frame: Option<GeoFrame>,
    /// The formation altitude, when the scenario gives one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub altitude: Option<f64>,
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
    /// `cofre plan`. Read leniently: a block this version cannot read is
    /// ignored (it is never trusted anyway).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "report::lenient"
    )]
    pub verification: Option<Verification>,
    /// For plans made by `cofre repair`: which UAVs failed and where the
    /// survivors stood when the repair began (the moves start there).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub repair: Option<RepairOrigin>,
    /// The fields of the file this version does not know, by path, as
    /// [`Plan::from_text`] found them (never written): readers ignore them,
    /// and `verify` reports them, since it checks no such claim.
    #[serde(skip)]
    pub unknown_fields: Vec<String>,
}

impl RangeUse {
    /// Per distinct range of `fleet`'s UAVs (each with whether it serves),
    /// longest first: how many have it and how many of them serve.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::{RangeUse, scenario::{Scenario, Uav}};
    /// let mut uavs: Vec<Uav> =
    ///     (0..4).map(|i| Uav::new(format!("u{i}"), 10.0 + 20.0 * i as f64, 5.0)).collect();
    /// uavs[3].sensing_range = Some(95.0);
    /// let s = Scenario::rectangle(100.0, 100.0, 80.0, uavs).unwrap();
    /// let t = RangeUse::tally(&s, s.uavs().iter().map(|u| (u, u.id != "u0")));
    /// assert_eq!((t[0].range, t[0].uavs, t[0].serving), (95.0, 1, 1));
    /// assert_eq!((t[1].range, t[1].uavs, t[1].serving), (80.0, 3, 2));
    /// ```
    pub fn tally<'a>(
        scenario: &Scenario,
        fleet: impl IntoIterator<Item = (&'a crate::plan::scenario::Uav, bool)>,
    ) -> Vec<RangeUse> {
        let mut all: Vec<(f64, bool)> = fleet
            .into_iter()
            .map(|(u, serves)| (scenario.range_of(u), serves))
            .collect();
        all.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut out: Vec<RangeUse> = Vec::new();
        for (range, serves) in all {
            match out.last_mut() {
                Some(last) if last.range == range => {
                    last.uavs += 1;
                    last.serving += usize::from(serves);
                }
                _ => out.push(RangeUse {
                    range,
                    uavs: 1,
                    serving: usize::from(serves),
                }),
            }
        }
        out
    }
}

/// Per region: its positions and how many the assignment fills.
fn region_summaries(
    terrain: &Terrain,
    positions: &[PotentialPosition],
    assignment: &Assignment,
) -> Vec<RegionSummary> {
    let hosts = assignment.hosts(positions.len());
    terrain
        .sites
        .iter()
        .enumerate()
        .map(|(k, site)| {
            let mine: Vec<usize> = (0..positions.len())
                .filter(|&p| positions[p].region() == k)
                .collect();
            RegionSummary {
                id: site.region.id.clone(),
                positions: mine.len(),
                filled: mine.iter().filter(|&&p| hosts[p].is_some()).count(),
                certified: false,
            }
        })
        .collect()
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
        solver: MadeBy,
        assignment: &Assignment,
        timing: Timing,
    ) -> Plan {
        Plan::build(
            scenario,
            positions,
            solver,
            assignment,
            timing,
            scenario.mixed_ranges(),
        )
    }

    /// [`Plan::new`], recording the ranges of a mixed fleet when `mixed`.
    fn build(
        scenario: &Scenario,
        positions: &[PotentialPosition],
        solver: MadeBy,
        assignment: &Assignment,
        timing: Timing,
        mixed: bool,
    ) -> Plan {
        assert_eq!(
            assignment.fates.len(),
            scenario.uavs().len(),
            "one fate per UAV"
        );
        // Synchronized: everyone arrives when the slowest needed UAV can
        // (with one speed, the longest move's time).
        let latest = assignment
            .fates
            .iter()
            .zip(scenario.uavs())
            .filter_map(|(f, u)| match f {
                Fate::Serves(p) => {
                    Some(u.start().distance(positions[*p].point) / scenario.speed_of(u))
                }
                _ => None,
            })
            .fold(0.0, f64::max);
        let mut moves = Vec::new();
        let mut unassigned = Vec::new();
        let mut idle = Vec::new();
        for (uav, fate) in scenario.uavs().iter().zip(&assignment.fates) {
            match *fate {
                Fate::Serves(p) => {
                    let to = positions[p].point;
                    let distance = uav.start().distance(to);
                    moves.push(Move {
                        uav: uav.id.clone(),
                        position: position_id(p),
                        from: uav.start(),
                        to,
                        distance,
                        depart: 0.0,
                        arrive: match timing {
                            Timing::SameSpeed => distance / scenario.speed_of(uav),
                            Timing::Synchronized => latest,
                        },
                        delay: 0.0,
                        waypoints: None,
                        sensing_range: mixed.then(|| scenario.range_of(uav)),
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
        let terrain = scenario.terrain();
        let (region, regions) = scenario.resolved_outlines();
        let segments: Vec<Segment> = moves.iter().map(Move::segment).collect();
        let counts = count_intersections(&segments);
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
            regions: region_summaries(terrain, positions, assignment),
            layers: 0,
            deconflicted: None,
            ranges: if mixed {
                RangeUse::tally(
                    scenario,
                    scenario
                        .uavs()
                        .iter()
                        .zip(&assignment.fates)
                        .map(|(u, f)| (u, matches!(f, Fate::Serves(_)))),
                )
            } else {
                Vec::new()
            },
        };
        Plan {
            format: PLAN_FORMAT.to_string(),
            solver,
            timing,
            region,
            regions,
            sensing_range: scenario.sensing_range(),
            spacing: mixed.then_some(scenario.sensing_range()),
            edge_spacings: Vec::new(),
            safety_distance: scenario.safety_distance(),
            speed: scenario.speed(),
            frame: scenario.frame(),
            altitude: scenario.altitude(),
            positions: PlanPosition::list(terrain, positions),
            moves,
            unassigned,
            idle,
            unfilled,
            summary,
            verification: None,
            repair: None,
            unknown_fields: Vec::new(),
        }
    }

    /// [`Plan::new`] for positions spaced as `spacing` says (a mixed
    /// fleet's barrier, [`Scenario::positions_at`]); the spacing and
    /// the ranges are recorded when `mixed` (the fleet the plan was made
    /// for has mixed ranges: for a repair, the scenario's whole fleet,
    /// whatever its survivors).
    pub fn spaced(
        scenario: &Scenario,
        positions: &[PotentialPosition],
        spacing: &crate::barrier::potential_positions::Spacing,
        mixed: bool,
        solver: MadeBy,
        assignment: &Assignment,
        timing: Timing,
    ) -> Plan {
        let mut plan = Plan::build(scenario, positions, solver, assignment, timing, mixed);
        if plan.spacing.is_some() {
            plan.spacing = Some(spacing.base);
            let terrain = scenario.terrain();
            plan.edge_spacings = spacing
                .edges
                .iter()
                .map(|&(k, e, r)| EdgeSpacing {
                    region: terrain.sites[k].region.id.clone(),
                    edge: e + 1,
                    spacing: r,
                })
                .collect();
        }
        plan
    }

    /// The regions and layouts the plan claims (for drawing and exports;
    /// verification takes them from the scenario instead).
    ///
    /// # Errors
    /// The first problem with the claimed regions or layouts.
    pub fn claimed_terrain(&self) -> Result<Terrain, crate::plan::scenario::Invalidity> {
        self.claimed_file().build_terrain()
    }

    /// The barrier the plan claims, for a caller that has no scenario (and
    /// says so: nothing here is verified): its regions and layouts, checked
    /// as a scenario's would be but for the fleet, and each move's sensing
    /// range (its own copy, else the plan's).
    ///
    /// # Errors
    /// [`ClaimError`]: the first problem of the claimed regions, range or
    /// layouts, or a move's range that is no range.
    pub fn claimed_barrier(&self) -> Result<(Terrain, Vec<f64>), ClaimError> {
        use crate::validation::Validation;
        let claimed = crate::plan::scenario::ScenarioFile {
            safety_distance: 0.0,
            speed: 1.0,
            frame: None,
            altitude: None,
            ..self.claimed_file()
        };
        if let Some(problem) = claimed
            .invalidities()
            .into_iter()
            .find(|e| !matches!(e, crate::plan::scenario::Invalidity::NoUavs))
        {
            return Err(ClaimError::Invalid(problem));
        }
        let terrain = claimed.build_terrain().map_err(ClaimError::Invalid)?;
        let ranges: Vec<f64> = self
            .moves
            .iter()
            .map(|m| m.sensing_range.unwrap_or(self.sensing_range))
            .collect();
        let limit = crate::plan::scenario::MAX_EXTENT;
        if let Some((index, &range)) = ranges
            .iter()
            .enumerate()
            .find(|(_, r)| !(r.is_finite() && **r > 0.0 && **r <= limit))
        {
            return Err(ClaimError::Range { index, range });
        }
        Ok((terrain, ranges))
    }

    /// The plan's copies of its scenario's regions and parameters, as a
    /// scenario file without a fleet.
    fn claimed_file(&self) -> crate::plan::scenario::ScenarioFile {
        crate::plan::scenario::ScenarioFile {
            region: self.region.clone(),
            regions: self.regions.clone(),
            area: None,
            layout: None,
            sensing_range: Some(self.sensing_range),
            safety_distance: self.safety_distance,
            speed: self.speed,
            uavs: Vec::new(),
            frame: self.frame,
            drawn: None,
            altitude: self.altitude,
            layer_spacing: None,
            vertical_speed: None,
            sensor: None,
        }
    }

    /// The formation: where each UAV that serves a position ends, in move
    /// order (idle and unassigned UAVs are spares, not part of it).
    pub fn formation(&self) -> Vec<Point> {
        self.moves.iter().map(|m| m.to).collect()
    }

    /// Copies a verification's verdicts into the summary and keeps the full
    /// report in the plan.
    pub fn record_verification(&mut self, v: &Verification) {
        for (summary, c) in self.summary.regions.iter_mut().zip(&v.certificates) {
            summary.certified = c.certified;
        }
        self.summary.min_separation = v.closest.as_ref().map(|c| c.distance);
        self.summary.safe = v.passes(CheckName::Separation);
        self.summary.barrier_covered = v.passes(CheckName::Barrier);
        self.summary.certified = v.passes(CheckName::Certificate);
        self.summary.delayed = self.moves.iter().filter(|m| m.delay > 0.0).count();
        self.summary.layers = v.layers;
        self.summary.makespan = self.moves.iter().map(|m| m.arrive).fold(0.0, f64::max);
        self.verification = Some(v.clone());
    }

    /// True when the recorded verification passed every check.
    pub fn verified(&self) -> bool {
        self.verification.as_ref().is_some_and(|v| v.passed)
    }

    /// Reads a plan file (leniently: fields this version does not know are
    /// ignored), naming the file in every error.
    ///
    /// # Errors
    /// [`PlanFileError`] when it cannot be read, is not a plan, or names
    /// another format.
    pub fn load(path: &std::path::Path) -> Result<Plan, PlanFileError> {
        let text = input::read_text(path)?;
        Plan::from_text(&path.display().to_string(), &text)
    }

    /// Parses plan JSON read from `shown` (the name used in errors).
    ///
    /// # Errors
    /// As [`Plan::load`].
    pub fn from_text(shown: &str, text: &str) -> Result<Plan, PlanFileError> {
        #[derive(Deserialize)]
        #[serde(transparent)]
        struct File(#[serde(deserialize_with = "input::object")] Plan);
        let (File(mut plan), unknown) =
            input::parse_json_listing::<File>(text.strip_prefix('\u{feff}').unwrap_or(text))
                .map_err(|error| PlanFileError::Parse {
                    path: shown.to_string(),
                    error,
                })?;
        plan.unknown_fields = unknown;
        if plan.format != PLAN_FORMAT {
            return Err(PlanFileError::Format {
                path: shown.to_string(),
                found: plan.format,
            });
        }
        Ok(plan)
    }

    /// The plan as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a plan always serializes")
    }

    /// A one-line human summary.
    pub fn summary_line(&self) -> String {
        let s = &self.summary;
        format!(
            "{}: {} moves, total {:.1} m, max {:.1} m, makespan {:.1} s, {} crossings, {} touching, {} unfilled, {} unassigned, {} idle, {} delayed{}, min separation {}{}{}{}",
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
            if s.layers > 0 {
                format!(
                    ", {} on {} layer(s)",
                    self.moves.iter().filter(|m| m.waypoints.is_some()).count(),
                    s.layers
                )
            } else {
                String::new()
            },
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
