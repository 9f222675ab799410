//! The scenario file: the region, the UAVs and their parameters; reading it
//! and validating it.
//!
//! ```json
//! {"region": {"width": 1000, "height": 1000}, "sensing_range": 180,
//!  "safety_distance": 3.0, "speed": 10.0,
//!  "uavs": [{"id": "u1", "x": 12.5, "y": 900.1}]}
//! ```
//! `safety_distance` (minimum centre-to-centre distance, metres) defaults to
//! 3.0 and `speed` (m/s) to 10.0. Unknown fields are rejected.

use crate::barrier::potential_positions::{
    PotentialPosition, points_per_line, potential_positions,
};
use crate::barrier::region::Region;
use crate::geometry::Point;
use crate::geometry::point_grid::close_pairs;
use crate::plan::input::{InputError, parse_json, read_text};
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
/// The most potential positions a scenario may produce.
pub const MAX_POSITIONS: usize = 2_000_000;
/// The most UAVs a scenario may hold.
pub const MAX_UAVS: usize = 2_000_000;
/// The largest coordinate or extent, metres (10,000 km: a continent).
pub const MAX_EXTENT: f64 = 1e7;
/// The least sensing range, metres (a millimetre).
pub const MIN_RANGE: f64 = 1e-3;
/// The largest speed, m/s.
pub const MAX_SPEED: f64 = 1e4;
/// The least speed, m/s.
pub const MIN_SPEED: f64 = 1e-3;
/// The longest UAV id, in bytes.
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
}

impl Uav {
    /// The start as a point.
    pub fn start(&self) -> Point {
        Point::new(self.x, self.y)
    }
}

/// A planning problem as read from a scenario file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The region `[0, width] × [0, height]`.
    #[serde(deserialize_with = "crate::plan::input::object")]
    pub region: Region,
    /// Sensing range `r` of every UAV, metres.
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
}

/// One problem with a scenario, naming the field and the value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Invalidity {
    /// A quantity that must be finite and positive is not.
    #[error("field `{field}`: must be a finite number greater than 0, got {value}")]
    NotPositive {
        /// Field path.
        field: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A number outside the bounds cofre accepts.
    #[error("field `{field}`: {value} is outside [{min}, {max}]")]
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
    /// A UAV id that is empty, too long, or holds control characters.
    #[error("field `uavs[{index}].id`: {problem}: {id:?}")]
    BadId {
        /// Index in `uavs`.
        index: usize,
        /// The id, escaped.
        id: String,
        /// What is wrong with it.
        problem: &'static str,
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
    #[error("field `safety_distance`: must be a finite number at least 0, got {0}")]
    BadSafetyDistance(f64),
    /// The sensing range is below the safety distance.
    #[error(
        "field `sensing_range`: {range} is below `safety_distance` {safety}; positions r apart could not host UAVs"
    )]
    RangeBelowSafety {
        /// Sensing range.
        range: f64,
        /// Safety distance.
        safety: f64,
    },
    /// Too many potential positions would be generated.
    #[error(
        "field `sensing_range`: {range} gives {count} potential positions, more than the limit of {limit}"
    )]
    TooManyPositions {
        /// Sensing range.
        range: f64,
        /// Positions it would make.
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
    /// A UAV starts outside the region.
    #[error(
        "field `uavs[{index}]` (id \"{id}\"): start ({x}, {y}) is outside the region [0, {width}] × [0, {height}]"
    )]
    OutsideRegion {
        /// Index in `uavs`.
        index: usize,
        /// UAV id.
        id: String,
        /// Start x.
        x: f64,
        /// Start y.
        y: f64,
        /// Region width.
        width: f64,
        /// Region height.
        height: f64,
    },
    /// Two UAVs start closer than the safety distance.
    #[error(
        "field `uavs`: \"{first}\" and \"{second}\" start {distance} m apart, closer than `safety_distance` {safety}"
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
    #[error("{path}: {invalidity}")]
    Invalid {
        /// The file.
        path: String,
        /// The first problem.
        invalidity: Invalidity,
    },
}

