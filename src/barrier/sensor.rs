//! Altitude-dependent sensing: a downward sensor cone instead of a disk.
//!
//! A UAV at height `h` above the ground with a sensor of half-angle `θ` and
//! slant range `R` sees the ground within `h·tan θ` of the point below it
//! (the cone's edge), and no farther than `√(R² − h²)` (the range's reach on
//! the ground). Its ground footprint is the disk of radius
//!
//! `ρ(h) = min(h·tan θ, √(R² − h²))` for `0 ≤ h < R`, and `0` from `h = R` on,
//!
//! which is what every barrier computation uses as the sensing range `r`.
//!
//! # The best altitude
//! On `[0, R]`, `h·tan θ` increases from 0 and `√(R² − h²)` decreases to 0,
//! so their minimum increases up to the height where they are equal and
//! decreases after it: `ρ` is unimodal. They are equal where
//! `h²·tan²θ = R² − h²`, i.e. `h²(1 + tan²θ) = R²`, i.e. `h* = R·cos θ`,
//! where `ρ(h*) = R·sin θ`. Over an allowed band `[a, b]` the best height is
//! therefore `h*` clamped to the band ([`Cone::best_altitude`]); the tests
//! check it against a fine scan of the band. A larger footprint means fewer
//! positions (Algorithm 1 spaces them `r` apart), so fewer UAVs.
//!
//! Tolerances: none beyond floating point; `ρ` is evaluated as written.

use crate::geometry::Num;
use serde::{Deserialize, Serialize};

/// A downward sensor cone (`"sensor"` in a scenario).
///
/// # Examples
/// ```
/// use cofre::barrier::sensor::Cone;
/// let cone = Cone { half_angle_deg: 40.0, max_range: 200.0, min_altitude: None, max_altitude: None };
/// let h = cone.best_altitude();
/// assert!((h - 200.0 * 40f64.to_radians().cos()).abs() < 1e-9);
/// assert!((cone.footprint(h) - 200.0 * 40f64.to_radians().sin()).abs() < 1e-9);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cone {
    /// Half-angle of the cone from the vertical, degrees, in (0, 90).
    pub half_angle_deg: f64,
    /// Slant range of the sensor, metres.
    pub max_range: f64,
    /// The lowest formation altitude allowed (default 0), metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_altitude: Option<f64>,
    /// The highest formation altitude allowed (default: the slant range),
    /// metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_altitude: Option<f64>,
}

impl Cone {
    /// The ground footprint radius at height `h` (metres; 0 at or below the
    /// ground and from the slant range up).
    ///
    /// # Examples
    /// ```
    /// use cofre::barrier::sensor::Cone;
    /// let cone = Cone { half_angle_deg: 45.0, max_range: 100.0, min_altitude: None, max_altitude: None };
    /// assert!((cone.footprint(30.0) - 30.0).abs() < 1e-9); // the cone's edge binds
    /// assert!((cone.footprint(80.0) - 60.0).abs() < 1e-9); // the range binds
    /// assert_eq!(cone.footprint(100.0), 0.0);
    /// ```
    pub fn footprint(&self, h: f64) -> f64 {
        if !(h > 0.0 && h < self.max_range) {
            return 0.0;
        }
        let edge = h * self.half_angle_deg.to_radians().tan();
        let reach = ((self.max_range - h) * (self.max_range + h)).sqrt();
        edge.min(reach)
    }

    /// The allowed band of formation altitudes, `[min_altitude,
    /// max_altitude]` with their defaults.
    pub fn band(&self) -> (f64, f64) {
        (
            self.min_altitude.unwrap_or(0.0),
            self.max_altitude.unwrap_or(self.max_range),
        )
    }

    /// The altitude of the largest footprint within the band: `R·cos θ`
    /// clamped to it (see the module docs).
    pub fn best_altitude(&self) -> f64 {
        let (a, b) = self.band();
        (self.max_range * self.half_angle_deg.to_radians().cos()).clamp(a, b)
    }

    /// What is wrong with this cone, if anything: the field and why.
    pub fn problem(&self) -> Option<(&'static str, String)> {
        let a = self.half_angle_deg;
        if !(a.is_finite() && a > 0.0 && a < 90.0) {
            return Some((
                "sensor.half_angle_deg",
                format!(
                    "{} is not an angle strictly between 0 and 90 degrees",
                    Num(a)
                ),
            ));
        }
        let r = self.max_range;
        if !(r.is_finite() && r > 0.0) {
            return Some((
                "sensor.max_range",
                format!("{} is not a positive number of metres", Num(r)),
            ));
        }
        let (lo, hi) = self.band();
        for (field, v) in [("sensor.min_altitude", lo), ("sensor.max_altitude", hi)] {
            if !(v.is_finite() && v >= 0.0) {
                return Some((field, format!("{} is not a height of 0 m or more", Num(v))));
            }
        }
        if lo > hi {
            return Some((
                "sensor.min_altitude",
                format!("{} is above max_altitude {}", Num(lo), Num(hi)),
            ));
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_best_altitude_beats_a_fine_scan_of_the_band() {
        for (angle, range, band) in [
            (40.0, 200.0, (None, None)),
            (20.0, 150.0, (None, None)),
            (70.0, 120.0, (Some(10.0), Some(30.0))),
            (30.0, 500.0, (Some(450.0), None)),
            (60.0, 90.0, (Some(0.0), Some(90.0))),
        ] {
            let cone = Cone {
                half_angle_deg: angle,
                max_range: range,
                min_altitude: band.0,
                max_altitude: band.1,
            };
            assert!(cone.problem().is_none());
            let (a, b) = cone.band();
            let best = cone.best_altitude();
            assert!((a..=b).contains(&best));
            let scan = (0..=20_000)
                .map(|i| cone.footprint(a + (b - a) * i as f64 / 20_000.0))
                .fold(0.0, f64::max);
            let got = cone.footprint(best);
            assert!(
                got >= scan * (1.0 - 1e-12),
                "{angle}°, {range} m: {got} < {scan}"
            );
            assert!(
                got <= scan + (b - a) / 20_000.0 * 3.0,
                "the scan brackets it"
            );
        }
    }

    #[test]
    fn footprint_is_the_smaller_of_the_edge_and_the_reach() {
        let cone = Cone {
            half_angle_deg: 30.0,
            max_range: 100.0,
            min_altitude: None,
            max_altitude: None,
        };
        for h in [1.0, 20.0, 50.0, 86.0, 87.0, 99.0] {
            let edge = h * (30f64).to_radians().tan();
            let reach = (100.0f64 * 100.0 - h * h).sqrt();
            assert!((cone.footprint(h) - edge.min(reach)).abs() <= 1e-9 * edge.max(reach));
        }
        assert_eq!(cone.footprint(0.0), 0.0);
        assert_eq!(cone.footprint(-5.0), 0.0);
        assert_eq!(cone.footprint(f64::NAN), 0.0);
        for bad in [0.0, 90.0, -1.0, f64::NAN] {
            assert!(
                Cone {
                    half_angle_deg: bad,
                    ..cone
                }
                .problem()
                .is_some()
            );
        }
        assert!(
            Cone {
                min_altitude: Some(50.0),
                max_altitude: Some(40.0),
                ..cone
            }
            .problem()
            .is_some()
        );
    }
}
