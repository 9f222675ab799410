//! Potential-Positions (the paper's Algorithm 1), with the merge of positions
//! too close to host two UAVs.
//!
//! Along each barrier line from `S` toward `T`, positions are placed at arc
//! lengths `r, 2r, 3r, …` while the distance left to `T` is greater than `r`;
//! then `T` itself. `S` is never a position, `T` always is.
//!
//! Two positions closer than the safety distance (or coincident) cannot both
//! host a UAV (closer than `d · (1 − 10⁻⁹)`: see [`MERGE_TOLERANCE`]), so the later one (L1 before L2, each from `S` to `T`) is merged
//! into the earlier: the kept position records both barriers and every zone
//! either original was related to. Positions are numbered `p1, p2, …`
//! consecutively over the kept ones.
//!
//! # Tolerances
//! Arc-length tests are made on `D/r` and `D/2` with a relative tolerance of
//! [`ARC_TOLERANCE`], so that a diagonal that is an exact multiple of `r` in
//! decimal (`D = 500`, `r = 100`) is treated as one even when `hypot` rounds.

use crate::barrier::region::{Barrier, Region};
use crate::barrier::zones::{Half, ZoneSet, zones_of_half};
use crate::geometry::Point;
use crate::geometry::point_grid::PointGrid;

/// Relative tolerance on arc lengths (see the module docs).
pub const ARC_TOLERANCE: f64 = 1e-9;

/// Relative tolerance of the merge: positions closer than
/// `safety_distance · (1 − MERGE_TOLERANCE)` are merged, so that positions
/// exactly `d` apart in real numbers, a hair closer in floating point, stay
/// apart (with `r = d`, consecutive positions are `d` apart).
pub const MERGE_TOLERANCE: f64 = 1e-9;

/// Where a potential position was generated: which line, how far from `S`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinePoint {
    /// The barrier line.
    pub barrier: Barrier,
    /// Arc length from the line's `S` corner, in metres.
    pub arc_length: f64,
    /// The half of the line (by arc length against `D/2`).
    pub half: Half,
}

/// A kept potential position.
#[derive(Clone, Debug, PartialEq)]
pub struct PotentialPosition {
    /// Where a UAV hovers.
    pub point: Point,
    /// The generated points merged here, the kept one first.
    pub origins: Vec<LinePoint>,
    /// The zones this position is related to.
    pub zones: ZoneSet,
}

impl PotentialPosition {
    /// The barriers this position serves, in order, without repeats.
    pub fn barriers(&self) -> Vec<Barrier> {
        let mut b: Vec<Barrier> = self.origins.iter().map(|o| o.barrier).collect();
        b.sort();
        b.dedup();
        b
    }
}

/// The file name of the position with 0-based index `index`: `p1`, `p2`, …
pub fn position_id(index: usize) -> String {
    format!("p{}", index + 1)
}

/// How many points Algorithm 1 places on one line of length `diagonal` with
/// range `r`, `T` included, before any merge.
///
/// # Examples
/// ```
/// use cofre::barrier::potential_positions::points_per_line;
/// assert_eq!(points_per_line(500.0, 100.0), 5); // 100, 200, 300, 400, T
/// assert_eq!(points_per_line(1000.0 * 2f64.sqrt(), 180.0), 8); // Fig. 4(a)
/// assert_eq!(points_per_line(50.0, 100.0), 1); // T alone
/// ```
pub fn points_per_line(diagonal: f64, r: f64) -> usize {
    // Interior points k·r with D − k·r > r, i.e. k < D/r − 1.
    let q = diagonal / r - 1.0;
    let interior = if q <= ARC_TOLERANCE * (q.abs() + 1.0) {
        0.0
    } else {
        // Smallest k with k >= q, with q within tolerance of an integer snapped.
        let k = q.round();
        if (q - k).abs() <= ARC_TOLERANCE * q.abs().max(1.0) {
            k
        } else {
            q.ceil()
        }
    };
    // Saturating: an absurd count (r tiny against D) must not wrap to 0;
    // validation refuses it against the position limit.
    (interior as usize).saturating_add(1)
}

fn half_of(arc_length: f64, diagonal: f64) -> Half {
    let mid = diagonal / 2.0;
    if (arc_length - mid).abs() <= ARC_TOLERANCE * diagonal {
        Half::Both
    } else if arc_length < mid {
        Half::First
    } else {
        Half::Second
    }
}

