//! The `mst` layout: the minimum spanning tree of a region's corners over
//! the segments that stay inside it.

use crate::barrier::region::Region;
use crate::geometry::polygon::Polygon;
use crate::geometry::segment_grid::SegmentGrid;
use crate::geometry::{
    Orientation, Point, Segment, SegmentRelation, orient, point_on_segment, segment_relation,
};

/// The minimum spanning tree of the corners of `region`, using only
/// segments inside the closed polygon (all pairs on a convex polygon; the
/// visibility graph otherwise, which is connected since the sides are in
/// it). Prim's algorithm from corner 0, ties to the lower corner index.
///
/// Returns the tree's edges as corner pairs. Complexity `O(n²)` on convex
/// polygons; otherwise `O(n²)` visibility tests at worst (one per pair that
/// would improve a corner's best link), each [`Visibility::sees`].
///
/// # Examples
/// ```
/// use cofre::barrier::{layout::mst::tree, region::Region};
/// let t = tree(&Region::new(3.0, 1.0));
/// let length: f64 = t.iter().map(|(a, b)| a.distance(*b)).sum();
/// assert_eq!(length, 1.0 + 3.0 + 1.0);
/// ```
pub fn tree(region: &Region) -> Vec<(Point, Point)> {
    let polygon = region.polygon();
    let corners = polygon.corners();
    let n = corners.len();
    let convex = polygon.is_convex();
    let mut sight = (!convex).then(|| Visibility::new(polygon));
    let mut visible = |i: usize, j: usize| sight.as_mut().is_none_or(|s| s.sees(i, j));
    let mut in_tree = vec![false; n];
    let mut best: Vec<(f64, usize)> = vec![(f64::INFINITY, usize::MAX); n];
    let mut edges = Vec::with_capacity(n - 1);
    in_tree[0] = true;
    let mut last = 0;
    for _ in 1..n {
        for j in 0..n {
            // The distance first: the visibility test is the costly part,
            // and only an improvement needs it.
            if !in_tree[j] {
                let d = corners[last].distance(corners[j]);
                if d < best[j].0 && visible(last, j) {
                    best[j] = (d, last);
                }
            }
        }
        let next = (0..n)
            .filter(|&j| !in_tree[j] && best[j].0.is_finite())
            .min_by(|&a, &b| best[a].0.total_cmp(&best[b].0).then(a.cmp(&b)))
            .expect("the visibility graph of a simple polygon is connected");
        in_tree[next] = true;
        edges.push((corners[best[next].1], corners[next]));
        last = next;
    }
    edges
}

/// Which corners of a simple polygon see each other: whether the segment
/// between two corners lies in the closed polygon, exactly.
///
/// The sides sit in a segment grid, so a test visits only the sides near
/// the segment. The segment is inside iff no side crosses it properly and,
/// cutting it at the corners it passes through, each piece is inside; a
/// piece from corner `p` to the next cut `q` has no boundary point in its
/// interior, so it is inside iff it runs along a side (`q` is a neighbour
/// of `p`) or it leaves `p` into the polygon's open interior angle there:
/// at a convex corner left of `p → next` and right of `p → previous`, at a
/// reflex one either (exact orientation tests; the polygon is
/// counter-clockwise with no three consecutive corners on a line).
pub struct Visibility<'a> {
    polygon: &'a Polygon,
    sides: SegmentGrid,
}

