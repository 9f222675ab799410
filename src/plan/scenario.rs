//! The scenario file: the regions, the UAVs and their parameters; reading
//! it and validating it.
//!
//! ```json
//! {"region": {"width": 1000, "height": 1000}, "sensing_range": 180,
//!  "safety_distance": 3.0, "speed": 10.0,
//!  "uavs": [{"id": "u1", "x": 12.5, "y": 900.1}]}
//! ```
//! - `region` is an outline ([`crate::barrier::region`]): `{"width",
//!   "height"}` or `{"polygon": [[x, y], …]}`; or, instead, `regions`: a
//!   list of outlines with unique `id`s that must not overlap.
//! - `area` (optional): an outline where UAVs may start; without it every
//!   UAV starts in a region.
//! - `layout` (optional, also per region): `diagonals` (the default),
//!   `mst`, `steiner` or `perimeter` ([`crate::barrier::layout`]).
//! - `safety_distance` (minimum centre-to-centre distance, metres) defaults
//!   to 3.0 and `speed` (m/s) to 10.0. Unknown fields are rejected, and
//!   every object must be written as one (not as an array).
//! - A UAV may carry its own `speed` and `sensing_range` (a mixed fleet:
//!   [`Scenario::speed_of`], [`Scenario::range_of`],
//!   [`crate::solvers::mixed_ranges`]); a `sensor` cone may stand in for
//!   `sensing_range` ([`Scenario::resolve_sensor`]).
//!
//! # Bounds
//! Every coordinate and extent within ±[`MAX_EXTENT`] (10,000 km),
//! `sensing_range` in [[`MIN_RANGE`], [`MAX_EXTENT`]] (a UAV's at least the
//! safety distance too), `speed` in
//! [[`MIN_SPEED`], [`MAX_SPEED`]], at most [`MAX_POSITIONS`] positions
//! (for a mixed fleet, over all its range classes together),
//! [`MAX_UAVS`] UAVs and [`crate::geometry::polygon::MAX_CORNERS`] corners
//! per polygon; ids non-empty, at most [`MAX_ID_BYTES`] bytes, without
//! control characters.

use crate::barrier::layout::{Layout, LayoutKind};
use crate::barrier::potential_positions::{
    PotentialPosition, Spacing, position_count, potential_positions, potential_positions_spaced,
};
use crate::barrier::region::{Outline, Region, RegionError};
use crate::barrier::{Field, Site};
use crate::geometry::Point;
use crate::geometry::frame::GeoFrame;
use crate::geometry::point_grid::close_pairs;
use crate::plan::input::{InputError, Num, parse_json, read_text};
use crate::validation::Validation;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fmt;
use std::ops::ControlFlow;
use std::path::Path;

/// Default minimum centre-to-centre distance between UAVs, metres.
pub const DEFAULT_SAFETY_DISTANCE: f64 = 3.0;
/// Default UAV speed, m/s.
pub const DEFAULT_SPEED: f64 = 10.0;
/// Default climb and descent speed, m/s (Skybrush's default).
pub const DEFAULT_VERTICAL_SPEED: f64 = 2.0;
/// The most potential positions a scenario may produce.
pub const MAX_POSITIONS: usize = 2_000_000;
/// The most UAVs a scenario may hold.
pub const MAX_UAVS: usize = 2_000_000;
/// The most regions.
pub const MAX_REGIONS: usize = 1000;
/// The largest coordinate or extent, metres (10,000 km: a continent).
pub const MAX_EXTENT: f64 = 1e7;
/// The least sensing range, metres (a millimetre).
pub const MIN_RANGE: f64 = 1e-3;
/// The largest speed, m/s.
pub const MAX_SPEED: f64 = 1e4;
/// The least speed, m/s.
pub const MIN_SPEED: f64 = 1e-3;
/// The largest formation or UAV altitude, metres above or below the
/// frame's height (10 km).
pub const MAX_ALTITUDE: f64 = 1e4;
/// The longest UAV or region id, in bytes.
pub const MAX_ID_BYTES: usize = 256;

fn default_safety_distance() -> f64 {
    DEFAULT_SAFETY_DISTANCE
}
fn default_speed() -> f64 {
    DEFAULT_SPEED
}

/// One UAV's identity and start.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Uav {
    /// Unique name.
    pub id: String,
    /// Start x, metres.
    pub x: f64,
    /// Start y, metres.
    pub y: f64,
    /// The altitude the UAV reports, metres above the frame's height (from
    /// a GeoJSON `altitude`). Planning is in the plane at the formation
    /// [`Scenario::altitude`]; the flight files climb or descend to it at
    /// the start.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub altitude: Option<f64>,
    /// This UAV's own speed, m/s (overrides the scenario's `speed`: mixed
    /// fleets; see [`Scenario::speed_of`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    /// This UAV's own sensing range, m (overrides the scenario's
    /// `sensing_range`: mixed fleets; see [`Scenario::range_of`] and
    /// [`crate::plan::pipeline`] for how a barrier of mixed ranges is
    /// placed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensing_range: Option<f64>,
}

impl Uav {
    /// A UAV at `(x, y)` with no reported altitude.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::Uav;
    /// assert_eq!(Uav::new("u1", 3.0, 4.0).start().x, 3.0);
    /// ```
    pub fn new(id: impl Into<String>, x: f64, y: f64) -> Uav {
        Uav {
            id: id.into(),
            x,
            y,
            altitude: None,
            speed: None,
            sensing_range: None,
        }
    }

    /// The start as a point.
    pub fn start(&self) -> Point {
        Point::new(self.x, self.y)
    }
}

/// A planning problem as read from a scenario file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The one region (or use `regions`).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::plan::input::optional_object"
    )]
    pub region: Option<Outline>,
    /// Several regions (or use `region`).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::plan::input::optional_objects"
    )]
    pub regions: Option<Vec<Outline>>,
    /// Where UAVs may start; without it, in any region.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::plan::input::optional_object"
    )]
    pub area: Option<Outline>,
    /// The layout of every region that names none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layout: Option<LayoutKind>,
    /// Sensing range `r` of every UAV, metres: given, or the ground
    /// footprint of `sensor` at the formation altitude.
    #[serde(default = "unset_range")]
    pub sensing_range: f64,
    /// Minimum centre-to-centre distance between two UAVs, metres.
    #[serde(default = "default_safety_distance")]
    pub safety_distance: f64,
    /// Speed of every UAV, m/s.
    #[serde(default = "default_speed")]
    pub speed: f64,
    /// The fleet, in input order.
    #[serde(deserialize_with = "crate::plan::input::objects")]
    pub uavs: Vec<Uav>,
    /// Where the metres are on the Earth (scenarios drawn in GeoJSON have
    /// one; see [`crate::geometry::frame`]).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::plan::input::optional_object"
    )]
    pub frame: Option<GeoFrame>,
    /// The formation altitude, metres above the frame's height (default 0:
    /// the plane of the paper's model). Flight files fly at it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub altitude: Option<f64>,
    /// Height between transit layers, metres (default: the safety
    /// distance; see [`crate::flight::layers`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layer_spacing: Option<f64>,
    /// Climb and descent speed, m/s (default [`DEFAULT_VERTICAL_SPEED`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical_speed: Option<f64>,
    /// A downward sensor cone instead of a disk: the sensing range is then
    /// its ground footprint at `altitude`, and without an `altitude` the
    /// formation flies at the height of the largest footprint
    /// ([`crate::barrier::sensor`]; see [`Scenario::resolve_sensor`]).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::plan::input::optional_object"
    )]
    pub sensor: Option<crate::barrier::sensor::Cone>,
}