impl Scenario {
    /// Parses a scenario from JSON text without validating it.
    ///
    /// # Errors
    /// serde's message (naming the line, column and field) on malformed JSON,
    /// a missing or unknown field, or a value of the wrong type.
    pub fn from_json(text: &str) -> Result<Scenario, String> {
        #[derive(Deserialize)]
        #[serde(transparent)]
        struct File(#[serde(deserialize_with = "crate::plan::input::object")] Scenario);
        parse_json::<File>(text.strip_prefix('\u{feff}').unwrap_or(text)).map(|f| f.0)
    }

    /// Reads and validates a scenario file.
    ///
    /// # Errors
    /// [`ScenarioError`] naming the file and the first problem.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let shown = path.display().to_string();
        let text = read_text(path)?;
        let scenario = Scenario::from_json(&text).map_err(|message| ScenarioError::Parse {
            path: shown.clone(),
            message,
        })?;
        scenario
            .check()
            .map_err(|invalidity| ScenarioError::Invalid {
                path: shown,
                invalidity,
            })?;
        Ok(scenario)
    }

    /// The UAVs' starts, in input order.
    pub fn starts(&self) -> Vec<Point> {
        self.uavs.iter().map(Uav::start).collect()
    }

    /// The potential positions of this scenario's barrier (Algorithm 1).
    ///
    /// # Panics
    /// When the region or range is not positive; validate first.
    pub fn positions(&self) -> Vec<PotentialPosition> {
        potential_positions(&self.region, self.sensing_range, self.safety_distance)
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
}

fn positive(field: &'static str, value: f64) -> Option<Invalidity> {
    (!(value.is_finite() && value > 0.0)).then_some(Invalidity::NotPositive { field, value })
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
        let mut shape_ok = true;
        for (field, value, min, max) in [
            ("region.width", self.region.width, 0.0, MAX_EXTENT),
            ("region.height", self.region.height, 0.0, MAX_EXTENT),
            ("sensing_range", self.sensing_range, MIN_RANGE, MAX_EXTENT),
            ("speed", self.speed, MIN_SPEED, MAX_SPEED),
        ] {
            let problem = positive(field, value).or_else(|| {
                (value < min || value > max).then(|| Invalidity::OutOfBounds {
                    field: field.to_string(),
                    value,
                    min,
                    max,
                })
            });
            if let Some(e) = problem {
                shape_ok &= field == "speed";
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
        if shape_ok && safety_ok && self.sensing_range < safety {
            report!(Invalidity::RangeBelowSafety {
                range: self.sensing_range,
                safety
            });
        }
        let mut positions_needed = None;
        if shape_ok {
            let per_line = points_per_line(self.region.diagonal_length(), self.sensing_range);
            if per_line.saturating_mul(2) > MAX_POSITIONS {
                report!(Invalidity::TooManyPositions {
                    range: self.sensing_range,
                    count: per_line.saturating_mul(2),
                    limit: MAX_POSITIONS
                });
            } else if safety_ok {
                positions_needed = Some(self.positions().len());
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
        for (index, uav) in self.uavs.iter().enumerate() {
            let id_problem = if uav.id.is_empty() {
                Some("empty")
            } else if uav.id.len() > MAX_ID_BYTES {
                Some("longer than 256 bytes")
            } else if uav.id.chars().any(char::is_control) {
                Some("holds a control character")
            } else {
                None
            };
            if let Some(problem) = id_problem {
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
            for (axis, value) in [("x", uav.x), ("y", uav.y)] {
                if !value.is_finite() {
                    coordinates_ok = false;
                    report!(Invalidity::NonFiniteCoordinate {
                        index,
                        id: uav.id.clone(),
                        axis,
                        value
                    });
                }
            }
            if shape_ok
                && uav.x.is_finite()
                && uav.y.is_finite()
                && !self.region.contains(uav.start())
            {
                report!(Invalidity::OutsideRegion {
                    index,
                    id: uav.id.clone(),
                    x: uav.x,
                    y: uav.y,
                    width: self.region.width,
                    height: self.region.height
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
        {
            report!(Invalidity::TooFewUavs {
                have: self.uavs.len(),
                need
            });
        }
    }
}

impl fmt::Display for Scenario {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} × {} m, r = {} m, {} UAVs",
            self.region.width,
            self.region.height,
            self.sensing_range,
            self.uavs.len()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario(uavs: &[(f64, f64)]) -> Scenario {
        Scenario {
            region: Region::new(100.0, 100.0),
            sensing_range: 80.0,
            safety_distance: 3.0,
            speed: 10.0,
            uavs: uavs
                .iter()
                .enumerate()
                .map(|(i, &(x, y))| Uav {
                    id: format!("u{}", i + 1),
                    x,
                    y,
                })
                .collect(),
        }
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
}
