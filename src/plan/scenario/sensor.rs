//! The sensing range a scenario's downward sensor cone gives, and the
//! formation altitude asked for on the command line.

use super::file::ScenarioFile;
use super::{MAX_ALTITUDE, MAX_EXTENT};
use crate::geometry::Num;

/// A formation altitude asked for (the command line's `--altitude`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Altitude {
    /// The altitude of the sensor's largest footprint.
    Auto,
    /// This many metres.
    Metres(f64),
}

/// Text that is neither `auto` nor a finite number of metres.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{text:?} is not `auto` or a number of metres")]
pub struct AltitudeParseError {
    /// The text (its first 40 characters).
    pub text: String,
}

impl std::str::FromStr for Altitude {
    type Err = AltitudeParseError;

    /// `auto` or a finite number of metres.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::Altitude;
    /// assert_eq!("auto".parse::<Altitude>(), Ok(Altitude::Auto));
    /// assert_eq!("120".parse::<Altitude>(), Ok(Altitude::Metres(120.0)));
    /// assert!("high".parse::<Altitude>().is_err());
    /// ```
    fn from_str(s: &str) -> Result<Altitude, AltitudeParseError> {
        match s {
            "auto" => Ok(Altitude::Auto),
            _ => match s.parse::<f64>() {
                Ok(h) if h.is_finite() => Ok(Altitude::Metres(h)),
                _ => Err(AltitudeParseError {
                    text: s.chars().take(40).collect(),
                }),
            },
        }
    }
}

/// Why a scenario's sensor gives no sensing range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SensorError {
    /// Neither a `sensing_range` nor a `sensor`.
    #[error("missing field `sensing_range` (or give a `sensor`)")]
    MissingRange,
    /// The cone itself is malformed.
    #[error("field `{field}`: {problem}")]
    Cone {
        /// The cone's field.
        field: &'static str,
        /// What is wrong.
        problem: String,
    },
    /// The best altitude lies above [`MAX_ALTITUDE`].
    #[error(
        "field `sensor.max_range`: {} puts the best altitude at {} m, above the highest formation altitude {} m; give `sensor.max_altitude`",
        Num(*.max_range), Num(*.altitude), Num(MAX_ALTITUDE)
    )]
    BestTooHigh {
        /// The cone's range.
        max_range: f64,
        /// The best altitude.
        altitude: f64,
    },
    /// From the best altitude of its band, the cone sees nothing.
    #[error(
        "field `sensor`: from the best altitude {} m in its band the cone (half-angle {}°, range {} m) sees nothing on the ground",
        Num(*.altitude), Num(*.half_angle_deg), Num(*.max_range)
    )]
    BlindAtBest {
        /// The best altitude.
        altitude: f64,
        /// The cone's half-angle, degrees.
        half_angle_deg: f64,
        /// The cone's range.
        max_range: f64,
    },
    /// The altitude lies outside the sensor's band.
    #[error(
        "field `altitude`: {} is outside the sensor's band [{}, {}] m",
        Num(*.altitude), Num(*.low), Num(*.high)
    )]
    OutsideBand {
        /// The altitude.
        altitude: f64,
        /// The band's floor.
        low: f64,
        /// The band's ceiling.
        high: f64,
    },
    /// The footprint is larger than any sensing range.
    #[error(
        "field `sensor.max_range`: the footprint {} m at altitude {} m is above the largest sensing range {} m",
        Num(*.footprint), Num(*.altitude), Num(MAX_EXTENT)
    )]
    FootprintTooLarge {
        /// The footprint.
        footprint: f64,
        /// The altitude.
        altitude: f64,
    },
    /// From the altitude the sensor sees nothing.
    #[error(
        "field `altitude`: from {} m the sensor (range {} m) sees nothing on the ground",
        Num(*.altitude), Num(*.max_range)
    )]
    Blind {
        /// The altitude.
        altitude: f64,
        /// The cone's range.
        max_range: f64,
    },
    /// A `sensing_range` beside the sensor disagrees with its footprint.
    #[error(
        "field `sensing_range`: {} disagrees with the sensor's footprint {} m at altitude {} m; give one or the other",
        Num(*.range), Num(*.footprint), Num(*.altitude)
    )]
    Disagrees {
        /// The range given.
        range: f64,
        /// The footprint.
        footprint: f64,
        /// The altitude.
        altitude: f64,
    },
}

/// Why a scenario cannot be flown at an asked-for altitude.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AltitudeError {
    /// `auto` asks for a sensor's best altitude, and there is no sensor.
    #[error("the scenario has no `sensor` whose footprint the altitude changes")]
    AutoWithoutSensor,
    /// At that altitude the sensor gives no range.
    #[error(transparent)]
    Sensor(#[from] SensorError),
}