/// `sensing_range` not given (resolved by [`Scenario::resolve_sensor`]).
fn unset_range() -> f64 {
    f64::NAN
}

/// One problem with a scenario, naming the field and the value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Invalidity {
    /// A quantity that must be finite and positive is not.
    #[error("field `{field}`: must be a finite number greater than 0, got {}", Num(*.value))]
    NotPositive {
        /// Field path.
        field: String,
        /// Offending value.
        value: f64,
    },
    /// The frame's origin is not a place on the Earth.
    #[error("field `frame`: {0}")]
    Frame(crate::geometry::frame::FrameError),
    /// A number outside the bounds cofre accepts.
    #[error("field `{field}`: {} is outside [{}, {}]", Num(*.value), Num(*.min), Num(*.max))]
    OutOfBounds {
        /// Field path.
        field: String,
        /// Offending value.
        value: f64,
        /// Least accepted.
        min: f64,
        /// Largest accepted.
        max: f64,
    },
    /// Neither `region` nor `regions`, or both.
    #[error("field `region`: give `region` (one region) or `regions` (several), not {0}")]
    RegionCount(&'static str),
    /// More regions than cofre plans for.
    #[error("field `regions`: {count} regions, more than the limit of {limit}")]
    TooManyRegions {
        /// Regions given.
        count: usize,
        /// The limit, [`MAX_REGIONS`].
        limit: usize,
    },
    /// An outline that is not a region.
    #[error("field `{field}`: {problem}")]
    Region {
        /// Field path (`region`, `regions[2]`, `area`).
        field: String,
        /// What is wrong.
        problem: RegionError,
    },
    /// A region id that is missing, repeated or malformed.
    #[error("field `{field}.id`: {problem}")]
    RegionId {
        /// Field path.
        field: String,
        /// What is wrong.
        problem: String,
    },
    /// Two regions overlap.
    #[error(
        "fields `regions`: \"{first}\" and \"{second}\" overlap (about {area:.3e} m² in common)"
    )]
    Overlap {
        /// The earlier region.
        first: String,
        /// The later region.
        second: String,
        /// Their common area.
        area: f64,
    },
    /// The layout cannot be built on a region.
    #[error("field `{field}`: {problem}")]
    Layout {
        /// Field path.
        field: String,
        /// Why.
        problem: crate::barrier::layout::LayoutError,
    },
    /// A UAV id that is empty, too long, or holds control characters.
    #[error("field `uavs[{index}].id`: {problem}: {id:?}")]
    BadId {
        /// Index in `uavs`.
        index: usize,
        /// The id (its first characters), escaped.
        id: String,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// A UAV's own sensing range gives too many positions.
    #[error(
        "field `uavs[{index}].sensing_range`: {} gives {count} potential positions, more than the limit of {limit}", Num(*.range)
    )]
    UavTooManyPositions {
        /// The UAV's index.
        index: usize,
        /// Its sensing range.
        range: f64,
        /// Positions it would make (saturating).
        count: usize,
        /// The limit, [`MAX_POSITIONS`].
        limit: usize,
    },
    /// A mixed fleet's range classes give too many positions together.
    #[error(
        "field `uavs`: the fleet's {classes} sensing ranges give {count} potential positions over all their range classes, more than the limit of {limit}"
    )]
    ClassPositions {
        /// Distinct ranges.
        classes: usize,
        /// Positions over all classes (saturating, before merging).
        count: usize,
        /// The limit, [`MAX_POSITIONS`].
        limit: usize,
    },
    /// No range class of a mixed fleet can fill its positions.
    #[error(
        "field `uavs`: no sensing range of the fleet has enough UAVs to hold a barrier; closest: {have} UAVs see {} m or more, and positions that far apart need {need}", Num(*.range)
    )]
    NoRangeClass {
        /// The class that comes closest.
        range: f64,
        /// UAVs with at least that range.
        have: usize,
        /// Its positions.
        need: usize,
    },
    /// More UAVs than cofre plans for.
    #[error("field `uavs`: {count} UAVs, more than the limit of {limit}")]
    TooManyUavs {
        /// UAVs given.
        count: usize,
        /// The limit, [`MAX_UAVS`].
        limit: usize,
    },
    /// The safety distance is negative or not finite.
    #[error("field `safety_distance`: must be a finite number at least 0, got {}", Num(*.0))]
    BadSafetyDistance(f64),
    /// The sensing range is below the safety distance.
    #[error(
        "field `sensing_range`: {} is below `safety_distance` {}; positions r apart could not host UAVs", Num(*.range), Num(*.safety)
    )]
    RangeBelowSafety {
        /// Sensing range.
        range: f64,
        /// Safety distance.
        safety: f64,
    },
    /// Too many potential positions would be generated.
    #[error(
        "field `sensing_range`: {} gives {count} potential positions, more than the limit of {limit}", Num(*.range)
    )]
    TooManyPositions {
        /// Sensing range.
        range: f64,
        /// Positions it would make (saturating).
        count: usize,
        /// The limit, [`MAX_POSITIONS`].
        limit: usize,
    },
    /// The fleet is empty.
    #[error("field `uavs`: the list is empty")]
    NoUavs,
    /// A UAV coordinate is not finite.
    #[error("field `uavs[{index}].{axis}` (id \"{id}\"): must be finite, got {value}")]
    NonFiniteCoordinate {
        /// Index in `uavs`.
        index: usize,
        /// UAV id.
        id: String,
        /// `x` or `y`.
        axis: &'static str,
        /// Offending value.
        value: f64,
    },
    /// Two UAVs share an id.
    #[error("field `uavs[{second}].id`: duplicate id \"{id}\" (also uavs[{first}])")]
    DuplicateId {
        /// The id.
        id: String,
        /// Earlier index.
        first: usize,
        /// Later index.
        second: usize,
    },
    /// A UAV starts outside where UAVs may start.
    #[error("field `uavs[{index}]` (id \"{id}\"): start ({}, {}) is outside {place}", Num(*.x), Num(*.y))]
    OutsideRegion {
        /// Index in `uavs`.
        index: usize,
        /// UAV id.
        id: String,
        /// Start x.
        x: f64,
        /// Start y.
        y: f64,
        /// Where starts must be (`the region [0, W] × [0, H]`, `the
        /// area`, `every region`).
        place: String,
    },
    /// Two UAVs start closer than the safety distance.
    #[error(
        "field `uavs`: \"{first}\" and \"{second}\" start {} m apart, closer than `safety_distance` {}", Num(*.distance), Num(*.safety)
    )]
    TooClose {
        /// Earlier UAV id.
        first: String,
        /// Later UAV id.
        second: String,
        /// Their distance.
        distance: f64,
        /// The safety distance.
        safety: f64,
    },
    /// Not enough UAVs to fill every potential position.
    #[error(
        "field `uavs`: {have} UAVs, but the barrier has {need} potential positions; at least {need} UAVs are needed"
    )]
    TooFewUavs {
        /// UAVs given.
        have: usize,
        /// Positions to fill.
        need: usize,
    },
}

