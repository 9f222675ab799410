//! The closest pair of a point set, by a sweep over x with the active
//! points ordered by y (Shamos–Hoey style), `O(n log n)` in the worst case
//! whatever the clustering.
//!
//! The sweep keeps the points whose x lies within the best distance `δ`
//! found so far behind the sweep line, ordered by y; each new point is
//! compared with the active points whose y lies within `δ` of its own (a
//! packing argument bounds them by a constant). Distances are
//! [`Point::distance`], as everywhere else; the pair returned is
//! the one of least such distance (ties: the first found).

use crate::geometry::{Point, Total};
use std::collections::BTreeSet;

/// The two closest of `points` and their distance, as `(i, j, d)` with
/// `i < j`; `None` with fewer than two points or any coordinate not
/// finite.
///
/// Complexity `O(n log n)` time, `O(n)` space.
///
/// (The unit test `example_closest_pair` shows it at work.)
pub fn closest_pair(points: &[Point]) -> Option<(usize, usize, f64)> {
    if points.len() < 2 || points.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return None;
    }
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| points[a].x.total_cmp(&points[b].x).then(a.cmp(&b)));
    let mut best: Option<(usize, usize, f64)> = None;
    // The active points by (y, index).
    let mut active: BTreeSet<(Total, usize)> = BTreeSet::new();
    let mut tail = 0; // first index of `order` still active
    for &j in &order {
        let p = points[j];
        let delta = best.map_or(f64::INFINITY, |b| b.2);
        while tail < order.len() {
            let i = order[tail];
            if p.x - points[i].x > delta {
                active.remove(&(Total(points[i].y), i));
                tail += 1;
            } else {
                break;
            }
        }
        let low = (Total(p.y - delta), 0);
        for &(_, i) in active.range(low..) {
            let q = points[i];
            if q.y - p.y > best.map_or(f64::INFINITY, |b| b.2) {
                break;
            }
            let d = p.distance(q);
            if best.is_none_or(|b| d < b.2) {
                best = Some((i.min(j), i.max(j), d));
            }
        }
        if best.is_some_and(|b| b.2 == 0.0) {
            return best;
        }
        active.insert((Total(p.y), j));
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute(points: &[Point]) -> f64 {
        let mut best = f64::INFINITY;
        for i in 0..points.len() {
            for j in i + 1..points.len() {
                best = best.min(points[i].distance(points[j]));
            }
        }
        best
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]
        #[test]
        fn agrees_with_brute_force(raw in prop::collection::vec((-50i32..50, -50i32..50), 2..60), scale in 0.01f64..100.0) {
            // Integer grids give many ties and collinear runs.
            let pts: Vec<Point> = raw.iter().map(|&(x, y)| Point::new(x as f64 * scale, y as f64 * scale)).collect();
            let (i, j, d) = closest_pair(&pts).unwrap();
            prop_assert!(i < j);
            prop_assert_eq!(d, pts[i].distance(pts[j]));
            prop_assert_eq!(d, brute(&pts));
        }
    }

    #[test]
    fn clustered_and_degenerate_sets() {
        // A tight cluster far from a lone point; all on one vertical line;
        // duplicates.
        let mut pts: Vec<Point> = (0..500)
            .map(|k| Point::new(1e6 + (k % 7) as f64 * 1e-3, (k / 7) as f64 * 1e-3))
            .collect();
        pts.push(Point::new(0.0, 0.0));
        assert!((closest_pair(&pts).unwrap().2 - brute(&pts)).abs() == 0.0);
        let line: Vec<Point> = (0..300).map(|k| Point::new(5.0, (k * k) as f64)).collect();
        assert_eq!(closest_pair(&line).unwrap(), (0, 1, 1.0));
        let dup = [
            Point::new(1.0, 1.0),
            Point::new(3.0, 3.0),
            Point::new(1.0, 1.0),
        ];
        assert_eq!(closest_pair(&dup).unwrap(), (0, 2, 0.0));
        assert!(closest_pair(&[Point::new(0.0, 0.0)]).is_none());
        assert!(closest_pair(&[Point::new(0.0, 0.0), Point::new(f64::NAN, 0.0)]).is_none());
    }
}

#[cfg(test)]
mod examples {
    #[allow(unused_imports)]
    use super::*;

    #[test]
    fn example_closest_pair() {
        use crate::geometry::{Point, closest_pair::closest_pair};
        let pts = [
            Point::new(0.0, 0.0),
            Point::new(5.0, 5.0),
            Point::new(9.0, 1.0),
            Point::new(5.5, 4.0),
        ];
        let (i, j, d) = closest_pair(&pts).unwrap();
        assert_eq!((i, j), (1, 3));
        assert!((d - 1.25f64.sqrt()).abs() < 1e-12);
    }
}
