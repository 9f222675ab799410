//! The `mst` layout: the minimum spanning tree of a region's corners over
//! the segments that stay inside it.

use crate::barrier::region::Region;
use crate::geometry::Point;

/// The minimum spanning tree of the corners of `region`, using only
/// segments inside the closed polygon (all pairs on a convex polygon; the
/// visibility graph otherwise, which is connected since the sides are in
/// it). Prim's algorithm from corner 0, ties to the lower corner index.
///
/// Returns the tree's edges as corner pairs. Complexity `O(n²)` on convex
/// polygons, `O(n³)` otherwise (one `O(n)` visibility test per pair).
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
    let visible = |i: usize, j: usize| {
        convex
            || (j == (i + 1) % n || i == (j + 1) % n)
            || polygon.contains_segment(corners[i], corners[j])
    };
    let mut in_tree = vec![false; n];
    let mut best: Vec<(f64, usize)> = vec![(f64::INFINITY, usize::MAX); n];
    let mut edges = Vec::with_capacity(n - 1);
    in_tree[0] = true;
    let mut last = 0;
    for _ in 1..n {
        for j in 0..n {
            if !in_tree[j] && visible(last, j) {
                let d = corners[last].distance(corners[j]);
                if d < best[j].0 {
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