/// Algorithm 1 with merging: the kept potential positions, in numbering order.
///
/// Returns the positions of L1 from `S1` toward `T1`, then those of L2 from
/// `S2` toward `T2`, with any point closer than `safety_distance` to an
/// earlier kept one (or coincident with it) merged into that one.
/// Runs in `O(n)` expected time for `n` generated points (a hash grid finds
/// merge partners).
///
/// # Panics
/// When `r` or the region's sides are not finite and positive; the scenario
/// validation rejects such input first.
///
/// # Examples
/// ```
/// use cofre::barrier::region::Region;
/// use cofre::barrier::potential_positions::potential_positions;
/// // The paper's Fig. 4(a): eight positions per diagonal, sixteen in all.
/// let p = potential_positions(&Region::new(1000.0, 1000.0), 180.0, 3.0);
/// assert_eq!(p.len(), 16);
/// ```
pub fn potential_positions(
    region: &Region,
    r: f64,
    safety_distance: f64,
) -> Vec<PotentialPosition> {
    assert!(
        r.is_finite() && r > 0.0,
        "sensing range must be finite and positive"
    );
    assert!(
        region.width > 0.0 && region.height > 0.0,
        "region sides must be positive"
    );
    let diagonal = region.diagonal_length();
    let per_line = points_per_line(diagonal, r);
    let mut kept: Vec<PotentialPosition> = Vec::with_capacity(2 * per_line);
    let cell = if safety_distance > 0.0 {
        safety_distance
    } else {
        r
    };
    let mut grid = PointGrid::new(cell);
    let merge_below = safety_distance * (1.0 - MERGE_TOLERANCE);
    for barrier in Barrier::BOTH {
        let (s, t) = (region.start(barrier), region.end(barrier));
        for k in 1..=per_line {
            let (point, arc_length) = if k == per_line {
                (t, diagonal)
            } else {
                let arc = k as f64 * r;
                (s.lerp(t, arc / diagonal), arc)
            };
            let origin = LinePoint {
                barrier,
                arc_length,
                half: half_of(arc_length, diagonal),
            };
            let zones = zones_of_half(barrier, origin.half);
            let partner = grid
                .near(point, cell)
                .filter(|&i| {
                    let d = kept[i].point.distance(point);
                    d < merge_below || d == 0.0
                })
                .min();
            match partner {
                Some(i) => {
                    kept[i].origins.push(origin);
                    kept[i].zones = kept[i].zones.union(zones);
                }
                None => {
                    grid.insert(kept.len(), point);
                    kept.push(PotentialPosition {
                        point,
                        origins: vec![origin],
                        zones,
                    });
                }
            }
        }
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::barrier::zones::Zone;

    #[test]
    fn paper_fig4_square() {
        let region = Region::new(1000.0, 1000.0);
        let p = potential_positions(&region, 180.0, 3.0);
        assert_eq!(p.len(), 16);
        // p1 is r from S1 along L1, p8 is T1, p9 is r from S2, p16 is T2.
        let step = 180.0 / 2f64.sqrt();
        assert!(
            (p[0].point.x - step).abs() < 1e-9 && (p[0].point.y - (1000.0 - step)).abs() < 1e-9
        );
        assert_eq!(p[7].point, region.t1());
        assert_eq!(p[15].point, region.t2());
        assert!(p.iter().all(|q| q.origins.len() == 1));
        // D/2 = 707.1 lies between 4r = 720 and 3r = 540: p1..p3 first half, p4.. second.
        assert_eq!(p[2].origins[0].half, Half::First);
        assert_eq!(p[3].origins[0].half, Half::Second);
        // Fig. 4(b) lists p1–p4 and p13–p16 for zone 1, four per line; by arc
        // length p4 (arc 720) lies just past D/2 = 707.1, so the half rule
        // gives zone 1 p1–p3 on L1 and p12–p16 (arcs 720 … D) on L2.
        let zone1: Vec<usize> = (0..16)
            .filter(|&i| p[i].zones.contains(Zone::Top))
            .map(|i| i + 1)
            .collect();
        assert_eq!(zone1, vec![1, 2, 3, 12, 13, 14, 15, 16]);
    }

    #[test]
    fn exact_multiple_counts_t_once() {
        // 300 × 400: D = 500 exactly; r = 100 gives 100, 200, 300, 400 and T.
        let region = Region::new(300.0, 400.0);
        let p = potential_positions(&region, 100.0, 3.0);
        assert_eq!(p.len(), 10);
        let arcs: Vec<f64> = p[..5].iter().map(|q| q.origins[0].arc_length).collect();
        assert_eq!(arcs, vec![100.0, 200.0, 300.0, 400.0, 500.0]);
    }

    #[test]
    fn centre_merge_when_half_diagonal_is_a_multiple_of_r() {
        // D = 500, r = 125: both lines put a point at arc 250, the centre.
        let region = Region::new(300.0, 400.0);
        let p = potential_positions(&region, 125.0, 3.0);
        // 4 per line (125, 250, 375, T), centre shared: 7 kept.
        assert_eq!(p.len(), 7);
        let centre = &p[1];
        assert_eq!(centre.point, region.centre());
        assert_eq!(centre.barriers(), vec![Barrier::L1, Barrier::L2]);
        assert_eq!(centre.origins.len(), 2);
        assert!(centre.origins.iter().all(|o| o.half == Half::Both));
        assert_eq!(centre.zones.iter().count(), 4);
        // Numbering continues over the kept positions: L2's points are p5..p7.
        assert_eq!(p[4].origins[0].barrier, Barrier::L2);
        assert_eq!(p[4].origins[0].arc_length, 125.0);
        assert_eq!(p[5].origins[0].arc_length, 375.0);
    }

    #[test]
    fn near_centre_points_merge_within_safety_distance() {
        // Points of L1 and L2 near the centre but not on it merge when closer
        // than the safety distance, and not otherwise.
        let region = Region::new(1000.0, 1000.0);
        let d = region.diagonal_length();
        let r = d / 2.0 - 0.5; // first point 0.5 m short of the centre on both lines
        // The two points are 0.5·√2 ≈ 0.707 m apart.
        // (Each line also ends with a 1 m step to T, which neither value merges.)
        assert_eq!(potential_positions(&region, r, 0.9).len(), 5);
        assert_eq!(potential_positions(&region, r, 0.5).len(), 6);
    }

    #[test]
    fn rectangle_and_last_short_step() {
        // 400 × 300 (D = 500), r = 120: 120, 240, 360, 480 (20 m left ≤ r), T.
        let region = Region::new(400.0, 300.0);
        let p = potential_positions(&region, 120.0, 3.0);
        assert_eq!(p.len(), 10);
        assert_eq!(p[4].point, region.t1());
        // A last step shorter than the safety distance merges T into the point before.
        // r = 124: 124, 248, 372, 496, then T 4 m on, merged into 496. And
        // arc 248 on both lines lies 2 m short of the centre; the two points
        // are 2.4 m apart, also closer than 5: L2's merges into L1's.
        let p = potential_positions(&region, 124.0, 5.0);
        assert_eq!(p.len(), 7);
        assert_eq!(p[3].origins.len(), 2);
        assert_eq!(p[3].origins[1].arc_length, 500.0);
        assert_eq!(p[1].barriers(), vec![Barrier::L1, Barrier::L2]);
        assert!((p[1].point.distance(region.centre()) - 2.0).abs() < 1e-9);
    }

    /// With `r` equal to the safety distance, consecutive positions are
    /// `d` apart in real numbers but often a hair closer in floating point;
    /// an exact `< d` merge dropped them (642 of 940 positions were kept on
    /// a 1000 m square with r = d = 3 m).
    #[test]
    fn range_equal_to_the_safety_distance_keeps_every_position() {
        let region = Region::new(1000.0, 1000.0);
        let p = potential_positions(&region, 3.0, 3.0);
        let per_line = points_per_line(region.diagonal_length(), 3.0);
        assert_eq!(per_line, 472);
        // Both lines, the centre regions apart: nothing merges but nothing
        // within d of an earlier position survives either.
        assert_eq!(p.len(), 940, "{} positions", p.len());
        for (i, a) in p.iter().enumerate() {
            for b in &p[i + 1..] {
                assert!(a.point.distance(b.point) >= 3.0 * (1.0 - 1e-9));
            }
        }
    }

    /// A range so small against the diagonal that the count does not fit
    /// a machine integer: it saturates instead of wrapping to zero.
    #[test]
    fn absurd_counts_saturate() {
        assert_eq!(points_per_line(1414.2, 1e-17), usize::MAX);
    }

    #[test]
    fn range_larger_than_diagonal_gives_the_corners() {
        let region = Region::new(30.0, 40.0);
        let p = potential_positions(&region, 80.0, 3.0);
        assert_eq!(p.len(), 2);
        assert_eq!(p[0].point, region.t1());
        assert_eq!(p[1].point, region.t2());
        // Range exactly the diagonal: still only T.
        assert_eq!(potential_positions(&region, 50.0, 3.0).len(), 2);
    }
}
