//! How a UAV moves in time: it waits at its start until `depart`, flies a
//! straight line at constant speed, arrives at `arrive`, then hovers there
//! for ever. Idle UAVs never leave their starts.
//!
//! In the plane (the paper's model) that is all. A *layered* move leaves
//! the formation plane: it climbs (or descends) vertically over its start
//! to a transit layer `layer` metres above the plane, flies its straight
//! leg there, and returns vertically to the plane over its position, each
//! vertical part taking `climb` seconds. Heights are relative to the
//! formation plane; the plane is height 0. Every motion is piecewise
//! linear in time with at most four breakpoints (`depart`, `depart +
//! climb`, `arrive − climb`, `arrive`), so the distance between two UAVs
//! has an exact closed-form minimum on each piece ([`closest_approach`]).
//! Horizontally a layered move still covers the segment from its start to
//! its position, so a horizontal distance bounds the 3-D one from below.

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
    /// Arrival time, seconds (≥ `depart + 2·climb`; equal to `depart` for a
    /// zero-length planar move).
    pub arrive: f64,
    /// Height of the transit leg above the formation plane, metres (0: the
    /// move stays in the plane).
    pub layer: f64,
    /// Duration of the climb, and of the descent, seconds (0 in the plane).
    pub climb: f64,
}

impl Trajectory {
    /// A move in the plane.
    ///
    /// # Examples
    /// ```
    /// use cofre::geometry::Point;
    /// use cofre::flight::motion::Trajectory;
    /// let m = Trajectory::planar(Point::new(0.0, 0.0), Point::new(10.0, 0.0), 1.0, 3.0);
    /// assert_eq!(m.at(2.0), Point::new(5.0, 0.0));
    /// ```
    pub const fn planar(from: Point, to: Point, depart: f64, arrive: f64) -> Trajectory {
        Trajectory {
            from,
            to,
            depart,
            arrive,
            layer: 0.0,
            climb: 0.0,
        }
    }

    /// A UAV that stays at `at` the whole time.
    pub fn stationary(at: Point) -> Trajectory {
        Trajectory::planar(at, at, 0.0, 0.0)
    }

    /// The instants at which the leg begins and ends.
    fn leg(&self) -> (f64, f64) {
        (self.depart + self.climb, self.arrive - self.climb)
    }

    /// Where the UAV is at time `t`, horizontally.
    ///
    /// # Examples
    /// ```
    /// use cofre::geometry::Point;
    /// use cofre::flight::motion::Trajectory;
    /// let m = Trajectory::planar(Point::new(0.0, 0.0), Point::new(10.0, 0.0), 1.0, 3.0);
    /// assert_eq!(m.at(0.0), Point::new(0.0, 0.0));
    /// assert_eq!(m.at(2.0), Point::new(5.0, 0.0));
    /// assert_eq!(m.at(9.0), Point::new(10.0, 0.0));
    /// ```
    pub fn at(&self, t: f64) -> Point {
        let (start, end) = self.leg();
        if t <= start {
            self.from
        } else if t >= end {
            self.to
        } else {
            self.from.lerp(self.to, (t - start) / (end - start))
        }
    }

    /// Its height above the formation plane at time `t`.
    ///
    /// # Examples
    /// ```
    /// use cofre::geometry::Point;
    /// use cofre::flight::motion::Trajectory;
    /// let m = Trajectory { layer: 6.0, climb: 3.0,
    ///     ..Trajectory::planar(Point::new(0.0, 0.0), Point::new(10.0, 0.0), 0.0, 8.0) };
    /// assert_eq!((m.height(1.5), m.height(4.0), m.height(8.0)), (3.0, 6.0, 0.0));
    /// assert_eq!(m.at(4.0), Point::new(5.0, 0.0));
    /// ```
    pub fn height(&self, t: f64) -> f64 {
        if self.layer == 0.0 || t <= self.depart || t >= self.arrive {
            return 0.0;
        }
        let (start, end) = self.leg();
        if t < start {
            self.layer * (t - self.depart) / self.climb
        } else if t > end {
            self.layer * (self.arrive - t) / self.climb
        } else {
            self.layer
        }
    }

    /// The velocity `(x, y, z)` on the open piece starting at `t`.
    fn velocity_after(&self, t: f64) -> (f64, f64, f64) {
        let (start, end) = self.leg();
        if t >= self.depart && t < start {
            (0.0, 0.0, self.layer / self.climb)
        } else if t >= start && t < end {
            let span = end - start;
            (
                (self.to.x - self.from.x) / span,
                (self.to.y - self.from.y) / span,
                0.0,
            )
        } else if t >= end && t < self.arrive && self.climb > 0.0 {
            (0.0, 0.0, -self.layer / self.climb)
        } else {
            (0.0, 0.0, 0.0)
        }
    }