impl<'a> Visibility<'a> {
    /// The sides of `polygon`, indexed.
    pub fn new(polygon: &'a Polygon) -> Visibility<'a> {
        let (lo, hi) = polygon.bounds();
        let mut sides = SegmentGrid::new(lo.x, lo.y, hi.x, hi.y, polygon.corners().len());
        for side in polygon.sides() {
            sides.insert(side);
        }
        Visibility { polygon, sides }
    }

    /// True when the segment from corner `i` to corner `j` lies in the
    /// closed polygon.
    ///
    /// # Examples
    /// ```
    /// use cofre::barrier::layout::mst::Visibility;
    /// use cofre::geometry::{Point, polygon::Polygon};
    /// // An L: the box without its top-right quarter; corner 3 is reflex.
    /// let l = Polygon::new(vec![Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(2.0, 1.0),
    ///     Point::new(1.0, 1.0), Point::new(1.0, 2.0), Point::new(0.0, 2.0)]).unwrap();
    /// let mut v = Visibility::new(&l);
    /// assert!(v.sees(0, 3) && v.sees(1, 5) && !v.sees(2, 4));
    /// ```
    pub fn sees(&mut self, i: usize, j: usize) -> bool {
        let corners = self.polygon.corners();
        let n = corners.len();
        let neighbours = |a: usize, b: usize| b == (a + 1) % n || a == (b + 1) % n;
        if i == j || neighbours(i, j) {
            return true;
        }
        let chord = Segment::new(corners[i], corners[j]);
        // Proper crossings, and the corners the chord passes through.
        let mut cuts = vec![i, j];
        let crossed = self.sides.any_candidate(&chord, |k, side| {
            if segment_relation(&chord, side) == SegmentRelation::ProperCrossing {
                return true;
            }
            for c in [k, (k + 1) % n] {
                if c != i && c != j && point_on_segment(corners[c], &chord) {
                    cuts.push(c);
                }
            }
            false
        });
        if crossed {
            return false;
        }
        let along_x = (chord.b.x - chord.a.x).abs() >= (chord.b.y - chord.a.y).abs();
        let key = |c: &usize| {
            let p = corners[*c];
            let (t, t0) = if along_x {
                (p.x, chord.a.x)
            } else {
                (p.y, chord.a.y)
            };
            // Distance from corner i along the chord (exact for points on it).
            (t - t0).abs()
        };
        cuts.sort_by(|a, b| key(a).total_cmp(&key(b)));
        cuts.dedup();
        cuts.windows(2).all(|w| {
            let (p, q) = (w[0], w[1]);
            if neighbours(p, q) {
                return true;
            }
            let (a, c, b) = (corners[(p + n - 1) % n], corners[p], corners[(p + 1) % n]);
            let target = corners[q];
            let left_of_next = orient(c, b, target) == Orientation::CounterClockwise;
            let right_of_prev = orient(c, a, target) == Orientation::Clockwise;
            if orient(a, c, b) == Orientation::CounterClockwise {
                left_of_next && right_of_prev
            } else {
                left_of_next || right_of_prev
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::splitmix;

    /// A random simple polygon: a star around the origin with random radii
    /// on a snapped grid (collinear runs across the polygon are common).
    fn star(seed: u64, n: usize) -> Option<Polygon> {
        let mut state = seed;
        let corners: Vec<Point> = (0..n)
            .map(|k| {
                let a = k as f64 / n as f64 * std::f64::consts::TAU;
                let r = 2.0 + (splitmix(&mut state) * 8.0).floor();
                Point::new((r * a.cos()).round(), (r * a.sin()).round())
            })
            .collect();
        Polygon::new(corners).ok()
    }

    #[test]
    fn visibility_agrees_with_contains_segment() {
        let mut tested = 0;
        for seed in 0..300 {
            let Some(p) = star(seed, 5 + (seed as usize % 14)) else {
                continue;
            };
            let mut v = Visibility::new(&p);
            let c = p.corners();
            for i in 0..c.len() {
                for j in 0..c.len() {
                    assert_eq!(
                        v.sees(i, j),
                        p.contains_segment(c[i], c[j]),
                        "seed {seed}: corners {i} → {j} of {c:?}"
                    );
                    tested += 1;
                }
            }
        }
        assert!(tested > 10_000, "{tested}");
    }

    #[test]
    fn a_comb_with_collinear_tips() {
        // Teeth whose tips all lie on one line: chords between tips touch
        // many corners without crossing a side.
        let mut corners = vec![Point::new(0.0, 0.0), Point::new(21.0, 0.0)];
        for k in (0..10).rev() {
            let x = 2.0 * k as f64 + 1.0;
            corners.extend([
                Point::new(x + 1.0, 5.0),
                Point::new(x, 5.0),
                Point::new(x, 1.0),
                Point::new(x - 1.0, 1.0),
            ]);
        }
        corners.pop();
        corners.push(Point::new(0.0, 5.0));
        let p = Polygon::new(corners).unwrap();
        let mut v = Visibility::new(&p);
        let c = p.corners();
        for i in 0..c.len() {
            for j in 0..c.len() {
                assert_eq!(v.sees(i, j), p.contains_segment(c[i], c[j]), "{i} → {j}");
            }
        }
    }
}
