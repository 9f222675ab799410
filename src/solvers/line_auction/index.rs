//! The line index: a tree over many lines, so that a walk skips lines
//! that hold no value below its `K`-th found.

use super::*;

/// Lines at or above this count are looked up through a [`LineIndex`]
/// (below it, a walk tries every line's root).
pub(super) const INDEX_MIN: usize = 16;

/// A tree over the lines (in the order of their boxes' centres along a
/// Z-curve) keeping, per node, the box around its lines' positions and the
/// least price on them: a UAV at distance `d` from a node's box pays at
/// least `d` + that price for any position under it. A walk skips the lines
/// under every node where that bound is no less than the `K`-th value it
/// has found (after the idle objects): no value there could enter its
/// answer, so skipping them changes nothing, ties included (the other
/// lines keep their order). Bounds carry a slack of 10⁻⁹ of the magnitudes
/// involved, far above the rounding of the distances.
pub(super) struct LineIndex {
    /// Leaves in the tree (a power of two); 0 when lines are few.
    pub(super) size: usize,
    /// The lines.
    pub(super) lines: usize,
    /// Per node: box (x0, y0, x1, y1) and least price (empty: infinite).
    pub(super) nodes: Vec<([f64; 4], f64)>,
    /// Per tree leaf, its line (`u32::MAX`: none).
    pub(super) line_at: Vec<u32>,
    /// Per line, its tree leaf.
    pub(super) leaf_of: Vec<usize>,
}

impl LineIndex {
    /// No tree: every one of `count` lines is tried.
    pub(super) fn every(count: usize) -> LineIndex {
        LineIndex {
            size: 0,
            lines: count,
            nodes: Vec::new(),
            line_at: Vec::new(),
            leaf_of: Vec::new(),
        }
    }

    pub(super) fn new(lines: &[Line]) -> LineIndex {
        if lines.len() < INDEX_MIN {
            return LineIndex::every(lines.len());
        }
        let boxes: Vec<[f64; 4]> = lines
            .iter()
            .map(|l| {
                let (xs, ys) = (l.xs.iter().copied(), l.ys.iter().copied());
                [
                    xs.clone().fold(f64::INFINITY, f64::min),
                    ys.clone().fold(f64::INFINITY, f64::min),
                    xs.fold(f64::NEG_INFINITY, f64::max),
                    ys.fold(f64::NEG_INFINITY, f64::max),
                ]
            })
            .collect();
        let (mut lo, mut hi) = (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for b in boxes.iter().filter(|b| b[0] <= b[2]) {
            lo = (lo.0.min(b[0]), lo.1.min(b[1]));
            hi = (hi.0.max(b[2]), hi.1.max(b[3]));
        }
        // Z-order of the centres (empty lines last).
        let z = |b: &[f64; 4]| {
            if b[0] > b[2] {
                return u64::MAX;
            }
            z_order(Point::new((b[0] + b[2]) / 2.0, (b[1] + b[3]) / 2.0), lo, hi)
        };
        let mut order: Vec<usize> = (0..lines.len()).collect();
        order.sort_by_key(|&l| (z(&boxes[l]), l));
        let size = lines.len().next_power_of_two();
        let none = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        let mut index = LineIndex {
            size,
            lines: lines.len(),
            nodes: vec![(none, f64::INFINITY); 2 * size],
            line_at: vec![u32::MAX; size],
            leaf_of: vec![0; lines.len()],
        };
        for (leaf, &l) in order.iter().enumerate() {
            index.line_at[leaf] = l as u32;
            index.leaf_of[l] = leaf;
            index.nodes[size + leaf] = (boxes[l], lines[l].nodes[1].min[0]);
        }
        for i in (1..size).rev() {
            let ((a, p), (b, q)) = (index.nodes[2 * i], index.nodes[2 * i + 1]);
            let both = [
                a[0].min(b[0]),
                a[1].min(b[1]),
                a[2].max(b[2]),
                a[3].max(b[3]),
            ];
            index.nodes[i] = (both, p.min(q));
        }
        index
    }

    /// Line `line`'s least price is now `least`.
    pub(super) fn set(&mut self, line: usize, least: f64) {
        if self.size == 0 {
            return;
        }
        let mut i = self.size + self.leaf_of[line];
        self.nodes[i].1 = least;
        while i > 1 {
            i /= 2;
            let m = self.nodes[2 * i].1.min(self.nodes[2 * i + 1].1);
            if self.nodes[i].1 == m {
                break;
            }
            self.nodes[i].1 = m;
        }
    }

    /// Calls `f` with every line that may hold a value below `limit` for a
    /// UAV at `u` (every line, without a tree).
    pub(super) fn near(&self, u: Point, limit: f64, mut f: impl FnMut(usize)) {
        if self.size == 0 {
            (0..self.lines).for_each(f);
            return;
        }
        // Depth first; a tree over at most 2³² lines is at most 33 deep.
        let mut todo = [0usize; 64];
        let (mut count, mut node) = (0, 1);
        loop {
            let ([x0, y0, x1, y1], least) = self.nodes[node];
            let dx = (x0 - u.x).max(u.x - x1).max(0.0);
            let dy = (y0 - u.y).max(u.y - y1).max(0.0);
            let d = (dx * dx + dy * dy).sqrt();
            let magnitude = u.x.abs() + u.y.abs() + x0.abs() + y0.abs() + x1.abs() + y1.abs();
            let slack = 1e-9 * (d + least.abs() + magnitude);
            // (An empty node: an infinite price, never below the limit.)
            if d + least - slack < limit {
                if node >= self.size {
                    f(self.line_at[node - self.size] as usize);
                } else {
                    todo[count] = 2 * node + 1;
                    count += 1;
                    node *= 2;
                    continue;
                }
            }
            if count == 0 {
                return;
            }
            count -= 1;
            node = todo[count];
        }
    }
}