    /// The instants at which its velocity may change.
    fn breakpoints(&self) -> [f64; 4] {
        let (start, end) = self.leg();
        [self.depart, start, end, self.arrive]
    }

    /// The axis-aligned box it sweeps, horizontally.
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
    /// Their least centre-to-centre distance (in 3-D).
    pub distance: f64,
    /// The first instant at which it occurs.
    pub time: f64,
}

/// The exact closest approach of two trajectories, in 3-D.
///
/// Between breakpoints both move linearly, so the relative position is
/// linear and its least norm on each piece is a closed form; after the
/// last arrival both hover. Returns the least distance and its instant.
/// `O(1)`.
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::flight::motion::{closest_approach, Trajectory};
/// // Head-on along a line, 10 m/s each: they meet in the middle at t = 5.
/// let a = Trajectory::planar(Point::new(0.0, 0.0), Point::new(100.0, 0.0), 0.0, 10.0);
/// let b = Trajectory::planar(Point::new(100.0, 0.0), Point::new(0.0, 0.0), 0.0, 10.0);
/// let c = closest_approach(&a, &b);
/// assert_eq!((c.distance, c.time), (0.0, 5.0));
/// // The same with b on a layer 5 m up (1 s to climb, 1 s to descend):
/// // they pass 5 m apart vertically.
/// let b = Trajectory { layer: 5.0, climb: 1.0, ..Trajectory::planar(b.from, b.to, 0.0, 12.0) };
/// assert_eq!(closest_approach(&a, &b).distance, 5.0);
/// ```
pub fn closest_approach(a: &Trajectory, b: &Trajectory) -> Closest {
    let mut times = [0.0; 9];
    times[1..5].copy_from_slice(&a.breakpoints());
    times[5..9].copy_from_slice(&b.breakpoints());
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
        let d0 = (pb.x - pa.x, pb.y - pa.y, b.height(t0) - a.height(t0));
        let (va, vb) = (a.velocity_after(t0), b.velocity_after(t0));
        let v = (vb.0 - va.0, vb.1 - va.1, vb.2 - va.2);
        let vv = v.0 * v.0 + v.1 * v.1 + v.2 * v.2;
        let span = t1 - t0;
        let s = if vv > 0.0 {
            (-(d0.0 * v.0 + d0.1 * v.1 + d0.2 * v.2) / vv).clamp(0.0, span)
        } else {
            0.0
        };
        let (dx, dy, dz) = (d0.0 + v.0 * s, d0.1 + v.1 * s, d0.2 + v.2 * s);
        let distance = (dx * dx + dy * dy + dz * dz).sqrt();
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
        Trajectory::planar(Point::new(ax, ay), Point::new(bx, by), depart, arrive)
    }

    /// The distance in 3-D at `t`.
    fn apart(a: &Trajectory, b: &Trajectory, t: f64) -> f64 {
        let (p, q) = (a.at(t), b.at(t));
        (p.distance_squared(q) + (a.height(t) - b.height(t)).powi(2)).sqrt()
    }

    /// Dense sampling: the least distance over a fine grid of instants.
    fn sampled(a: &Trajectory, b: &Trajectory) -> f64 {
        let end = a.arrive.max(b.arrive) + 1.0;
        (0..=200_000)
            .map(|i| {
                let t = end * i as f64 / 200_000.0;
                apart(a, b, t)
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
        assert!((apart(&a, &b, c.time) - c.distance).abs() < 1e-9);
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

    #[test]
    fn layered_pairs_against_sampling() {
        let mut state = 29;
        let mut r = || splitmix(&mut state);
        for k in 0..80 {
            let mut t = |layered: bool| {
                let depart = r() * 5.0;
                let climb = if layered { 0.5 + r() * 3.0 } else { 0.0 };
                let mut m = tr(
                    r() * 60.0,
                    r() * 60.0,
                    r() * 60.0,
                    r() * 60.0,
                    depart,
                    depart + 2.0 * climb + 0.5 + r() * 10.0,
                );
                if layered {
                    m.layer = (1.0 + (r() * 3.0).floor()) * 3.0;
                    m.climb = climb;
                }
                m
            };
            let (a, b) = (t(k % 2 == 0), t(k % 3 != 0));
            check(a, b);
        }
    }

    #[test]
    fn a_layer_lifts_a_flight_over_a_hovering_uav() {
        // The planar flight passes 1 m from a UAV hovering on its path; on a
        // layer 3 m up it clears it by √(1 + 9) m.
        let hover = Trajectory::stationary(Point::new(50.0, 1.0));
        let flat = tr(0., 0., 100., 0., 0., 10.);
        assert!((check(flat, hover).distance - 1.0).abs() < 1e-9);
        let lifted = Trajectory {
            layer: 3.0,
            climb: 1.5,
            ..tr(0., 0., 100., 0., 0., 13.)
        };
        assert!((check(lifted, hover).distance - 10f64.sqrt()).abs() < 1e-9);
    }
}
