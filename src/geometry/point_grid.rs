//! A hash grid of points: which stored points may lie within a distance of
//! a query point, in expected constant time per answer.
//!
//! Points are bucketed by the square cell of side `cell` holding them; a
//! query of reach `ρ` visits the cells meeting the square `p ± ρ`. The grid
//! only proposes: callers decide with a distance test (exact where it
//! matters).

use crate::geometry::Point;
use std::collections::HashMap;

/// Points bucketed by cell.
#[derive(Clone, Debug)]
pub struct PointGrid {
    cell: f64,
    buckets: HashMap<(i64, i64), Vec<usize>>,
}

impl PointGrid {
    /// An empty grid with square cells of side `cell` (a non-positive or
    /// non-finite side is taken as 1).
    pub fn new(cell: f64) -> PointGrid {
        PointGrid {
            cell: if cell.is_finite() && cell > 0.0 {
                cell
            } else {
                1.0
            },
            buckets: HashMap::new(),
        }
    }

    /// A grid holding `points`, indexed by their position in the slice.
    pub fn from_points(points: &[Point], cell: f64) -> PointGrid {
        let mut grid = PointGrid::new(cell);
        for (i, &p) in points.iter().enumerate() {
            grid.insert(i, p);
        }
        grid
    }

    fn key(&self, v: f64) -> i64 {
        // Saturating: coordinates are bounded by validation, and a huge one
        // only lands in an edge cell.
        (v / self.cell).floor() as i64
    }

    /// Stores point `index` at `p`.
    pub fn insert(&mut self, index: usize, p: Point) {
        self.buckets
            .entry((self.key(p.x), self.key(p.y)))
            .or_default()
            .push(index);
    }

    /// The indices of stored points that may lie within `reach` of `p` (a
    /// superset of those that do), in no particular order.
    ///
    /// (The unit test `example_near` shows it at work.)
    pub fn near(&self, p: Point, reach: f64) -> Near<'_> {
        self.in_box(
            (self.key(p.x - reach), self.key(p.x + reach)),
            (self.key(p.y - reach), self.key(p.y + reach)),
        )
    }

    /// The stored points of the cells `xs × ys` (inclusive key ranges).
    ///
    /// A box with more cells than the grid has occupied buckets is answered
    /// by a scan of the buckets instead, sorted (so a region-wide query
    /// costs the points, not the area: a 42 km square at 6 m cells is 50
    /// million empty cells).
    fn in_box(&self, xs: (i64, i64), ys: (i64, i64)) -> Near<'_> {
        let span = |(a, b): (i64, i64)| (i128::from(b) - i128::from(a) + 1).max(0);
        if span(xs) * span(ys) > self.buckets.len() as i128 {
            let mut all: Vec<usize> = self
                .buckets
                .iter()
                .filter(|((gx, gy), _)| (xs.0..=xs.1).contains(gx) && (ys.0..=ys.1).contains(gy))
                .flat_map(|(_, v)| v.iter().copied())
                .collect();
            all.sort_unstable();
            return Near::Listed(all.into_iter());
        }
        Near::Cells {
            grid: self,
            xs,
            ys,
            at: (xs.0 <= xs.1 && ys.0 <= ys.1).then_some((xs.0, ys.0)),
            bucket: [].iter(),
        }
    }

    /// The indices of stored points that may lie within `reach` of the
    /// segment `a b` (a superset).
    pub fn near_segment(&self, a: Point, b: Point, reach: f64) -> Near<'_> {
        self.in_box(
            (
                self.key(a.x.min(b.x) - reach),
                self.key(a.x.max(b.x) + reach),
            ),
            (
                self.key(a.y.min(b.y) - reach),
                self.key(a.y.max(b.y) + reach),
            ),
        )
    }
}

/// The answer to a [`PointGrid`] query: the cells walked one by one, or
/// the points of a region-wide box listed.
pub enum Near<'a> {
    /// Walking the cells `xs × ys`, at cell `at`, in `bucket`.
    Cells {
        /// The grid.
        grid: &'a PointGrid,
        /// Column keys, inclusive.
        xs: (i64, i64),
        /// Row keys, inclusive.
        ys: (i64, i64),
        /// The next cell to open (none: all opened).
        at: Option<(i64, i64)>,
        /// What is left of the open cell.
        bucket: std::slice::Iter<'a, usize>,
    },
    /// The points, listed.
    Listed(std::vec::IntoIter<usize>),
}