impl ScenarioFile {
    /// Puts the sensing range in from the `sensor`, when there is one: its
    /// footprint at `altitude`, and with no `altitude` the altitude of the
    /// largest footprint in the sensor's band (which this sets). A
    /// `sensing_range` given beside a sensor must agree with it (to 1e-9
    /// relative: files cofre wrote carry both). Without a sensor,
    /// `sensing_range` is required. Resolving twice changes nothing.
    ///
    /// # Errors
    /// [`SensorError`]: no `sensing_range` and no `sensor`, a bad cone, an
    /// altitude outside the band or from which the sensor sees nothing, or
    /// a disagreeing `sensing_range`.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::ScenarioFile;
    /// let s = ScenarioFile::from_json(r#"{"region": {"width": 1000, "height": 1000},
    ///     "sensor": {"half_angle_deg": 40, "max_range": 200},
    ///     "uavs": [{"id": "u1", "x": 5, "y": 5}]}"#).unwrap();
    /// let h = s.altitude.unwrap();
    /// assert!((h - 200.0 * 40f64.to_radians().cos()).abs() < 1e-9);
    /// assert!((s.sensing_range.unwrap() - 200.0 * 40f64.to_radians().sin()).abs() < 1e-9);
    /// ```
    pub fn resolve_sensor(&mut self) -> Result<(), SensorError> {
        let Some(cone) = self.sensor else {
            return match self.sensing_range {
                None => Err(SensorError::MissingRange),
                Some(_) => Ok(()),
            };
        };
        if let Some((field, why)) = cone.problem() {
            return Err(SensorError::Cone {
                field,
                problem: why,
            });
        }
        let (lo, hi) = cone.band();
        let h = match self.altitude {
            // Chosen here: a bad choice is the sensor's, not an altitude the
            // user never wrote.
            None => {
                let h = cone.best_altitude();
                let footprint = cone.footprint(h);
                if h > MAX_ALTITUDE {
                    return Err(SensorError::BestTooHigh {
                        max_range: cone.max_range,
                        altitude: h,
                    });
                }
                if footprint.is_nan() || footprint <= 0.0 {
                    return Err(SensorError::BlindAtBest {
                        altitude: h,
                        half_angle_deg: cone.half_angle_deg,
                        max_range: cone.max_range,
                    });
                }
                h
            }
            Some(h) if !(lo..=hi).contains(&h) => {
                return Err(SensorError::OutsideBand {
                    altitude: h,
                    low: lo,
                    high: hi,
                });
            }
            Some(h) => h,
        };
        let footprint = cone.footprint(h);
        if footprint > MAX_EXTENT {
            return Err(SensorError::FootprintTooLarge {
                footprint,
                altitude: h,
            });
        }
        if footprint.is_nan() || footprint <= 0.0 {
            return Err(SensorError::Blind {
                altitude: h,
                max_range: cone.max_range,
            });
        }
        if let Some(range) = self.sensing_range
            && (range - footprint).abs() > 1e-9 * footprint
        {
            return Err(SensorError::Disagrees {
                range,
                footprint,
                altitude: h,
            });
        }
        self.altitude = Some(h);
        self.sensing_range = Some(footprint);
        Ok(())
    }

    /// This scenario flown at another formation altitude ([`Altitude`]):
    /// with a `sensor`, the range is its footprint there, and
    /// [`Altitude::Auto`] takes the altitude of the largest footprint in
    /// the sensor's band (the fewest positions); without one, the altitude
    /// is only where the formation flies.
    ///
    /// # Errors
    /// [`AltitudeError`]: `auto` without a sensor, or what
    /// [`ScenarioFile::resolve_sensor`] finds at the altitude.
    ///
    /// # Examples
    /// ```
    /// use cofre::plan::scenario::{Altitude, ScenarioFile};
    /// let s = ScenarioFile::from_json(r#"{"region": {"width": 1000, "height": 1000},
    ///     "sensor": {"half_angle_deg": 40, "max_range": 200}, "altitude": 100,
    ///     "uavs": [{"id": "u1", "x": 5, "y": 5}]}"#).unwrap();
    /// let r = s.sensing_range.unwrap();
    /// assert!((r - 100.0 * 40f64.to_radians().tan()).abs() < 1e-9);
    /// let best = s.with_altitude(Altitude::Auto).unwrap();
    /// assert!((best.altitude.unwrap() - 200.0 * 40f64.to_radians().cos()).abs() < 1e-9);
    /// assert!(best.sensing_range.unwrap() > r);
    /// ```
    pub fn with_altitude(mut self, altitude: Altitude) -> Result<ScenarioFile, AltitudeError> {
        match (altitude, self.sensor.is_some()) {
            (Altitude::Auto, false) => return Err(AltitudeError::AutoWithoutSensor),
            (Altitude::Auto, true) => self.altitude = None,
            (Altitude::Metres(h), _) => self.altitude = Some(h),
        }
        if self.sensor.is_some() {
            self.sensing_range = None;
            self.resolve_sensor()?;
        }
        Ok(self)
    }
}