/// Distinct sensing ranges for a message, longest first: `250, 180`.
///
/// # Examples
/// ```
/// use cofre::plan::scenario::ranges_text;
/// assert_eq!(ranges_text(&[180.0, 250.0, 180.0]), "250, 180");
/// ```
pub fn ranges_text(ranges: &[f64]) -> String {
    let mut distinct = ranges.to_vec();
    distinct.sort_by(|a, b| b.total_cmp(a));
    distinct.dedup();
    distinct
        .iter()
        .map(|r| Num(*r).to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// A formation altitude asked for on the command line (`--altitude`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Altitude {
    /// The altitude of the sensor's largest footprint.
    Auto,
    /// This many metres.
    Metres(f64),
}

impl std::str::FromStr for Altitude {
    type Err = String;

    /// `auto` or a finite number of metres.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::Altitude;
    /// assert_eq!("auto".parse::<Altitude>(), Ok(Altitude::Auto));
    /// assert_eq!("120".parse::<Altitude>(), Ok(Altitude::Metres(120.0)));
    /// assert!("high".parse::<Altitude>().is_err());
    /// ```
    fn from_str(s: &str) -> Result<Altitude, String> {
        match s {
            "auto" => Ok(Altitude::Auto),
            _ => match s.parse::<f64>() {
                Ok(h) if h.is_finite() => Ok(Altitude::Metres(h)),
                _ => Err(format!(
                    "{:?} is not `auto` or a number of metres",
                    s.chars().take(40).collect::<String>()
                )),
            },
        }
    }
}

/// Reading a scenario failed.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The file is not a well-formed scenario (syntax, missing or unknown field, wrong type).
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: String,
        /// serde's description, with line and column.
        message: String,
    },
    /// The scenario parsed but breaks a rule.
    #[error("{path}: {invalidity}{}", feature.as_ref().map(|f| format!(", in {f}")).unwrap_or_default())]
    Invalid {
        /// The file.
        path: String,
        /// The first problem.
        invalidity: Invalidity,
        /// For GeoJSON scenarios: the feature the problem lies in.
        feature: Option<String>,
    },
    /// A GeoJSON scenario that cannot be read as one.
    #[error("{path}: {error}")]
    GeoJson {
        /// The file.
        path: String,
        /// What is wrong.
        error: crate::plan::geojson::GeoJsonError,
    },
}

impl Invalidity {
    /// The field path the problem lies in (`uavs[3]`, `regions[1]`,
    /// `sensing_range`), when it names one.
    pub fn field(&self) -> Option<String> {
        use Invalidity::*;
        match self {
            NotPositive { field, .. }
            | OutOfBounds { field, .. }
            | Region { field, .. }
            | RegionId { field, .. }
            | Layout { field, .. } => Some(field.clone()),
            BadId { index, .. }
            | NonFiniteCoordinate { index, .. }
            | OutsideRegion { index, .. } => Some(format!("uavs[{index}]")),
            DuplicateId { second, .. } => Some(format!("uavs[{second}]")),
            UavTooManyPositions { index, .. } => Some(format!("uavs[{index}].sensing_range")),
            _ => None,
        }
    }
}

/// An id's first problem, if any.
fn id_problem(id: &str) -> Option<&'static str> {
    if id.is_empty() {
        Some("empty")
    } else if id.len() > MAX_ID_BYTES {
        Some("longer than 256 bytes")
    } else if id.chars().any(char::is_control) {
        Some("holds a control character")
    } else {
        None
    }
}

impl Scenario {
    /// A scenario of one `width × height` rectangle with the paper's layout.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::{Scenario, Uav};
    /// let s = Scenario::rectangle(100.0, 100.0, 80.0, vec![
    ///     Uav::new("a", 10.0, 10.0)]);
    /// assert_eq!(s.field().sites.len(), 1);
    /// ```
    pub fn rectangle(width: f64, height: f64, sensing_range: f64, uavs: Vec<Uav>) -> Scenario {
        Scenario {
            region: Some(Outline::rectangle(width, height)),
            regions: None,
            area: None,
            layout: None,
            sensing_range,
            safety_distance: DEFAULT_SAFETY_DISTANCE,
            speed: DEFAULT_SPEED,
            uavs,
            frame: None,
            altitude: None,
            layer_spacing: None,
            vertical_speed: None,
            sensor: None,
        }
    }

    /// Parses a scenario from JSON text without validating it.
    ///
    /// # Errors
    /// serde's message (naming the line, column and field) on malformed JSON,
    /// a missing or unknown field, or a value of the wrong type.
    pub fn from_json(text: &str) -> Result<Scenario, String> {
        #[derive(Deserialize)]
        #[serde(transparent)]
        struct File(#[serde(deserialize_with = "crate::plan::input::object")] Scenario);
        let mut scenario =
            parse_json::<File>(text.strip_prefix('\u{feff}').unwrap_or(text)).map(|f| f.0)?;
        scenario.resolve_sensor()?;
        Ok(scenario)
    }

    /// Puts the sensing range in from the `sensor`, when there is one: its
    /// footprint at `altitude`, and with no `altitude` the altitude of the
    /// largest footprint in the sensor's band (which this sets). A
    /// `sensing_range` given beside a sensor must agree with it (to 1e-9
    /// relative: files cofre wrote carry both). Without a sensor,
    /// `sensing_range` is required.
    ///
    /// # Errors
    /// One line naming the field: no `sensing_range` and no `sensor`, a bad
    /// cone, an altitude outside the band or from which the sensor sees
    /// nothing, or a disagreeing `sensing_range`.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::Scenario;
    /// let s = Scenario::from_json(r#"{"region": {"width": 1000, "height": 1000},
    ///     "sensor": {"half_angle_deg": 40, "max_range": 200},
    ///     "uavs": [{"id": "u1", "x": 5, "y": 5}]}"#).unwrap();
    /// let h = s.altitude.unwrap();
    /// assert!((h - 200.0 * 40f64.to_radians().cos()).abs() < 1e-9);
    /// assert!((s.sensing_range - 200.0 * 40f64.to_radians().sin()).abs() < 1e-9);
    /// ```
    pub fn resolve_sensor(&mut self) -> Result<(), String> {
        let Some(cone) = self.sensor else {
            return if self.sensing_range.is_nan() {
                Err("missing field `sensing_range` (or give a `sensor`)".into())
            } else {
                Ok(())
            };
        };
        if let Some((field, why)) = cone.problem() {
            return Err(format!("field `{field}`: {why}"));
        }
        let (lo, hi) = cone.band();
        let h = match self.altitude {
            // Chosen here: a bad choice is the sensor's, not an altitude the
            // user never wrote.
            None => {
                let h = cone.best_altitude();
                let footprint = cone.footprint(h);
                if h > MAX_ALTITUDE {
                    return Err(format!(
                        "field `sensor.max_range`: {} puts the best altitude at {} m, above the highest formation altitude {} m; give `sensor.max_altitude`",
                        Num(cone.max_range),
                        Num(h),
                        Num(MAX_ALTITUDE)
                    ));
                }
                if footprint.is_nan() || footprint <= 0.0 {
                    return Err(format!(
                        "field `sensor`: from the best altitude {} m in its band the cone (half-angle {}°, range {} m) sees nothing on the ground",
                        Num(h),
                        Num(cone.half_angle_deg),
                        Num(cone.max_range)
                    ));
                }
                h
            }
            Some(h) if !(lo..=hi).contains(&h) => {
                return Err(format!(
                    "field `altitude`: {} is outside the sensor's band [{}, {}] m",
                    Num(h),
                    Num(lo),
                    Num(hi)
                ));
            }
            Some(h) => h,
        };
        let footprint = cone.footprint(h);
        if footprint > MAX_EXTENT {
            return Err(format!(
                "field `sensor.max_range`: the footprint {} m at altitude {} m is above the largest sensing range {} m",
                Num(footprint),
                Num(h),
                Num(MAX_EXTENT)
            ));
        }
        if footprint.is_nan() || footprint <= 0.0 {
            return Err(format!(
                "field `altitude`: from {} m the sensor (range {} m) sees nothing on the ground",
                Num(h),
                Num(cone.max_range)
            ));
        }
        if !self.sensing_range.is_nan() && (self.sensing_range - footprint).abs() > 1e-9 * footprint
        {
            return Err(format!(
                "field `sensing_range`: {} disagrees with the sensor's footprint {} m at altitude {} m; give one or the other",
                Num(self.sensing_range),
                Num(footprint),
                Num(h)
            ));
        }
        self.altitude = Some(h);
        self.sensing_range = footprint;
        Ok(())
    }

    /// This scenario flown at another formation altitude ([`Altitude`]):
    /// with a `sensor`, the range is its footprint there, and
    /// [`Altitude::Auto`] takes the altitude of the largest footprint in
    /// the sensor's band (the fewest positions); without one, the altitude
    /// is only where the formation flies.
    ///
    /// # Errors
    /// One line naming the problem: `auto` without a sensor, or what
    /// [`Scenario::resolve_sensor`] finds at the altitude.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::{Altitude, Scenario};
    /// let s = Scenario::from_json(r#"{"region": {"width": 1000, "height": 1000},
    ///     "sensor": {"half_angle_deg": 40, "max_range": 200}, "altitude": 100,
    ///     "uavs": [{"id": "u1", "x": 5, "y": 5}]}"#).unwrap();
    /// assert!((s.sensing_range - 100.0 * 40f64.to_radians().tan()).abs() < 1e-9);
    /// let best = s.with_altitude(Altitude::Auto).unwrap();
    /// assert!((best.altitude.unwrap() - 200.0 * 40f64.to_radians().cos()).abs() < 1e-9);
    /// assert!(best.sensing_range > s.sensing_range);
    /// ```
    pub fn with_altitude(&self, altitude: Altitude) -> Result<Scenario, String> {
        let mut s = self.clone();
        match (altitude, s.sensor.is_some()) {
            (Altitude::Auto, false) => {
                return Err(
                    "--altitude auto: the scenario has no `sensor` whose footprint the altitude changes"
                        .into(),
                );
            }
            (Altitude::Auto, true) => s.altitude = None,
            (Altitude::Metres(h), _) => s.altitude = Some(h),
        }
        if s.sensor.is_some() {
            s.sensing_range = f64::NAN;
            s.resolve_sensor()
                .map_err(|e| format!("with --altitude: {e}"))?;
        }
        Ok(s)
    }

    /// Reads and validates a scenario file.
    ///
    /// # Errors
    /// [`ScenarioError`] naming the file and the first problem.
    ///
    /// A file whose top-level `type` is `FeatureCollection`, or whose name
    /// ends in `.geojson`, is read as GeoJSON ([`crate::plan::geojson`]);
    /// any other as cofre's JSON.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        Scenario::load_with(path, Ok)
    }