impl Iterator for Near<'_> {
    type Item = usize;

    fn next(&mut self) -> Option<usize> {
        match self {
            Near::Listed(list) => list.next(),
            Near::Cells {
                grid,
                xs,
                ys,
                at,
                bucket,
            } => loop {
                if let Some(&i) = bucket.next() {
                    return Some(i);
                }
                let cell = (*at)?;
                *at = if cell.1 < ys.1 {
                    Some((cell.0, cell.1 + 1))
                } else if cell.0 < xs.1 {
                    Some((cell.0 + 1, ys.0))
                } else {
                    None
                };
                if let Some(v) = grid.buckets.get(&cell) {
                    *bucket = v.iter();
                }
            },
        }
    }
}

/// Visits, for each point in input order, every earlier point closer than
/// `min_distance` to it (earlier index first, ascending), with their
/// distance; stops when `visit` breaks. Expected linear time.
///
/// (The unit test `example_close_pairs` shows it at work.)
pub fn close_pairs(
    points: &[Point],
    min_distance: f64,
    visit: &mut dyn FnMut(usize, usize, f64) -> std::ops::ControlFlow<()>,
) {
    if min_distance.is_nan() || min_distance <= 0.0 {
        return;
    }
    let mut grid = PointGrid::new(min_distance);
    for (j, &p) in points.iter().enumerate() {
        let mut near: Vec<usize> = grid
            .near(p, min_distance)
            .filter(|&i| points[i].distance(p) < min_distance)
            .collect();
        near.sort_unstable();
        for i in near {
            if visit(i, j, points[i].distance(p)).is_break() {
                return;
            }
        }
        grid.insert(j, p);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::splitmix;

    /// Both ways of answering a box (cell walk, bucket scan) propose every
    /// point within reach and only points of the box's cells.
    #[test]
    fn small_and_region_wide_queries_agree_with_brute_force() {
        let mut state = 7u64;
        let mut uniform = |lo: f64, hi: f64| lo + (hi - lo) * splitmix(&mut state);
        let points: Vec<Point> = (0..400)
            .map(|_| Point::new(uniform(0.0, 1000.0), uniform(0.0, 1000.0)))
            .collect();
        let grid = PointGrid::from_points(&points, 6.0);
        for (reach, q) in [(5.0, 20), (80.0, 20), (700.0, 5), (5000.0, 2)] {
            for _ in 0..q {
                let p = Point::new(uniform(-100.0, 1100.0), uniform(-100.0, 1100.0));
                let mut got: Vec<usize> = grid.near(p, reach).collect();
                got.sort_unstable();
                let n = got.len();
                got.dedup();
                assert_eq!(got.len(), n, "a point proposed twice");
                let cell = |v: f64| (v / 6.0).floor() as i64;
                let in_box = |c: &Point| {
                    (cell(p.x - reach)..=cell(p.x + reach)).contains(&cell(c.x))
                        && (cell(p.y - reach)..=cell(p.y + reach)).contains(&cell(c.y))
                };
                let want: Vec<usize> = (0..points.len()).filter(|&i| in_box(&points[i])).collect();
                assert_eq!(got, want, "reach {reach} at {p:?}");
                assert!(
                    (0..points.len())
                        .filter(|&i| points[i].distance(p) <= reach)
                        .all(|i| got.contains(&i))
                );
            }
        }
    }
}

#[cfg(test)]
mod examples {
    #[allow(unused_imports)]
    use super::*;

    #[test]
    fn example_near() {
        use crate::geometry::{Point, point_grid::PointGrid};
        let pts = [
            Point::new(0.0, 0.0),
            Point::new(2.5, 0.0),
            Point::new(40.0, 40.0),
        ];
        let grid = PointGrid::from_points(&pts, 3.0);
        let mut near: Vec<usize> = grid.near(Point::new(1.0, 0.0), 3.0).collect();
        near.sort();
        assert_eq!(near, [0, 1]);
    }

    #[test]
    fn example_close_pairs() {
        use crate::geometry::{Point, point_grid::close_pairs};
        use std::ops::ControlFlow;
        let pts = [
            Point::new(0.0, 0.0),
            Point::new(9.0, 0.0),
            Point::new(1.0, 0.0),
        ];
        let mut pairs = vec![];
        close_pairs(&pts, 3.0, &mut |i, j, d| {
            pairs.push((i, j, d));
            ControlFlow::Continue(())
        });
        assert_eq!(pairs, [(0, 2, 1.0)]);
    }
}
