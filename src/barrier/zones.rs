//! The paper's four zones (Fig. 4(b)) by its own rule, kept as the
//! reference the layout's faces are checked against (a test oracle: built
//! for tests only).
//!
//! Greedy-Point-Movement uses the faces of each region's layout as zones
//! ([`crate::barrier::layout`], [`crate::barrier::Terrain::zone_of`]). On a
//! rectangle with the paper's diagonals the faces are the four closed
//! triangles around the centre `C`: zone 1 at the top (`S1`, `T2`, `C`),
//! zone 2 on the left (`S1`, `S2`, `C`), zone 3 at the bottom (`S2`, `T1`,
//! `C`) and zone 4 on the right (`T1`, `T2`, `C`); a point on a diagonal
//! belongs to the lowest-numbered one. [`paper_zone`] decides the same by
//! two exact orientation tests against the diagonals, as the paper's
//! figure reads; the tests check that both agree everywhere.

use crate::geometry::{Orientation, Point, orient};

/// The paper's zone (1 to 4) of `p` in the rectangle with corners
/// `[S2, T1, T2, S1]`, by half-planes of the two diagonals (points outside
/// the rectangle are classified by the same half-planes).
///
/// (The unit test `paper_zones_by_half_planes` shows it.)
pub fn paper_zone(corners: [Point; 4], p: Point) -> usize {
    let [s2, t1, t2, s1] = corners;
    // Above L1 (towards T2) is to the left of S1 → T1; above L2 (towards S1)
    // is to the left of S2 → T2.
    let above_l1 = orient(s1, t1, p);
    let above_l2 = orient(s2, t2, p);
    let at_least = |o: Orientation| o != Orientation::Clockwise;
    let at_most = |o: Orientation| o != Orientation::CounterClockwise;
    if at_least(above_l1) && at_least(above_l2) {
        1
    } else if at_most(above_l1) && at_least(above_l2) {
        2
    } else if at_most(above_l1) && at_most(above_l2) {
        3
    } else {
        4
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_zones_by_half_planes() {
        let c = crate::barrier::region::Region::new(1000.0, 1000.0)
            .rectangle_corners()
            .unwrap();
        assert_eq!(paper_zone(c, Point::new(500.0, 900.0)), 1);
        assert_eq!(paper_zone(c, Point::new(100.0, 500.0)), 2);
        // On L1 between zones 1 and 2, and at the centre: the lower number
        // wins.
        assert_eq!(paper_zone(c, Point::new(250.0, 750.0)), 1);
        assert_eq!(paper_zone(c, Point::new(500.0, 500.0)), 1);
    }
    use crate::barrier::layout::{Layout, LayoutKind};
    use crate::barrier::region::Region;
    use crate::test_rng::splitmix;

    /// The faces of the paper's layout are the paper's zones: random points,
    /// points on the diagonals, on the sides and at the corners.
    #[test]
    fn faces_are_the_paper_zones() {
        for (w, h) in [(1000.0, 1000.0), (1000.0, 600.0), (300.0, 400.0)] {
            let region = Region::new(w, h);
            let layout = Layout::build(&region, LayoutKind::Diagonals).unwrap();
            let corners = region.rectangle_corners().unwrap();
            let mut state = 31;
            let mut points: Vec<Point> = (0..4000)
                .map(|_| Point::new(splitmix(&mut state) * w, splitmix(&mut state) * h))
                .collect();
            for k in 0..=20 {
                let t = k as f64 / 20.0;
                points.push(Point::new(t * w, t * h));
                points.push(Point::new(t * w, h - t * h));
                points.push(Point::new(t * w, 0.0));
                points.push(Point::new(0.0, t * h));
            }
            points.extend(corners);
            for p in points {
                assert_eq!(layout.zone_of(p), Some(paper_zone(corners, p)), "{p:?}");
            }
        }
    }
}
