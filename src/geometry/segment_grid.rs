//! A uniform grid over the region that finds which stored segments may meet a
//! query segment, so that intersection tests stay near-linear at fleet scale.
//!
//! Each segment is registered in every cell its (slightly padded) path
//! crosses, column by column; any common point of two segments therefore lies
//! in a cell both are registered in. The grid only proposes candidates: the
//! exact answer always comes from [`crate::geometry::segment_relation`].
//!
//! A pass that queries each segment against those stored before it, then
//! stores it, lists every pair once; [`SegmentGrid::map_earlier`] runs all
//! of its queries at once, in parallel, and returns them in the pass's
//! order, so that what is built from them does not depend on the threads.

use crate::geometry::Segment;
use rayon::prelude::*;

/// Where the cells are.
#[derive(Clone, Copy, Debug)]
struct Layout {
    x0: f64,
    y0: f64,
    cell_w: f64,
    cell_h: f64,
    nx: usize,
    ny: usize,
    pad: f64,
}

impl Layout {
    fn column(&self, x: f64) -> usize {
        (((x - self.x0) / self.cell_w).floor().max(0.0) as usize).min(self.nx - 1)
    }

    fn row(&self, y: f64) -> usize {
        (((y - self.y0) / self.cell_h).floor().max(0.0) as usize).min(self.ny - 1)
    }

    /// Calls `f` with each cell the padded segment passes through, starting
    /// at `s.a` and walking toward `s.b` (so that early exits find what lies
    /// near the start first).
    /// Stops, returning `true`, as soon as `f` returns `true`.
    fn for_cells(&self, s: &Segment, mut f: impl FnMut(usize) -> bool) -> bool {
        let (a, b) = if s.a.x <= s.b.x {
            (s.a, s.b)
        } else {
            (s.b, s.a)
        };
        let xmin = a.x - self.pad;
        let xmax = b.x + self.pad;
        let dx = b.x - a.x;
        let (c0, c1) = (self.column(xmin), self.column(xmax));
        let leftward = s.a.x > s.b.x;
        let downward = s.a.y > s.b.y;
        for i in 0..=(c1 - c0) {
            let c = if leftward { c1 - i } else { c0 + i };
            let cx0 = (self.x0 + c as f64 * self.cell_w).max(xmin);
            let cx1 = (self.x0 + (c + 1) as f64 * self.cell_w).min(xmax);
            // The segment's heights over this column widened by the pad:
            // a point of the column within `pad` of the segment is within
            // `pad` of a segment point whose x lies up to `pad` outside it.
            let (ya, yb) = if dx > 0.0 {
                let at = |x: f64| a.y + (b.y - a.y) * ((x - a.x) / dx).clamp(0.0, 1.0);
                (at(cx0 - self.pad), at(cx1 + self.pad))
            } else {
                (a.y, b.y)
            };
            let (lo, hi) = if ya <= yb { (ya, yb) } else { (yb, ya) };
            let (r0, r1) = (self.row(lo - self.pad), self.row(hi + self.pad));
            for j in 0..=(r1 - r0) {
                let r = if downward { r1 - j } else { r0 + j };
                if f(r * self.nx + c) {
                    return true;
                }
            }
        }
        false
    }
}

/// Stored segments, bucketed by grid cell.
#[derive(Clone, Debug)]
pub struct SegmentGrid {
    layout: Layout,
    cells: Vec<Vec<u32>>,
    segments: Vec<Segment>,
    /// Scratch of [`SegmentGrid::any_candidate`].
    marks: Marks,
}

impl SegmentGrid {
    /// A grid over `[x0, x1] × [y0, y1]` sized for about `expected` segments.
    ///
    /// Segments outside the bounds are still found (clamped to edge cells).
    pub fn new(x0: f64, y0: f64, x1: f64, y1: f64, expected: usize) -> Self {
        SegmentGrid::with_reach(x0, y0, x1, y1, expected, 0.0)
    }

