//! Legs flown as drones fly them: rest to rest, accelerating at `A` to a
//! cruise speed, cruising, braking at `A` (a *trapezoidal* speed profile;
//! a *triangle* when the leg is too short to reach the cruise speed).
//!
//! # The time law
//! A leg of length `L` flown in time `T` with acceleration `A` cruises at
//! ```text
//! v = (A·T − √(A²·T² − 4·A·L)) / 2
//! ```
//! (the smaller root of `T = L/v + v/A`, the duration of a trapezoid with
//! cruise speed `v`), which exists when `T ≥ 2·√(L/A)`, the triangle's
//! duration. With `τ = v/A` the time spent accelerating (and braking), the
//! distance covered after `t` seconds is
//! ```text
//! s(t) = A·t²/2                       for 0 ≤ t ≤ τ
//!      = v·t − v²/(2A)                for τ ≤ t ≤ T − τ
//!      = L − A·(T − t)²/2             for T − τ ≤ t ≤ T
//! ```
//! so `s(T) = L`, speed is continuous, and the UAV is at rest at both
//! ends. The fastest leg at a speed limit `v_max` cruises at
//! `min(v_max, √(A·L))` and lasts [`fastest_duration`]. A reader can
//! reproduce `s(t)` from `L`, `T` and `A` alone.
//!
//! # Tolerances
//! `v` is computed in the form `2·A·L / (A·T + √(A²T² − 4AL))`, free of
//! cancellation when `A·T² ≫ L`; a discriminant that rounds below zero for
//! a leg at its triangle's duration (`T = 2√(L/A)` computed) is taken as
//! zero when it is within `1e-12` of `A²T²`, and the leg is refused below
//! that ([`cruise_speed`] gives `None`).

/// The duration of the fastest rest-to-rest leg of length `length` with
/// acceleration `accel` and speed limit `speed`: `L/v + v/A` when the leg
/// is long enough to reach `v` (`L ≥ v²/A`), else the triangle's
/// `2·√(L/A)`.
///
/// # Panics
/// When `accel` or `speed` is not positive (the scenario's bounds keep
/// them positive and finite).
///
/// # Examples
/// ```
/// use cofre::flight::profile::fastest_duration;
/// // 100 m at 10 m/s, 2 m/s²: 5 s up to speed (25 m), 5 s down, 5 s cruising.
/// assert_eq!(fastest_duration(100.0, 2.0, 10.0), 15.0);
/// // 16 m never reaches 10 m/s: a triangle of 2·√(16/2) s.
/// assert!((fastest_duration(16.0, 2.0, 10.0) - 2.0 * 8f64.sqrt()).abs() < 1e-12);
/// ```
pub fn fastest_duration(length: f64, accel: f64, speed: f64) -> f64 {
    assert!(
        accel > 0.0 && speed > 0.0,
        "accel and speed must be positive"
    );
    if length <= 0.0 {
        return 0.0;
    }
    if length * accel >= speed * speed {
        length / speed + speed / accel
    } else {
        2.0 * (length / accel).sqrt()
    }
}

/// The cruise speed of the rest-to-rest leg of length `length` flown in
/// `duration` seconds with acceleration `accel` (see the module docs), or
/// `None` when no such leg exists (`duration` below the triangle's
/// `2·√(L/A)`, or not positive for a leg of positive length). A leg of
/// length 0 cruises at 0.
///
/// # Examples
/// ```
/// use cofre::flight::profile::cruise_speed;
/// // The 15 s leg of 100 m at 2 m/s² cruises at 10 m/s; stretched to 25 s, slower.
/// assert!((cruise_speed(100.0, 15.0, 2.0).unwrap() - 10.0).abs() < 1e-12);
/// assert!(cruise_speed(100.0, 25.0, 2.0).unwrap() < 10.0);
/// // 100 m cannot be flown rest to rest in 10 s at 2 m/s² (the triangle takes 14.1 s).
/// assert_eq!(cruise_speed(100.0, 10.0, 2.0), None);
/// ```
pub fn cruise_speed(length: f64, duration: f64, accel: f64) -> Option<f64> {
    if length <= 0.0 {
        return Some(0.0);
    }
    if duration.is_nan() || duration <= 0.0 || accel.is_nan() || accel <= 0.0 {
        return None;
    }
    let at = accel * duration;
    let mut discriminant = at * at - 4.0 * accel * length;
    if discriminant < 0.0 {
        if discriminant < -1e-12 * at * at {
            return None;
        }
        discriminant = 0.0;
    }
    Some(2.0 * accel * length / (at + discriminant.sqrt()))
}

/// One rest-to-rest leg in time: its length, duration, acceleration and
/// cruise speed ([`Leg::fitted`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leg {
    /// Metres.
    pub length: f64,
    /// Seconds.
    pub duration: f64,
    /// m/s², while accelerating and braking.
    pub accel: f64,
    /// m/s, the cruise speed.
    pub cruise: f64,
}

