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
//!
//! # Accelerating legs
//! With an acceleration ([`Trajectory::accel`] horizontally,
//! [`Trajectory::vertical_accel`] for climbs and descents; 0, the default,
//! is the constant velocity above), each leg is flown rest to rest in the
//! same time with the trapezoidal time law of [`crate::flight::profile`]:
//! the same path and the same `depart`, climb and `arrive` instants, only
//! how the leg's time is spent changes. A leg too short in time for its
//! acceleration (below the triangle's `2·√(L/A)`) cannot be flown so; it is
//! then taken at constant velocity here, and `verify` refuses it. The
//! motion is then piecewise *quadratic* in time, up to three pieces per
//! leg, and the squared distance between two UAVs is a quartic on each
//! common piece: its least value is at an end or at a root of its
//! derivative, a cubic, whose roots are bracketed between the critical
//! points of that cubic (a quadratic's roots) and bisected to adjacent
//! doubles ([`closest_approach`]; no sampling). Without an acceleration
//! on either UAV, the closed form above is used, bit for bit as before.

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
    /// Acceleration of the horizontal leg, m/s² (0: constant velocity).
    pub accel: f64,
    /// Acceleration of the climb and the descent, m/s² (0: constant
    /// velocity).
    pub vertical_accel: f64,
}

/// A piece of a motion on which the acceleration is constant: from `start`
/// on, the position is `at + velocity·τ + accel·τ²/2` (`τ = t − start`),
/// `(x, y, height)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    /// When the piece begins, seconds.
    pub start: f64,
    /// Where the UAV is then.
    pub at: [f64; 3],
    /// Its velocity then.
    pub velocity: [f64; 3],
    /// Its acceleration over the piece.
    pub accel: [f64; 3],
}

