//! How a UAV moves in time: it waits at its start until `depart`, flies a
//! straight line at constant speed, arrives at `arrive`, then hovers there
//! for ever. Idle UAVs never leave their starts.

use crate::geometry::Point;

/// One UAV's motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trajectory {
    /// Where it waits until `depart`.
    pub from: Point,
    /// Where it hovers from `arrive` on.
    pub to: Point,
    /// Departure time, seconds (≥ 0).
    pub depart: f64,
    /// Arrival time, seconds (≥ `depart`; equal for a zero-length move).
    pub arrive: f64,
}

impl Trajectory {
    /// A UAV that stays at `at` the whole time.
    pub fn stationary(at: Point) -> Trajectory {
        Trajectory {
            from: at,
            to: at,
            depart: 0.0,
            arrive: 0.0,
        }
    }

    /// Where the UAV is at time `t`.
    ///
    /// # Examples
    /// ```
    /// use cofre::geometry::Point;
    /// use cofre::flight::motion::Trajectory;
    /// let m = Trajectory { from: Point::new(0.0, 0.0), to: Point::new(10.0, 0.0), depart: 1.0, arrive: 3.0 };
    /// assert_eq!(m.at(0.0), Point::new(0.0, 0.0));
    /// assert_eq!(m.at(2.0), Point::new(5.0, 0.0));
    /// assert_eq!(m.at(9.0), Point::new(10.0, 0.0));
    /// ```
    pub fn at(&self, t: f64) -> Point {
        if t <= self.depart {
            self.from
        } else if t >= self.arrive {
            self.to
        } else {
            self.from
                .lerp(self.to, (t - self.depart) / (self.arrive - self.depart))
        }
    }

    /// The velocity during `(depart, arrive)`, zero outside.
    fn velocity(&self) -> (f64, f64) {
        let span = self.arrive - self.depart;
        if span > 0.0 {
            (
                (self.to.x - self.from.x) / span,
                (self.to.y - self.from.y) / span,
            )
        } else {
            (0.0, 0.0)
        }
    }

    /// The velocity in force on the open interval starting at `t`.
    fn velocity_after(&self, t: f64) -> (f64, f64) {
        if t >= self.depart && t < self.arrive {
            self.velocity()
        } else {
            (0.0, 0.0)
        }
    }

    /// The axis-aligned box it sweeps.
    pub fn bounds(&self) -> (Point, Point) {
        (
            Point::new(self.from.x.min(self.to.x), self.from.y.min(self.to.y)),
            Point::new(self.from.x.max(self.to.x), self.from.y.max(self.to.y)),
        )
    }
}

/// The closest approach of two UAVs over all time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Closest {
    /// Their least centre-to-centre distance.
    pub distance: f64,
    /// The first instant at which it occurs.
    pub time: f64,
}