    /// [`Scenario::load`], with `edit` applied between reading and
    /// validating (the command line's `--altitude`: a file valid only at
    /// another altitude is judged at the one asked for). An `edit` error is
    /// reported as the file's.
    ///
    /// # Errors
    /// As [`Scenario::load`].
    pub fn load_with(
        path: &Path,
        edit: impl FnOnce(Scenario) -> Result<Scenario, String>,
    ) -> Result<Scenario, ScenarioError> {
        let shown = path.display().to_string();
        let text = read_text(path)?;
        let geojson = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("geojson"))
            || crate::plan::geojson::is_geojson(&text);
        let (scenario, drawn) = if geojson {
            let drawn = crate::plan::geojson::scenario_from_geojson(&text).map_err(|error| {
                ScenarioError::GeoJson {
                    path: shown.clone(),
                    error,
                }
            })?;
            (drawn.scenario.clone(), Some(drawn))
        } else {
            let scenario = Scenario::from_json(&text).map_err(|message| ScenarioError::Parse {
                path: shown.clone(),
                message,
            })?;
            (scenario, None)
        };
        let scenario = edit(scenario).map_err(|message| ScenarioError::Parse {
            path: shown.clone(),
            message,
        })?;
        scenario
            .check()
            .map_err(|invalidity| ScenarioError::Invalid {
                path: shown,
                feature: drawn
                    .as_ref()
                    .zip(invalidity.field())
                    .and_then(|(d, f)| d.feature_of(&f)),
                invalidity,
            })?;
        Ok(scenario)
    }

    /// Height between transit layers: `layer_spacing`, else the safety
    /// distance (at least a millimetre).
    pub fn layer_spacing(&self) -> f64 {
        self.layer_spacing
            .unwrap_or(self.safety_distance)
            .max(MIN_RANGE)
    }

    /// The speed of `uav`: its own `speed`, else the scenario's.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::{Scenario, Uav};
    /// let mut fast = Uav::new("u2", 1.0, 1.0);
    /// fast.speed = Some(15.0);
    /// let s = Scenario::rectangle(10.0, 10.0, 5.0, vec![Uav::new("u1", 1.0, 2.0), fast]);
    /// assert_eq!((s.speed_of(&s.uavs[0]), s.speed_of(&s.uavs[1])), (s.speed, 15.0));
    /// ```
    pub fn speed_of(&self, uav: &Uav) -> f64 {
        uav.speed.unwrap_or(self.speed)
    }

    /// The sensing range of `uav`: its own `sensing_range`, else the
    /// scenario's.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::{Scenario, Uav};
    /// let mut long = Uav::new("u2", 5.0, 5.0);
    /// long.sensing_range = Some(250.0);
    /// let s = Scenario::rectangle(1000.0, 1000.0, 180.0, vec![Uav::new("u1", 1.0, 1.0), long]);
    /// assert_eq!((s.range_of(&s.uavs[0]), s.range_of(&s.uavs[1])), (180.0, 250.0));
    /// assert_eq!(s.range_classes(), vec![250.0, 180.0]);
    /// ```
    pub fn range_of(&self, uav: &Uav) -> f64 {
        uav.sensing_range.unwrap_or(self.sensing_range)
    }

    /// The sensing range of each move's UAV, in move order, from this
    /// scenario (never the plan's copies; the scenario's range for an id
    /// it does not know).
    pub fn move_ranges(&self, plan: &crate::plan::Plan) -> Vec<f64> {
        let range: HashMap<&str, f64> = self
            .uavs
            .iter()
            .map(|u| (u.id.as_str(), self.range_of(u)))
            .collect();
        plan.moves
            .iter()
            .map(|m| {
                range
                    .get(m.uav.as_str())
                    .copied()
                    .unwrap_or(self.sensing_range)
            })
            .collect()
    }

    /// The distinct sensing ranges of the fleet, longest first (the
    /// scenario's alone without UAVs). Each is a possible
    /// spacing of the barrier's positions (see [`crate::plan::pipeline`]).
    pub fn range_classes(&self) -> Vec<f64> {
        let mut classes: Vec<f64> = self.uavs.iter().map(|u| self.range_of(u)).collect();
        if classes.is_empty() {
            classes.push(self.sensing_range);
        }
        classes.sort_by(|a, b| b.total_cmp(a));
        classes.dedup();
        classes
    }

    /// True when some UAV carries a sensing range other than the
    /// scenario's: the barrier is then placed for the fleet's ranges
    /// ([`crate::plan::pipeline`]) and plans record their spacing.
    pub fn mixed_ranges(&self) -> bool {
        self.uavs
            .iter()
            .any(|u| u.sensing_range.is_some_and(|r| r != self.sensing_range))
    }

    /// The fastest speed in the fleet (the scenario's with no UAV).
    pub fn fastest(&self) -> f64 {
        self.uavs
            .iter()
            .map(|u| self.speed_of(u))
            .fold(self.speed, f64::max)
    }

    /// Climb and descent speed: `vertical_speed`, else
    /// [`DEFAULT_VERTICAL_SPEED`].
    pub fn vertical_speed(&self) -> f64 {
        self.vertical_speed.unwrap_or(DEFAULT_VERTICAL_SPEED)
    }

    /// Moves everything by `shift` (rectangles become polygons: a
    /// rectangle outline always has its corner at the origin).
    ///
    /// # Examples
    /// ```
    /// use cofre::geometry::Point;
    /// use cofre::plan::scenario::{Scenario, Uav};
    /// let mut s = Scenario::rectangle(10.0, 10.0, 5.0, vec![Uav::new("u1", 1.0, 2.0)]);
    /// s.translate(Point::new(-5.0, -5.0));
    /// assert_eq!((s.uavs[0].x, s.uavs[0].y), (-4.0, -3.0));
    /// assert_eq!(s.region.unwrap().polygon.unwrap()[2], [5.0, 5.0]);
    /// ```
    pub fn translate(&mut self, shift: Point) {
        let moved = |o: &mut Outline| {
            let corners: Vec<[f64; 2]> = match (&o.polygon, o.width, o.height) {
                (Some(c), _, _) => c.clone(),
                (None, Some(w), Some(h)) => vec![[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]],
                _ => return,
            };
            o.width = None;
            o.height = None;
            o.polygon = Some(
                corners
                    .into_iter()
                    .map(|[x, y]| [x + shift.x, y + shift.y])
                    .collect(),
            );
        };
        self.region.iter_mut().for_each(moved);
        self.regions.iter_mut().flatten().for_each(moved);
        self.area.iter_mut().for_each(moved);
        for u in &mut self.uavs {
            u.x += shift.x;
            u.y += shift.y;
        }
    }

    /// This scenario with every region's layout replaced by `kind` (what
    /// `--layout` does).
    pub fn with_layout(mut self, kind: LayoutKind) -> Scenario {
        self.layout = Some(kind);
        for o in self
            .region
            .iter_mut()
            .chain(self.regions.iter_mut().flatten())
        {
            o.layout = None;
        }
        self
    }

    /// The outlines of the regions, each with its field path and the id it
    /// goes by.
    fn outlines(&self) -> Vec<(String, &Outline, String)> {
        match (&self.region, &self.regions) {
            (Some(o), _) => vec![(
                "region".to_string(),
                o,
                o.id.clone().unwrap_or_else(|| "region".to_string()),
            )],
            (None, Some(list)) => list
                .iter()
                .enumerate()
                .map(|(i, o)| (format!("regions[{i}]"), o, o.id.clone().unwrap_or_default()))
                .collect(),
            (None, None) => Vec::new(),
        }
    }

    /// The outlines plans record: as the scenario gives them, each with its
    /// layout when that is not `diagonals` (in `region` or `regions`, as
    /// the scenario has them).
    pub fn resolved_outlines(&self) -> (Option<Outline>, Option<Vec<Outline>>) {
        let resolve = |o: &Outline| {
            let kind = self.layout_of(o);
            Outline {
                layout: (kind != LayoutKind::Diagonals).then_some(kind),
                ..o.clone()
            }
        };
        (
            self.region.as_ref().map(resolve),
            self.regions
                .as_ref()
                .map(|list| list.iter().map(resolve).collect()),
        )
    }

    /// The layout a region gets: its own, else the scenario's, else
    /// `diagonals`.
    pub fn layout_of(&self, outline: &Outline) -> LayoutKind {
        outline.layout.or(self.layout).unwrap_or_default()
    }

    /// The regions with their layouts and where UAVs may start, or the
    /// first problem with them.
    ///
    /// # Errors
    /// The first [`Invalidity`] of the regions, the area or the layouts.
    pub fn try_field(&self) -> Result<Field, Invalidity> {
        let mut sites = Vec::new();
        for (field, outline, id) in self.outlines() {
            let region =
                Region::from_outline(outline, &id).map_err(|problem| Invalidity::Region {
                    field: field.clone(),
                    problem,
                })?;
            let layout = Layout::build(&region, self.layout_of(outline)).map_err(|problem| {
                Invalidity::Layout {
                    field: if outline.layout.is_some() {
                        format!("{field}.layout")
                    } else {
                        "layout".into()
                    },
                    problem,
                }
            })?;
            sites.push(Site { region, layout });
        }
        let area = match &self.area {
            Some(o) => Some(
                Region::from_outline(o, "area")
                    .map_err(|problem| Invalidity::Region {
                        field: "area".into(),
                        problem,
                    })?
                    .polygon()
                    .clone(),
            ),
            None => None,
        };
        Ok(Field::new(sites, area))
    }

    /// The regions with their layouts and where UAVs may start.
    ///
    /// # Panics
    /// When the regions or layouts are invalid; validate first.
    pub fn field(&self) -> Field {
        self.try_field()
            .unwrap_or_else(|e| panic!("field of an unvalidated scenario: {e}"))
    }

    /// The UAVs' starts, in input order.
    pub fn starts(&self) -> Vec<Point> {
        self.uavs.iter().map(Uav::start).collect()
    }

    /// The potential positions of this scenario's barrier (Algorithm 1
    /// along every layout).
    ///
    /// # Panics
    /// When the scenario is invalid; validate first.
    pub fn positions(&self) -> Vec<PotentialPosition> {
        self.positions_at(self.sensing_range)
    }

    /// The potential positions spaced `spacing` apart (Algorithm 1 with
    /// range `spacing`): a mixed fleet's barrier, served by the UAVs whose
    /// range is at least `spacing`.
    ///
    /// # Panics
    /// When the scenario is invalid or `spacing` not positive.
    pub fn positions_at(&self, spacing: f64) -> Vec<PotentialPosition> {
        potential_positions(&self.field(), spacing, self.safety_distance)
    }

    /// The positions spaced as `spacing` says, edge by edge.
    ///
    /// # Panics
    /// When the scenario is invalid or a spacing not positive.
    pub fn positions_spaced(&self, spacing: &Spacing) -> Vec<PotentialPosition> {
        potential_positions_spaced(&self.field(), spacing, self.safety_distance)
    }

    /// How far apart `plan`'s positions are: its `spacing` when it is one
    /// of the fleet's [`Scenario::range_classes`], else the scenario's
    /// sensing range, and each of its `edge_spacings` that names an edge
    /// of this scenario and one of the fleet's ranges (claims verification
    /// checks, never trusts: [`crate::plan::verify`] fails the others).
    pub fn spacing_of(&self, plan: &crate::plan::Plan) -> Spacing {
        let classes = self.range_classes();
        // Longest first: found by bisection (a plan may list many claims).
        let is_class = |r: f64| classes.binary_search_by(|c| r.total_cmp(c)).is_ok();
        let base = plan
            .spacing
            .filter(|&s| is_class(s))
            .unwrap_or(self.sensing_range);
        let mut spacing = Spacing::uniform(base);
        if !self.mixed_ranges() {
            return spacing;
        }
        let field = self.field();
        let site: HashMap<&str, usize> = field
            .sites
            .iter()
            .enumerate()
            .map(|(k, s)| (s.region.id.as_str(), k))
            .collect();
        // The last claim of an edge wins (verify fails repeated ones).
        let mut edges: std::collections::BTreeMap<(usize, usize), f64> = Default::default();
        for claim in &plan.edge_spacings {
            if let Some(&k) = site.get(claim.region.as_str())
                && (1..=field.sites[k].layout.edges.len()).contains(&claim.edge)
                && is_class(claim.spacing)
            {
                edges.insert((k, claim.edge - 1), claim.spacing);
            }
        }
        spacing.edges = edges
            .into_iter()
            .filter(|&(_, r)| r != base)
            .map(|((k, e), r)| (k, e, r))
            .collect();
        spacing
    }

    /// The radius every barrier check uses: the sensing range enlarged by
    /// [`crate::barrier::certificate::SENSING_TOLERANCE`], so that
    /// positions computed in floating point exactly `r` apart (or `r` from a
    /// corner) still touch.
    pub fn sensing_radius(&self) -> f64 {
        self.sensing_range * (1.0 + crate::barrier::certificate::SENSING_TOLERANCE)
    }

    /// The scenario as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scenario always serializes")
    }

    /// Validates the regions, area and layouts; returns the field when they
    /// are sound.
    fn visit_field(&self, visit: &mut dyn FnMut(Invalidity) -> ControlFlow<()>) -> Option<Field> {
        macro_rules! report {
            ($e:expr) => {
                if visit($e).is_break() {
                    return None;
                }
            };
        }
        match (&self.region, &self.regions) {
            (None, None) => {
                report!(Invalidity::RegionCount("neither"));
                return None;
            }
            (Some(_), Some(_)) => {
                report!(Invalidity::RegionCount("both"));
                return None;
            }
            (None, Some(list)) if list.is_empty() => {
                report!(Invalidity::RegionCount("an empty `regions`"));
                return None;
            }
            (None, Some(list)) if list.len() > MAX_REGIONS => {
                report!(Invalidity::TooManyRegions {
                    count: list.len(),
                    limit: MAX_REGIONS
                });
                return None;
            }
            _ => {}
        }
        let mut ok = true;
        let mut bounded =
            |field: &str, o: &Outline, visit: &mut dyn FnMut(Invalidity) -> ControlFlow<()>| {
                let mut values: Vec<(String, f64, f64)> = Vec::new();
                if let Some(w) = o.width {
                    values.push((format!("{field}.width"), w, 0.0));
                }
                if let Some(h) = o.height {
                    values.push((format!("{field}.height"), h, 0.0));
                }
                for (k, c) in o.polygon.iter().flatten().enumerate() {
                    values.push((format!("{field}.polygon[{k}][0]"), c[0], -MAX_EXTENT));
                    values.push((format!("{field}.polygon[{k}][1]"), c[1], -MAX_EXTENT));
                }
                for (name, value, min) in values {
                    if min == 0.0 && !(value.is_finite() && value > 0.0) {
                        ok = false;
                        if visit(Invalidity::NotPositive { field: name, value }).is_break() {
                            return false;
                        }
                    } else if !(value >= min && value <= MAX_EXTENT) {
                        ok = false;
                        if visit(Invalidity::OutOfBounds {
                            field: name,
                            value,
                            min,
                            max: MAX_EXTENT,
                        })
                        .is_break()
                        {
                            return false;
                        }
                    }
                }
                true
            };
        let outlines = self.outlines();
        for (field, o, _) in &outlines {
            if !bounded(field, o, visit) {
                return None;
            }
        }
        if let Some(a) = &self.area
            && !bounded("area", a, visit)
        {
            return None;
        }
        if !ok {
            return None;
        }
        // Region ids.
        if self.regions.is_some() {
            let mut seen: HashMap<&str, usize> = HashMap::new();
            for (i, (field, o, _)) in outlines.iter().enumerate() {
                let problem = match o.id.as_deref() {
                    None => Some("missing: each of several regions needs an id".to_string()),
                    Some(id) => id_problem(id).map(|p| format!("{p}: {id:?}")).or_else(|| {
                        seen.get(id)
                            .map(|j| format!("\"{id}\" also names regions[{j}]"))
                    }),
                };
                if let Some(problem) = problem {
                    report!(Invalidity::RegionId {
                        field: field.clone(),
                        problem
                    });
                    return None;
                }
                seen.insert(o.id.as_deref().unwrap_or_default(), i);
            }
        } else if let Some(id) = self.region.as_ref().and_then(|o| o.id.as_deref())
            && let Some(p) = id_problem(id)
        {
            report!(Invalidity::RegionId {
                field: "region".into(),
                problem: format!("{p}: {id:?}")
            });
            return None;
        }
        let field = match self.try_field() {
            Ok(f) => f,
            Err(e) => {
                report!(e);
                return None;
            }
        };
        // Regions must not overlap: decided exactly
        // ([`crate::geometry::polygon::interiors_meet`]); the area in common
        // (floating point, by `geo`) is only reported.
        for i in 0..field.sites.len() {
            for j in i + 1..field.sites.len() {
                let (a, b) = (&field.sites[i].region, &field.sites[j].region);
                if crate::geometry::polygon::interiors_meet(a.polygon(), b.polygon()) {
                    let common = crate::geometry::polygon::common_area(a.polygon(), b.polygon());
                    report!(Invalidity::Overlap {
                        first: a.id.clone(),
                        second: b.id.clone(),
                        area: common
                    });
                }
            }
        }
        Some(field)
    }

    /// Where starts must be, for messages.
    fn start_place(&self, field: &Field) -> String {
        if self.area.is_some() {
            return "the area".into();
        }
        match field.sites.as_slice() {
            [one] => match one.region.extent() {
                Some((w, h)) => format!("the region [0, {w}] × [0, {h}]"),
                None => "the region's polygon".into(),
            },
            _ => "every region".into(),
        }
    }
}