    /// Like [`SegmentGrid::new`], but segments are registered (and queried)
    /// in every cell within `reach / 2` of them, so that
    /// [`SegmentGrid::any_candidate`] proposes every stored segment that comes
    /// within `reach` of the query.
    pub fn with_reach(x0: f64, y0: f64, x1: f64, y1: f64, expected: usize, reach: f64) -> Self {
        let w = (x1 - x0).max(f64::MIN_POSITIVE);
        let h = (y1 - y0).max(f64::MIN_POSITIVE);
        let n = expected.max(1) as f64;
        let nx = ((n * w / h).sqrt().ceil() as usize).clamp(1, 1024);
        let ny = ((n * h / w).sqrt().ceil() as usize).clamp(1, 1024);
        SegmentGrid {
            layout: Layout {
                x0,
                y0,
                cell_w: w / nx as f64,
                cell_h: h / ny as f64,
                nx,
                ny,
                pad: 1e-9 * (w + h) + reach / 2.0,
            },
            cells: vec![Vec::new(); nx * ny],
            segments: Vec::new(),
            marks: Marks::default(),
        }
    }

    /// Stores a segment; returns its index.
    pub fn insert(&mut self, s: Segment) -> usize {
        let id = self.segments.len();
        let mut cells = Vec::new();
        self.layout.for_cells(&s, |c| {
            cells.push(c);
            false
        });
        for c in cells {
            self.cells[c].push(id as u32);
        }
        self.segments.push(s);
        id
    }

    /// Calls `f` once with the index of each stored segment that may meet `s`
    /// (a superset of those that do); stops early when `f` returns `true`.
    /// Returns whether it stopped early.
    pub fn any_candidate(
        &mut self,
        s: &Segment,
        mut f: impl FnMut(usize, &Segment) -> bool,
    ) -> bool {
        let epoch = self.marks.next(self.segments.len());
        let layout = self.layout;
        let (cells, seen, segments) = (&self.cells, &mut self.marks.seen, &self.segments);
        layout.for_cells(s, |c| {
            cells[c].iter().any(|&id| {
                let id = id as usize;
                seen[id] != epoch && {
                    seen[id] = epoch;
                    f(id, &segments[id])
                }
            })
        })
    }

    /// Maps every stored segment `i`, in parallel, to `f(i, earlier)`:
    /// `earlier` lists the segments stored before it that may meet it (a
    /// superset of those that do), in the order
    /// [`SegmentGrid::any_candidate`] would have proposed them just before
    /// `i` was stored. So a pass that queries each segment and then stores
    /// it, run as `map_earlier` and replayed in order, gives the same result
    /// on every core. Returns the results in storage order.
    ///
    /// Complexity: that of querying every segment, spread over rayon's
    /// threads, each with its own scratch of one `u32` per segment.
    ///
    /// (The unit test `example_map_earlier` shows it at work.)
    pub fn map_earlier<T: Send>(&self, f: impl Fn(usize, &[usize]) -> T + Sync) -> Vec<T> {
        let n = self.segments.len();
        (0..n)
            .into_par_iter()
            .with_min_len(256)
            .map_init(
                || (Marks::new(n), Vec::new()),
                |(marks, earlier), i| {
                    earlier.clear();
                    self.each_earlier(i, marks, |j| earlier.push(j));
                    f(i, earlier)
                },
            )
            .collect()
    }

    /// Calls `f` with each segment stored before segment `i` that may meet
    /// it, in the order of [`SegmentGrid::map_earlier`]'s lists, using
    /// `marks` as scratch: for going over one segment's list again without
    /// keeping it.
    ///
    /// (The unit test `example_each_earlier` shows it at work.)
    pub fn each_earlier(&self, i: usize, marks: &mut Marks, mut f: impl FnMut(usize)) {
        let epoch = marks.next(self.segments.len());
        let seen = &mut marks.seen;
        self.layout.for_cells(&self.segments[i], |c| {
            // Each cell lists its segments in storage order.
            for &id in self.cells[c].iter().take_while(|&&id| (id as usize) < i) {
                if seen[id as usize] != epoch {
                    seen[id as usize] = epoch;
                    f(id as usize);
                }
            }
            false
        });
    }
}