impl Leg {
    /// The leg of `length` metres flown in `duration` seconds with
    /// acceleration `accel`; `None` when it cannot be flown so
    /// ([`cruise_speed`]).
    ///
    /// # Examples
    /// ```
    /// use cofre::flight::profile::Leg;
    /// let leg = Leg::fitted(100.0, 15.0, 2.0).unwrap();
    /// assert_eq!(leg.distance(5.0), 25.0);   // accelerated for 5 s
    /// assert_eq!(leg.distance(7.5), 50.0);   // half way, cruising
    /// assert_eq!(leg.distance(15.0), 100.0);
    /// ```
    pub fn fitted(length: f64, duration: f64, accel: f64) -> Option<Leg> {
        Some(Leg {
            length: length.max(0.0),
            duration,
            accel,
            cruise: cruise_speed(length, duration, accel)?,
        })
    }

    /// The time spent accelerating (and, the same, braking).
    pub fn ramp(&self) -> f64 {
        if self.length <= 0.0 {
            0.0
        } else {
            (self.cruise / self.accel).min(self.duration / 2.0)
        }
    }

    /// The distance covered `t` seconds after the leg begins (clamped to
    /// `[0, duration]`), the time law `s(t)` of the module docs.
    pub fn distance(&self, t: f64) -> f64 {
        if self.length <= 0.0 {
            return 0.0;
        }
        let t = t.clamp(0.0, self.duration);
        let (a, v, ramp) = (self.accel, self.cruise, self.ramp());
        let s = if t <= ramp {
            a * t * t / 2.0
        } else if t >= self.duration - ramp {
            let left = self.duration - t;
            self.length - a * left * left / 2.0
        } else {
            v * t - v * v / (2.0 * a)
        };
        s.clamp(0.0, self.length)
    }

    /// The leg's three pieces, each `(start, distance, speed, accel)` at its
    /// start, relative to the leg's start: accelerating, cruising (of
    /// length 0 for a triangle), braking. On each, the distance is
    /// `distance + speed·τ + accel·τ²/2`.
    pub fn pieces(&self) -> [(f64, f64, f64, f64); 3] {
        let ramp = self.ramp();
        let end = self.duration - ramp;
        [
            (0.0, 0.0, 0.0, self.accel),
            (ramp, self.distance(ramp), self.cruise, 0.0),
            (end, self.distance(end), self.cruise, -self.accel),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::splitmix;

    #[test]
    fn the_law_is_continuous_and_ends_at_rest_at_the_end() {
        let mut state = 5;
        let mut r = || splitmix(&mut state);
        for _ in 0..500 {
            let (length, accel, speed) = (r() * 500.0, 0.2 + r() * 5.0, 0.5 + r() * 20.0);
            let fastest = fastest_duration(length, accel, speed);
            let duration = fastest * (1.0 + r() * 2.0);
            let leg = Leg::fitted(length, duration, accel).unwrap();
            assert!(leg.cruise <= speed * (1.0 + 1e-12), "{leg:?} above {speed}");
            assert!((leg.distance(duration) - length).abs() <= 1e-9 * length.max(1.0));
            // Speeds by finite differences never exceed the cruise speed,
            // and the distance never decreases.
            let mut last = 0.0;
            for k in 1..=400 {
                let t = duration * k as f64 / 400.0;
                let s = leg.distance(t);
                assert!(s >= last - 1e-9);
                assert!((s - last) / (duration / 400.0) <= leg.cruise * (1.0 + 1e-6) + 1e-9);
                last = s;
            }
            // The pieces agree with the law, each up to the next one.
            let pieces = leg.pieces();
            for (k, &(start, s0, v0, a)) in pieces.iter().enumerate() {
                let end = pieces.get(k + 1).map_or(duration, |p| p.0);
                for frac in [0.0, 0.3, 0.7, 1.0] {
                    let t = start + frac * (end - start);
                    let expected = s0 + v0 * (t - start) + a * (t - start).powi(2) / 2.0;
                    assert!(
                        (leg.distance(t) - expected).abs() <= 1e-7 * length.max(1.0),
                        "{leg:?} at {t}"
                    );
                }
            }
            // The fastest leg is feasible, and faster ones are not.
            assert!(cruise_speed(length, fastest, accel).is_some());
            if length > 1e-6 {
                assert!(cruise_speed(length, fastest * 0.99, accel).is_none_or(|v| v > speed));
            }
        }
    }

    #[test]
    fn a_triangle_at_its_own_duration_is_feasible_to_rounding() {
        for (l, a) in [(16.0f64, 2.0f64), (1e-3, 3.0), (7_000.0, 0.3)] {
            let t = 2.0 * (l / a).sqrt();
            let v = cruise_speed(l, t, a).expect("feasible");
            assert!((v - (a * l).sqrt()).abs() <= 1e-6 * v, "{v}");
        }
    }
}