/// The exact closest approach of two trajectories.
///
/// Between breakpoints (departures and arrivals) both move linearly, so the
/// relative position is linear and its least norm on each piece is a closed
/// form; after the last arrival both hover. Returns the least distance and
/// its instant. `O(1)`.
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::flight::motion::{closest_approach, Trajectory};
/// // Head-on along a line, 10 m/s each: they meet in the middle at t = 5.
/// let a = Trajectory { from: Point::new(0.0, 0.0), to: Point::new(100.0, 0.0), depart: 0.0, arrive: 10.0 };
/// let b = Trajectory { from: Point::new(100.0, 0.0), to: Point::new(0.0, 0.0), depart: 0.0, arrive: 10.0 };
/// let c = closest_approach(&a, &b);
/// assert_eq!((c.distance, c.time), (0.0, 5.0));
/// ```
pub fn closest_approach(a: &Trajectory, b: &Trajectory) -> Closest {
    let mut times = [0.0, a.depart, a.arrive, b.depart, b.arrive];
    times.sort_by(f64::total_cmp);
    let mut best = Closest {
        distance: f64::INFINITY,
        time: 0.0,
    };
    for w in 0..times.len() {
        let t0 = times[w].max(0.0);
        let t1 = if w + 1 < times.len() {
            times[w + 1]
        } else {
            t0
        };
        if w + 1 < times.len() && t1 <= t0 {
            continue;
        }
        let (pa, pb) = (a.at(t0), b.at(t0));
        let d0 = (pb.x - pa.x, pb.y - pa.y);
        let (va, vb) = (a.velocity_after(t0), b.velocity_after(t0));
        let v = (vb.0 - va.0, vb.1 - va.1);
        let vv = v.0 * v.0 + v.1 * v.1;
        let span = t1 - t0;
        let s = if vv > 0.0 {
            (-(d0.0 * v.0 + d0.1 * v.1) / vv).clamp(0.0, span)
        } else {
            0.0
        };
        let (dx, dy) = (d0.0 + v.0 * s, d0.1 + v.1 * s);
        let distance = (dx * dx + dy * dy).sqrt();
        if distance < best.distance {
            best = Closest {
                distance,
                time: t0 + s,
            };
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::splitmix;

    fn tr(ax: f64, ay: f64, bx: f64, by: f64, depart: f64, arrive: f64) -> Trajectory {
        Trajectory {
            from: Point::new(ax, ay),
            to: Point::new(bx, by),
            depart,
            arrive,
        }
    }

    /// Dense sampling: the least distance over a fine grid of instants.
    fn sampled(a: &Trajectory, b: &Trajectory) -> f64 {
        let end = a.arrive.max(b.arrive) + 1.0;
        (0..=200_000)
            .map(|i| {
                let t = end * i as f64 / 200_000.0;
                a.at(t).distance(b.at(t))
            })
            .fold(f64::INFINITY, f64::min)
    }

    fn check(a: Trajectory, b: Trajectory) -> Closest {
        let c = closest_approach(&a, &b);
        let s = sampled(&a, &b);
        // Exact is never above the samples, and the samples come within a
        // step's worth of motion of it.
        assert!(c.distance <= s + 1e-9, "{c:?} vs sampled {s}");
        assert!(s - c.distance < 1e-2, "{c:?} vs sampled {s}");
        assert!((a.at(c.time).distance(b.at(c.time)) - c.distance).abs() < 1e-9);
        assert_eq!(c, closest_approach(&b, &a));
        c
    }

    #[test]
    fn head_on() {
        let c = check(tr(0., 0., 100., 0., 0., 10.), tr(100., 0., 0., 0., 0., 10.));
        assert_eq!(c.distance, 0.0);
        assert!((c.time - 5.0).abs() < 1e-12);
    }

    #[test]
    fn crossing_at_equal_and_unequal_times() {
        // Both pass (50, 50) at t = 5: collision.
        let c = check(
            tr(0., 50., 100., 50., 0., 10.),
            tr(50., 0., 50., 100., 0., 10.),
        );
        assert!(c.distance < 1e-9);
        // The second departs 3 s later: they pass the crossing 3 s apart,
        // 30 m apart along the path, closest 30/√2 m apart.
        let c = check(
            tr(0., 50., 100., 50., 0., 10.),
            tr(50., 0., 50., 100., 3., 13.),
        );
        assert!((c.distance - 30.0 / 2f64.sqrt()).abs() < 1e-9, "{c:?}");
    }

    #[test]
    fn overtaking_on_one_line() {
        // a: 20 m/s from 0; b: 5 m/s from 10. 20t = 10 + 5t at t = 2/3.
        let c = check(tr(0., 0., 100., 0., 0., 5.), tr(10., 0., 50., 0., 0., 8.));
        assert!(c.distance < 1e-9);
        assert!((c.time - 2.0 / 3.0).abs() < 1e-9, "{c:?}");
        // Same speed, one behind the other: the gap stays 10 m.
        let c = check(tr(0., 0., 90., 0., 0., 9.), tr(10., 0., 100., 0., 0., 9.));
        assert!((c.distance - 10.0).abs() < 1e-9);
    }

    #[test]
    fn flying_past_a_hovering_one() {
        // b arrives at (50, 2) at t = 1 and hovers; a passes x = 50 at t = 5.
        let c = check(tr(0., 0., 100., 0., 0., 10.), tr(50., 30., 50., 2., 0., 1.));
        assert!((c.distance - 2.0).abs() < 1e-9);
        assert!((c.time - 5.0).abs() < 1e-9);
    }

    #[test]
    fn flying_past_an_idle_one() {
        let c = check(
            tr(0., 0., 100., 0., 0., 10.),
            Trajectory::stationary(Point::new(70.0, -1.5)),
        );
        assert!((c.distance - 1.5).abs() < 1e-9);
        assert!((c.time - 7.0).abs() < 1e-9);
    }

    #[test]
    fn random_pairs_against_sampling() {
        let mut state = 17;
        let mut r = || splitmix(&mut state);
        for _ in 0..60 {
            let mut t = || {
                let depart = r() * 5.0;
                tr(
                    r() * 100.0,
                    r() * 100.0,
                    r() * 100.0,
                    r() * 100.0,
                    depart,
                    depart + 0.5 + r() * 10.0,
                )
            };
            let (a, b) = (t(), t());
            check(a, b);
        }
    }
}