/// Scratch for [`SegmentGrid::each_earlier`] (and the grid's own for
/// [`SegmentGrid::any_candidate`]): which segments a query has proposed
/// already (one `u32` per segment).
///
/// (The unit test `example_marks` shows it at work.)
#[derive(Clone, Debug, Default)]
pub struct Marks {
    seen: Vec<u32>,
    epoch: u32,
}

impl Marks {
    /// Marks for a grid of up to `segments` segments (they grow as needed).
    pub fn new(segments: usize) -> Marks {
        Marks {
            seen: vec![0; segments],
            epoch: 0,
        }
    }

    /// Starts a query over `segments` segments: its epoch.
    fn next(&mut self, segments: usize) -> u32 {
        if self.seen.len() < segments {
            self.seen.resize(segments, 0);
        }
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            self.seen.iter_mut().for_each(|x| *x = 0);
            self.epoch = 1;
        }
        self.epoch
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Point, segment_relation};
    use crate::test_rng::splitmix;

    #[test]
    fn finds_every_intersecting_pair_found_by_brute_force() {
        let mut state = 7;
        let mut segs = Vec::new();
        for i in 0..400 {
            let a = Point::new(splitmix(&mut state) * 100.0, splitmix(&mut state) * 100.0);
            // Mix long, short, axis-parallel and degenerate segments.
            let b = match i % 5 {
                0 => Point::new(a.x, splitmix(&mut state) * 100.0),
                1 => Point::new(splitmix(&mut state) * 100.0, a.y),
                2 => a,
                _ => Point::new(splitmix(&mut state) * 100.0, splitmix(&mut state) * 100.0),
            };
            segs.push(Segment::new(a, b));
        }
        // Segments sharing points exactly: chain endpoints.
        for i in 0..50 {
            let s = segs[i];
            segs.push(Segment::new(s.b, Point::new(50.0, 50.0)));
        }
        let mut grid = SegmentGrid::new(0.0, 0.0, 100.0, 100.0, segs.len());
        let mut found = 0usize;
        for s in &segs {
            grid.any_candidate(s, |_, t| {
                found += segment_relation(s, t).intersects() as usize;
                false
            });
            grid.insert(*s);
        }
        let mut brute = 0usize;
        for j in 0..segs.len() {
            for i in 0..j {
                brute += segment_relation(&segs[i], &segs[j]).intersects() as usize;
            }
        }
        assert!(brute > 100, "the fixture should have many intersections");
        assert_eq!(found, brute);
    }

    /// `map_earlier` proposes, for each segment, exactly the candidates and
    /// in the order a pass of `any_candidate` then `insert` proposes them,
    /// with a reach and without, on segments far outside the bounds too.
    #[test]
    fn earlier_candidates_are_those_of_one_pass() {
        let mut state = 19;
        let mut r = || splitmix(&mut state);
        let segs: Vec<Segment> = (0..3000)
            .map(|i| {
                let a = Point::new(r() * 1000.0, r() * 1000.0);
                let b = match i % 4 {
                    0 => a,
                    1 => Point::new(a.x + r() * 30.0, a.y - r() * 30.0),
                    2 => Point::new(r() * 3000.0 - 1000.0, r() * 1000.0),
                    _ => Point::new(r() * 1000.0, r() * 1000.0),
                };
                Segment::new(a, b)
            })
            .collect();
        for reach in [0.0, 25.0] {
            let mut grid = SegmentGrid::with_reach(0.0, 0.0, 1000.0, 1000.0, segs.len(), reach);
            let mut pass = Vec::new();
            for s in &segs {
                let mut met = Vec::new();
                grid.any_candidate(s, |j, _| {
                    met.push(j);
                    false
                });
                pass.push(met);
                grid.insert(*s);
            }
            let earlier = grid.map_earlier(|_, earlier| earlier.to_vec());
            assert!(pass.iter().map(Vec::len).sum::<usize>() > 10_000);
            assert_eq!(earlier, pass, "reach {reach}");
        }
    }

    /// Distance between two segments (floating point).
    fn apart(s: &Segment, t: &Segment) -> f64 {
        if segment_relation(s, t).intersects() {
            return 0.0;
        }
        let d = |p: Point, q: &Segment| {
            let (dx, dy) = (q.b.x - q.a.x, q.b.y - q.a.y);
            let len2 = dx * dx + dy * dy;
            let k = if len2 > 0.0 {
                (((p.x - q.a.x) * dx + (p.y - q.a.y) * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (p.x - q.a.x - k * dx).hypot(p.y - q.a.y - k * dy)
        };
        d(s.a, t).min(d(s.b, t)).min(d(t.a, s)).min(d(t.b, s))
    }

    #[test]
    fn proposes_every_pair_within_reach() {
        // Steep and shallow segments across cell boundaries (the case a
        // column-by-column walk once missed), and points.
        let mut state = 11;
        let mut segs = Vec::new();
        for i in 0..600 {
            let a = Point::new(splitmix(&mut state) * 1000.0, splitmix(&mut state) * 1000.0);
            let b = match i % 4 {
                0 => Point::new(
                    a.x + (splitmix(&mut state) - 0.5) * 10.0,
                    a.y + (splitmix(&mut state) - 0.5) * 300.0,
                ),
                1 => Point::new(
                    a.x + (splitmix(&mut state) - 0.5) * 300.0,
                    a.y + (splitmix(&mut state) - 0.5) * 10.0,
                ),
                2 => a,
                _ => Point::new(
                    a.x + (splitmix(&mut state) - 0.5) * 100.0,
                    a.y + (splitmix(&mut state) - 0.5) * 100.0,
                ),
            };
            segs.push(Segment::new(a, b));
        }
        for reach in [3.0, 10.0, 40.0] {
            let mut grid = SegmentGrid::with_reach(0.0, 0.0, 1000.0, 1000.0, segs.len(), reach);
            let mut proposed = std::collections::HashSet::new();
            for (j, s) in segs.iter().enumerate() {
                grid.any_candidate(s, |i, _| {
                    proposed.insert((i, j));
                    false
                });
                grid.insert(*s);
            }
            let mut within = 0;
            for j in 0..segs.len() {
                for i in 0..j {
                    if apart(&segs[i], &segs[j]) < reach {
                        within += 1;
                        assert!(
                            proposed.contains(&(i, j)),
                            "reach {reach}: {:?} and {:?} missed",
                            segs[i],
                            segs[j]
                        );
                    }
                }
            }
            assert!(within > 50, "{within}");
        }
    }
}

#[cfg(test)]
mod examples {
    #[allow(unused_imports)]
    use super::*;

    #[test]
    fn example_map_earlier() {
        use crate::geometry::segment_grid::SegmentGrid;
        use crate::geometry::{Point, Segment};
        let mut grid = SegmentGrid::new(0.0, 0.0, 10.0, 10.0, 3);
        for (a, b) in [
            ((0.0, 0.0), (10.0, 10.0)),
            ((0.0, 10.0), (10.0, 0.0)),
            ((0.0, 5.0), (1.0, 5.0)),
        ] {
            grid.insert(Segment::new(Point::new(a.0, a.1), Point::new(b.0, b.1)));
        }
        let earlier = grid.map_earlier(|_, earlier| earlier.to_vec());
        assert!(earlier[0].is_empty());
        assert_eq!(earlier[1], [0]);
    }

    #[test]
    fn example_each_earlier() {
        use crate::geometry::segment_grid::{Marks, SegmentGrid};
        use crate::geometry::{Point, Segment};
        let mut grid = SegmentGrid::new(0.0, 0.0, 10.0, 10.0, 2);
        grid.insert(Segment::new(Point::new(0.0, 0.0), Point::new(10.0, 10.0)));
        grid.insert(Segment::new(Point::new(0.0, 10.0), Point::new(10.0, 0.0)));
        let mut marks = Marks::new(2);
        let mut met = Vec::new();
        grid.each_earlier(1, &mut marks, |j| met.push(j));
        assert_eq!(met, [0]);
    }

    #[test]
    fn example_marks() {
        use crate::geometry::segment_grid::Marks;
        let marks = Marks::new(100);
        let _ = marks;
    }
}