impl Piece {
    /// Position, velocity at `t` (on or after `start`).
    fn state(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        let tau = t - self.start;
        let mut p = [0.0; 3];
        let mut v = [0.0; 3];
        for k in 0..3 {
            p[k] = self.at[k] + self.velocity[k] * tau + self.accel[k] * tau * tau / 2.0;
            v[k] = self.velocity[k] + self.accel[k] * tau;
        }
        (p, v)
    }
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
            accel: 0.0,
            vertical_accel: 0.0,
        }
    }

    /// True when some leg accelerates (the motion is not piecewise linear).
    pub fn accelerates(&self) -> bool {
        self.accel > 0.0 || (self.vertical_accel > 0.0 && self.layer != 0.0)
    }

    /// The horizontal leg's time law, when it accelerates and can be flown
    /// so.
    fn horizontal_leg(&self) -> Option<crate::flight::profile::Leg> {
        if self.accel <= 0.0 {
            return None;
        }
        let (start, end) = self.leg();
        crate::flight::profile::Leg::fitted(self.from.distance(self.to), end - start, self.accel)
    }

    /// The climb's (and the descent's) time law, likewise.
    fn vertical_leg(&self) -> Option<crate::flight::profile::Leg> {
        if self.vertical_accel <= 0.0 || self.layer == 0.0 {
            return None;
        }
        crate::flight::profile::Leg::fitted(self.layer.abs(), self.climb, self.vertical_accel)
    }

    /// The motion as pieces of constant acceleration, in time order, the
    /// first from time 0 (or `depart`, if earlier), the last the hover at
    /// `to` from `arrive` on.
    ///
    /// # Examples
    /// ```
    /// use cofre::geometry::Point;
    /// use cofre::flight::motion::Trajectory;
    /// let m = Trajectory { accel: 2.0,
    ///     ..Trajectory::planar(Point::new(0.0, 0.0), Point::new(100.0, 0.0), 0.0, 15.0) };
    /// let pieces = m.pieces();
    /// // Waiting (none: it departs at 0), accelerating, cruising, braking, hovering.
    /// assert_eq!(pieces.len(), 4);
    /// assert_eq!(pieces[1].velocity[0], 10.0);
    /// assert_eq!(m.at(5.0), Point::new(25.0, 0.0));
    /// ```
    pub fn pieces(&self) -> Vec<Piece> {
        let mut out = Vec::new();
        let mut push = |start: f64, end: f64, piece: Piece| {
            if end > start {
                out.push(piece);
            }
        };
        let still = |start: f64, p: Point, z: f64| Piece {
            start,
            at: [p.x, p.y, z],
            velocity: [0.0; 3],
            accel: [0.0; 3],
        };
        let first = self.depart.min(0.0);
        push(first, self.depart, still(first, self.from, 0.0));
        let (start, end) = self.leg();
        // A straight leg from `a` to `b` over [t0, t1], by its law or at
        // constant velocity.
        let leg = |t0: f64,
                   t1: f64,
                   a: [f64; 3],
                   b: [f64; 3],
                   law: Option<crate::flight::profile::Leg>|
         -> Vec<Piece> {
            let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let length = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            match law {
                Some(law) if length > 0.0 => {
                    let pieces = law.pieces();
                    // Each piece up to the next one's start.
                    let ends = [pieces[1].0, pieces[2].0, law.duration];
                    pieces
                        .into_iter()
                        .zip(ends)
                        .filter(|((s, ..), e)| e > s)
                        .map(|((s, s0, v0, acc), _)| {
                            let unit = [d[0] / length, d[1] / length, d[2] / length];
                            Piece {
                                start: t0 + s,
                                at: [
                                    a[0] + unit[0] * s0,
                                    a[1] + unit[1] * s0,
                                    a[2] + unit[2] * s0,
                                ],
                                velocity: [unit[0] * v0, unit[1] * v0, unit[2] * v0],
                                accel: [unit[0] * acc, unit[1] * acc, unit[2] * acc],
                            }
                        })
                        .collect()
                }
                _ if t1 > t0 => vec![Piece {
                    start: t0,
                    at: a,
                    velocity: [d[0] / (t1 - t0), d[1] / (t1 - t0), d[2] / (t1 - t0)],
                    accel: [0.0; 3],
                }],
                _ => Vec::new(),
            }
        };
        let (f, t) = (self.from, self.to);
        let mut legs = Vec::new();
        if self.layer != 0.0 && self.climb > 0.0 {
            let v = self.vertical_leg();
            legs.extend(leg(
                self.depart,
                start,
                [f.x, f.y, 0.0],
                [f.x, f.y, self.layer],
                v,
            ));
            legs.extend(leg(
                start,
                end,
                [f.x, f.y, self.layer],
                [t.x, t.y, self.layer],
                self.horizontal_leg(),
            ));
            legs.extend(leg(
                end,
                self.arrive,
                [t.x, t.y, self.layer],
                [t.x, t.y, 0.0],
                v,
            ));
        } else {
            legs.extend(leg(
                start,
                end,
                [f.x, f.y, 0.0],
                [t.x, t.y, 0.0],
                self.horizontal_leg(),
            ));
        }
        for p in legs {
            out.push(p);
        }
        out.push(still(self.arrive.max(first), self.to, 0.0));
        out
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
        } else if let Some(law) = self.horizontal_leg().filter(|l| l.length > 0.0) {
            self.from
                .lerp(self.to, law.distance(t - start) / law.length)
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
        let up = |tau: f64| match self.vertical_leg() {
            Some(law) => self.layer * law.distance(tau) / law.length,
            None => self.layer * tau / self.climb,
        };
        if t < start {
            up(t - self.depart)
        } else if t > end {
            up(self.arrive - t)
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
    if a.accelerates() || b.accelerates() {
        return closest_on_pieces(a, b);
    }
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

/// [`closest_approach`] for accelerating motions: over every interval on
/// which both UAVs keep one acceleration, the least of the quartic
/// `|D + V·τ + W·τ²/2|²` (see the module docs).
fn closest_on_pieces(a: &Trajectory, b: &Trajectory) -> Closest {
    let (pa, pb) = (a.pieces(), b.pieces());
    let mut times: Vec<f64> = pa.iter().chain(&pb).map(|p| p.start.max(0.0)).collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    // The piece of `pieces` in force at `t` (the last starting at or before).
    let piece_at = |pieces: &[Piece], t: f64| -> Piece {
        let k = pieces.partition_point(|p| p.start <= t);
        pieces[k.saturating_sub(1)]
    };
    let mut best = Closest {
        distance: f64::INFINITY,
        time: 0.0,
    };
    for w in 0..times.len() {
        let t0 = times[w];
        let span = if w + 1 < times.len() {
            times[w + 1] - t0
        } else {
            0.0
        };
        let (x, y) = (piece_at(&pa, t0), piece_at(&pb, t0));
        let ((p, u), (q, v)) = (x.state(t0), y.state(t0));
        let mut d = [0.0; 3];
        let mut dv = [0.0; 3];
        let mut half_w = [0.0; 3];
        for k in 0..3 {
            d[k] = q[k] - p[k];
            dv[k] = v[k] - u[k];
            half_w[k] = (y.accel[k] - x.accel[k]) / 2.0;
        }
        let (distance, tau) = least_quartic(d, dv, half_w, span);
        if distance < best.distance {
            best = Closest {
                distance,
                time: t0 + tau,
            };
        }
    }
    best
}

/// The least of `|d + v·τ + h·τ²|` over `τ ∈ [0, span]`, and the first `τ`
/// at which it occurs: at an end, or at a root of the derivative of its
/// square, the cubic `c(τ) = (d + vτ + hτ²)·(v + 2hτ)`, each root bracketed
/// between consecutive critical points of `c` (roots of the quadratic
/// `c′`) where `c` rises through zero, and bisected to adjacent doubles.
fn least_quartic(d: [f64; 3], v: [f64; 3], h: [f64; 3], span: f64) -> (f64, f64) {
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let at = |tau: f64| -> f64 {
        let mut r = [0.0; 3];
        for k in 0..3 {
            r[k] = d[k] + v[k] * tau + h[k] * tau * tau;
        }
        dot(r, r).sqrt()
    };
    // c(τ) = c0 + c1·τ + c2·τ² + c3·τ³.
    let (c0, c1, c2, c3) = (
        dot(d, v),
        dot(v, v) + 2.0 * dot(d, h),
        3.0 * dot(v, h),
        2.0 * dot(h, h),
    );
    let c = |tau: f64| c0 + tau * (c1 + tau * (c2 + tau * c3));
    let mut candidates = vec![0.0, span];
    if span > 0.0 {
        // Critical points of c: 3c3·τ² + 2c2·τ + c1 = 0.
        let (qa, qb, qc) = (3.0 * c3, 2.0 * c2, c1);
        let mut cuts = vec![0.0];
        if qa != 0.0 {
            let disc = qb * qb - 4.0 * qa * qc;
            if disc >= 0.0 {
                let root = disc.sqrt();
                let q = -0.5 * (qb + qb.signum() * root);
                let mut r = [q / qa, if q != 0.0 { qc / q } else { 0.0 }];
                r.sort_by(f64::total_cmp);
                cuts.extend(r.into_iter().filter(|&t| t > 0.0 && t < span));
            }
        } else if qb != 0.0 {
            let t = -qc / qb;
            if t > 0.0 && t < span {
                cuts.push(t);
            }
        }
        cuts.push(span);
        for pair in cuts.windows(2) {
            let (mut lo, mut hi) = (pair[0], pair[1]);
            // A minimum of the square: c goes from negative to positive.
            if !(c(lo) < 0.0 && c(hi) > 0.0) {
                continue;
            }
            for _ in 0..200 {
                let mid = lo + (hi - lo) / 2.0;
                if mid <= lo || mid >= hi {
                    break;
                }
                if c(mid) < 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            candidates.push(lo);
            candidates.push(hi);
        }
    }
    let mut best = (f64::INFINITY, 0.0);
    for tau in candidates {
        let distance = at(tau);
        if distance < best.0 || (distance == best.0 && tau < best.1) {
            best = (distance, tau);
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
    fn accelerating_pairs_against_sampling() {
        // Random legs flown rest to rest (some on layers), against dense
        // sampling of the motion itself: the exact least distance is never
        // above a sample and within a step's motion of the best one.
        let mut state = 41;
        let mut r = || splitmix(&mut state);
        for k in 0..120 {
            let mut t = |layered: bool| {
                let depart = r() * 5.0;
                let (from, to) = (
                    Point::new(r() * 60.0, r() * 60.0),
                    Point::new(r() * 60.0, r() * 60.0),
                );
                let accel = 0.5 + r() * 3.0;
                let length = from.distance(to);
                let leg = crate::flight::profile::fastest_duration(length, accel, 2.0 + r() * 8.0)
                    * (1.0 + r());
                let mut m = Trajectory {
                    accel,
                    ..Trajectory::planar(from, to, depart, depart + leg)
                };
                if layered {
                    m.layer = (1.0 + (r() * 3.0).floor()) * 3.0;
                    m.vertical_accel = 0.5 + r() * 2.0;
                    m.climb =
                        crate::flight::profile::fastest_duration(m.layer, m.vertical_accel, 2.0)
                            * (1.0 + r());
                    m.arrive += 2.0 * m.climb;
                }
                m
            };
            let (a, b) = (t(k % 2 == 0), t(k % 3 == 0));
            check(a, b);
            // The pieces describe the same motion as `at` and `height`.
            for m in [a, b] {
                for i in 0..50 {
                    let time = m.arrive * 1.1 * i as f64 / 50.0;
                    let pieces = m.pieces();
                    let k = pieces.partition_point(|p| p.start <= time).max(1) - 1;
                    let (p, _) = pieces[k].state(time);
                    let q = m.at(time);
                    assert!(
                        (p[0] - q.x).abs() < 1e-6 && (p[1] - q.y).abs() < 1e-6,
                        "{m:?} {time}"
                    );
                    assert!((p[2] - m.height(time)).abs() < 1e-6, "{m:?} {time}");
                }
            }
        }
    }

    #[test]
    fn a_profile_moves_the_closest_approach_of_crossing_paths() {
        // Head on, 1 m apart sideways, the same 15 s legs: the profile is
        // symmetric, so they still pass 1 m apart at 7.5 s.
        let a = tr(0., 0., 100., 0., 0., 15.);
        let b = tr(100., 1., 0., 1., 0., 15.);
        let braked = check(
            Trajectory { accel: 2.0, ..a },
            Trajectory { accel: 2.0, ..b },
        );
        assert!((braked.distance - 1.0).abs() < 1e-9);
        assert!((braked.time - 7.5).abs() < 1e-6, "{braked:?}");
        // Crossing paths of different lengths in the same 10 s (with one
        // law for both, the profile would only re-time the motion and keep
        // its least distance): a passes (50, 0) mid-leg at 5 s either way;
        // b, 50 m long, passes it 10 m into its leg, at 2 s at constant
        // speed, later with 5 m/s² (it starts slowly).
        let a = tr(0., 0., 100., 0., 0., 10.);
        let b = tr(50., -10., 50., 40., 0., 10.);
        let flat = check(a, b);
        let braked = check(
            Trajectory { accel: 5.0, ..a },
            Trajectory { accel: 5.0, ..b },
        );
        // 13.42 m at 4.4 s against 13.89 m at 4.62 s.
        assert!(
            (flat.distance - braked.distance).abs() > 0.3,
            "{flat:?} vs {braked:?}"
        );
        assert!(braked.time > flat.time + 0.1);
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