fn positive(field: &str, value: f64) -> Option<Invalidity> {
    (!(value.is_finite() && value > 0.0)).then(|| Invalidity::NotPositive {
        field: field.to_string(),
        value,
    })
}

impl Validation for Scenario {
    type Invalidity = Invalidity;

    fn visit_invalidities(&self, visit: &mut dyn FnMut(Invalidity) -> ControlFlow<()>) {
        macro_rules! report {
            ($e:expr) => {
                if visit($e).is_break() {
                    return;
                }
            };
        }
        let mut stopped = false;
        let field = self.visit_field(&mut |e| {
            let flow = visit(e);
            stopped |= flow.is_break();
            flow
        });
        if stopped {
            return;
        }
        let mut range_ok = true;
        for (name, value, min, max) in [
            ("sensing_range", self.sensing_range, MIN_RANGE, MAX_EXTENT),
            ("speed", self.speed, MIN_SPEED, MAX_SPEED),
        ] {
            let problem = positive(name, value).or_else(|| {
                (value < min || value > max).then(|| Invalidity::OutOfBounds {
                    field: name.to_string(),
                    value,
                    min,
                    max,
                })
            });
            if let Some(e) = problem {
                range_ok &= name == "speed";
                report!(e);
            }
        }
        let safety = self.safety_distance;
        let safety_ok = (0.0..=MAX_EXTENT).contains(&safety);
        if !(safety.is_finite() && safety >= 0.0) {
            report!(Invalidity::BadSafetyDistance(safety));
        } else if !safety_ok {
            report!(Invalidity::OutOfBounds {
                field: "safety_distance".into(),
                value: safety,
                min: 0.0,
                max: MAX_EXTENT
            });
        }
        if let Some(frame) = &self.frame
            && let Err(problem) = frame.check()
        {
            report!(Invalidity::Frame(problem));
        }
        let altitude = self.altitude.unwrap_or(0.0);
        if !(-MAX_ALTITUDE..=MAX_ALTITUDE).contains(&altitude) {
            report!(Invalidity::OutOfBounds {
                field: "altitude".into(),
                value: altitude,
                min: -MAX_ALTITUDE,
                max: MAX_ALTITUDE
            });
        }
        if let Some(v) = self.vertical_speed
            && let Some(e) = positive("vertical_speed", v).or_else(|| {
                (!(MIN_SPEED..=MAX_SPEED).contains(&v)).then(|| Invalidity::OutOfBounds {
                    field: "vertical_speed".into(),
                    value: v,
                    min: MIN_SPEED,
                    max: MAX_SPEED,
                })
            })
        {
            report!(e);
        }
        if let Some(h) = self.layer_spacing
            && !(h.is_finite() && h >= self.safety_distance.max(MIN_RANGE) && h <= MAX_ALTITUDE)
        {
            report!(Invalidity::OutOfBounds {
                field: "layer_spacing".into(),
                value: h,
                min: self.safety_distance.max(MIN_RANGE),
                max: MAX_ALTITUDE
            });
        }
        if field.is_some() && range_ok && safety_ok && self.sensing_range < safety {
            report!(Invalidity::RangeBelowSafety {
                range: self.sensing_range,
                safety
            });
        }
        let mut positions_needed = None;
        if let Some(field) = &field
            && range_ok
        {
            let count = position_count(field, self.sensing_range);
            if count > MAX_POSITIONS {
                report!(Invalidity::TooManyPositions {
                    range: self.sensing_range,
                    count,
                    limit: MAX_POSITIONS
                });
            } else if safety_ok && self.uavs.len() < count && !self.mixed_ranges() {
                // Merging only removes positions: with at least `count`
                // UAVs there are enough, and nothing need be built here.
                positions_needed = Some(
                    potential_positions(field, self.sensing_range, self.safety_distance).len(),
                );
            }
        }
        if self.uavs.is_empty() {
            report!(Invalidity::NoUavs);
        }
        if self.uavs.len() > MAX_UAVS {
            report!(Invalidity::TooManyUavs {
                count: self.uavs.len(),
                limit: MAX_UAVS
            });
            return;
        }
        let mut ids: HashMap<&str, usize> = HashMap::new();
        let mut coordinates_ok = true;
        let place = field.as_ref().map(|f| self.start_place(f));
        for (index, uav) in self.uavs.iter().enumerate() {
            if let Some(problem) = id_problem(&uav.id) {
                report!(Invalidity::BadId {
                    index,
                    id: uav.id.chars().take(64).collect(),
                    problem
                });
            }
            if let Some(&first) = ids.get(uav.id.as_str()) {
                report!(Invalidity::DuplicateId {
                    id: uav.id.clone(),
                    first,
                    second: index
                });
            } else {
                ids.insert(&uav.id, index);
            }
            if let Some(a) = uav.altitude
                && !(-MAX_ALTITUDE..=MAX_ALTITUDE).contains(&a)
            {
                report!(Invalidity::OutOfBounds {
                    field: format!("uavs[{index}].altitude"),
                    value: a,
                    min: -MAX_ALTITUDE,
                    max: MAX_ALTITUDE
                });
            }
            if let Some(v) = uav.speed {
                let name = format!("uavs[{index}].speed");
                if let Some(e) = positive(&name, v).or_else(|| {
                    (!(MIN_SPEED..=MAX_SPEED).contains(&v)).then(|| Invalidity::OutOfBounds {
                        field: name.clone(),
                        value: v,
                        min: MIN_SPEED,
                        max: MAX_SPEED,
                    })
                }) {
                    report!(e);
                }
            }
            if let Some(r) = uav.sensing_range {
                let name = format!("uavs[{index}].sensing_range");
                let least = MIN_RANGE.max(if safety_ok { safety } else { 0.0 });
                if let Some(e) = positive(&name, r).or_else(|| {
                    (!(least..=MAX_EXTENT).contains(&r)).then(|| Invalidity::OutOfBounds {
                        field: name.clone(),
                        value: r,
                        min: least,
                        max: MAX_EXTENT,
                    })
                }) {
                    report!(e);
                } else if let Some(field) = &field {
                    let count = position_count(field, r);
                    if count > MAX_POSITIONS {
                        report!(Invalidity::UavTooManyPositions {
                            index,
                            range: r,
                            count,
                            limit: MAX_POSITIONS
                        });
                    }
                }
            }
            let mut bounded = true;
            for (axis, value) in [("x", uav.x), ("y", uav.y)] {
                if !value.is_finite() {
                    coordinates_ok = false;
                    bounded = false;
                    report!(Invalidity::NonFiniteCoordinate {
                        index,
                        id: uav.id.clone(),
                        axis,
                        value
                    });
                } else if value.abs() > MAX_EXTENT {
                    bounded = false;
                    report!(Invalidity::OutOfBounds {
                        field: format!("uavs[{index}].{axis}"),
                        value,
                        min: -MAX_EXTENT,
                        max: MAX_EXTENT
                    });
                }
            }
            if let (Some(field), Some(place)) = (&field, &place)
                && bounded
                && !field.may_start_at(uav.start())
            {
                report!(Invalidity::OutsideRegion {
                    index,
                    id: uav.id.clone(),
                    x: uav.x,
                    y: uav.y,
                    place: place.clone()
                });
            }
        }
        if coordinates_ok && safety_ok {
            let mut stop = false;
            close_pairs(&self.starts(), safety, &mut |i, j, distance| {
                let e = Invalidity::TooClose {
                    first: self.uavs[i].id.clone(),
                    second: self.uavs[j].id.clone(),
                    distance,
                    safety,
                };
                stop = visit(e).is_break();
                if stop {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            });
            if stop {
                return;
            }
        }
        if let Some(need) = positions_needed
            && !self.uavs.is_empty()
            && self.uavs.len() < need
            && !self.mixed_ranges()
        {
            report!(Invalidity::TooFewUavs {
                have: self.uavs.len(),
                need
            });
        }
        // A mixed fleet: its range classes' positions together within the
        // limit, and one class whose UAVs (those with at least that range)
        // can fill the positions spaced that far apart.
        if let Some(field) = &field
            && range_ok
            && safety_ok
            && self.mixed_ranges()
            && self.uavs.iter().all(|u| {
                u.sensing_range
                    .is_none_or(|r| r >= safety && (MIN_RANGE..=MAX_EXTENT).contains(&r))
            })
        {
            let classes = self.range_classes();
            let count = classes
                .iter()
                .fold(0usize, |n, &r| n.saturating_add(position_count(field, r)));
            if count > MAX_POSITIONS {
                report!(Invalidity::ClassPositions {
                    classes: classes.len(),
                    count,
                    limit: MAX_POSITIONS
                });
            } else {
                let counts = self.class_counts(field);
                if counts.iter().all(|&(_, have, need)| have < need) {
                    let (range, have, need) = *counts
                        .iter()
                        .max_by(|a, b| {
                            (a.1 as f64 / a.2 as f64).total_cmp(&(b.1 as f64 / b.2 as f64))
                        })
                        .expect("a class");
                    report!(Invalidity::NoRangeClass { range, have, need });
                }
            }
        }
    }
}

impl Scenario {
    /// Per range class (longest first): the range, how many UAVs have at
    /// least that range, and how many positions spaced that far apart
    /// there are.
    fn class_counts(&self, field: &Field) -> Vec<(f64, usize, usize)> {
        let ranges: Vec<f64> = self.uavs.iter().map(|u| self.range_of(u)).collect();
        crate::solvers::mixed_ranges::range_classes(field, &ranges, self.safety_distance)
            .into_iter()
            .map(|c| (c.range, c.uavs, c.positions.len()))
            .collect()
    }
}

impl fmt::Display for Scenario {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let regions = self.outlines().len();
        write!(
            f,
            "{regions} region(s), r = {} m, {} UAVs",
            self.sensing_range,
            self.uavs.len()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario(uavs: &[(f64, f64)]) -> Scenario {
        Scenario::rectangle(
            100.0,
            100.0,
            80.0,
            uavs.iter()
                .enumerate()
                .map(|(i, &(x, y))| Uav::new(format!("u{}", i + 1), x, y))
                .collect(),
        )
    }

    #[test]
    fn defaults_apply() {
        let s = Scenario::from_json(
            r#"{"region":{"width":10,"height":10},"sensing_range":5,"uavs":[]}"#,
        )
        .unwrap();
        assert_eq!(s.safety_distance, DEFAULT_SAFETY_DISTANCE);
        assert_eq!(s.speed, DEFAULT_SPEED);
    }

    #[test]
    fn valid_scenario_passes() {
        // 100 × 100, r = 80: D = 141.4, points at 80 and T on each line: 4.
        let s = scenario(&[(10.0, 10.0), (20.0, 10.0), (30.0, 10.0), (40.0, 10.0)]);
        assert_eq!(s.check(), Ok(()));
    }

    #[test]
    fn first_or_all_problems() {
        let mut s = scenario(&[(10.0, 10.0), (11.0, 10.0), (200.0, 5.0)]);
        s.uavs[2].id = "u1".into();
        let all = s.invalidities();
        assert!(matches!(all[0], Invalidity::DuplicateId { .. }), "{all:?}");
        assert!(
            all.iter()
                .any(|e| matches!(e, Invalidity::OutsideRegion { index: 2, .. }))
        );
        assert!(all.iter().any(|e| matches!(e, Invalidity::TooClose { .. })));
        assert!(
            all.iter()
                .any(|e| matches!(e, Invalidity::TooFewUavs { have: 3, need: 4 }))
        );
        assert_eq!(s.check(), Err(all[0].clone()));
    }

    /// Files hold the exact doubles: writing and reading back changes no
    /// bit (serde_json's `float_roundtrip`; without it the parser may land
    /// one ulp off, and a re-read instance is not the same instance).
    #[test]
    fn json_round_trips_every_coordinate_exactly() {
        let mut state = 3;
        let uavs: Vec<(f64, f64)> = (0..500)
            .map(|_| {
                let x = crate::test_rng::splitmix(&mut state) * 1000.0;
                let y = crate::test_rng::splitmix(&mut state) * 1000.0;
                ((x * 1000.0).round() / 1000.0, y)
            })
            .collect();
        let s = scenario(&uavs);
        let back = Scenario::from_json(&s.to_json()).unwrap();
        for (a, b) in s.uavs.iter().zip(&back.uavs) {
            assert_eq!(
                (a.x.to_bits(), a.y.to_bits()),
                (b.x.to_bits(), b.y.to_bits())
            );
        }
        assert_eq!(back, s);
    }

    #[test]
    fn close_pairs_name_both_in_order() {
        let s = scenario(&[(10.0, 10.0), (50.0, 50.0), (12.0, 10.0), (90.0, 90.0)]);
        match s.check() {
            Err(Invalidity::TooClose {
                first,
                second,
                distance,
                ..
            }) => {
                assert_eq!(
                    (first.as_str(), second.as_str(), distance),
                    ("u1", "u3", 2.0)
                );
            }
            other => panic!("{other:?}"),
        }
    }

    fn parse(text: &str) -> Result<(), String> {
        let s = Scenario::from_json(text)?;
        s.check().map_err(|e| e.to_string())
    }

    #[test]
    fn polygon_and_region_rules_are_named() {
        let uav = r#""uavs": [{"id": "a", "x": 1, "y": 1}]"#;
        let cases = [
            (
                format!(
                    r#"{{"region": {{"polygon": [[0,0],[10,10],[10,0],[0,10]]}}, "sensing_range": 50, {uav}}}"#
                ),
                "field `region`: `polygon`: side 0",
            ),
            (
                format!(
                    r#"{{"region": {{"polygon": [[0,0],[10,0]]}}, "sensing_range": 50, {uav}}}"#
                ),
                "2 corners",
            ),
            (
                format!(
                    r#"{{"region": {{"width": 10, "height": 10, "polygon": [[0,0],[1,0],[0,1]]}}, "sensing_range": 50, {uav}}}"#
                ),
                "either `width` and `height` or `polygon`",
            ),
            (
                format!(r#"{{"sensing_range": 50, {uav}}}"#),
                "give `region`",
            ),
            (
                format!(
                    r#"{{"regions": [{{"id": "a", "width": 10, "height": 10}}, {{"id": "b", "polygon": [[5,5],[20,5],[20,20]]}}], "sensing_range": 50, {uav}}}"#
                ),
                "\"a\" and \"b\" overlap",
            ),
            (
                format!(
                    r#"{{"regions": [{{"id": "a", "width": 10, "height": 10}}, {{"id": "a", "polygon": [[20,0],[30,0],[30,10]]}}], "sensing_range": 50, {uav}}}"#
                ),
                "`regions[1].id`: \"a\" also names regions[0]",
            ),
            (
                format!(
                    r#"{{"regions": [{{"width": 10, "height": 10}}], "sensing_range": 50, {uav}}}"#
                ),
                "`regions[0].id`: missing",
            ),
            (
                format!(
                    r#"{{"region": {{"polygon": [[0,0],[1e9,0],[0,1]]}}, "sensing_range": 50, {uav}}}"#
                ),
                "`region.polygon[1][0]`",
            ),
            (
                format!(
                    r#"{{"region": {{"polygon": [[0,0],[10,0],[10,10],[5,2],[0,10]]}}, "layout": "diagonals", "sensing_range": 50, {uav}}}"#
                ),
                "spoke",
            ),
        ];
        for (text, needle) in cases {
            let e = parse(&text).unwrap_err();
            assert!(e.contains(needle), "{needle}: {e}");
        }
        // Touching regions (a shared side) do not overlap; a start outside
        // both is named.
        let ok = String::from(
            r#"{"regions": [{"id": "a", "width": 10, "height": 10}, {"id": "b", "polygon": [[10,0],[20,0],[20,10],[10,10]]}], "sensing_range": 50, "uavs": [{"id": "u", "x": 30, "y": 1}]}"#,
        );
        let e = parse(&ok).unwrap_err();
        assert!(e.contains("outside every region"), "{e}");
    }
}
