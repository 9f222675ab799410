//! A barrier line's positions with a segment tree of price minima over
//! buckets: the best-position query of the module docs.

use super::*;

/// Positions per leaf bucket of a line's tree: a bucket is scanned exactly.
pub(super) const BUCKET: usize = 64;
// A bucket's candidates are one bit each of a `u64` ([`may_beat`]).
const _: () = assert!(BUCKET <= 64);

/// One barrier line's positions, by arc, with a segment tree over buckets of
/// [`BUCKET`] consecutive positions holding price minima.
///
/// The leaf scan reads the coordinates as two arrays (`xs`, `ys`) so that
/// a bucket is screened without square roots in one branch-free pass
/// ([`may_beat`]), and each tree node
/// keeps the arcs of its ends beside its minima, so that a bound reads one
/// cache line.
pub(super) struct Line {
    pub(super) start: Point,
    pub(super) dir: (f64, f64),
    pub(super) arcs: Vec<f64>,
    pub(super) position: Vec<usize>,
    /// Coordinates of the positions, in arc order.
    pub(super) xs: Vec<f64>,
    pub(super) ys: Vec<f64>,
    pub(super) prices: Vec<f64>,
    /// Leaves (buckets) in the tree.
    pub(super) size: usize,
    /// The magnitude of the line's coordinates and arcs, for the rounding
    /// slack of [`Line::bound`].
    pub(super) extent: f64,
    /// How far from the line its positions may lie (0 for a layout edge,
    /// whose positions are on it; a strip's half-width for points in the
    /// plane, [`point_auction`]): the walk measures a UAV's height above
    /// the line less this, so that `√(h² + gap²)` stays a lower bound.
    pub(super) width: f64,
    /// Per node: least price, least price + arc, least price − arc, and the
    /// arcs of its first and last positions (empty nodes: infinite minima).
    pub(super) nodes: Vec<Node>,
}

/// A tree node of a [`Line`].
#[derive(Clone, Copy, Debug)]
pub(super) struct Node {
    pub(super) min: [f64; 3],
    pub(super) ends: (f64, f64),
}

impl Line {
    pub(super) fn new(track: Track) -> Line {
        let buckets = track.arcs.len().div_ceil(BUCKET).max(1);
        let size = buckets.next_power_of_two();
        let count = track.arcs.len();
        let extent = track.start.x.abs()
            + track.start.y.abs()
            + track.arcs.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        let mut line = Line {
            start: track.start,
            dir: track.dir,
            arcs: track.arcs,
            position: track.position,
            xs: track.points.iter().map(|p| p.x).collect(),
            ys: track.points.iter().map(|p| p.y).collect(),
            prices: vec![0.0; count],
            size,
            extent,
            width: 0.0,
            nodes: vec![
                Node {
                    min: [f64::INFINITY; 3],
                    ends: (0.0, 0.0),
                };
                2 * size
            ],
        };
        for node in 1..2 * size {
            let (lo, hi) = line.span(node);
            if lo < count {
                line.nodes[node].ends = (line.arcs[lo], line.arcs[hi]);
            }
        }
        let minima = line.minima();
        for (node, min) in line.nodes.iter_mut().zip(minima) {
            node.min = min;
        }
        line
    }

    /// Every node's minima, computed from the prices alone (index 0 unused).
    pub(super) fn minima(&self) -> Vec<[f64; 3]> {
        let mut min = vec![[f64::INFINITY; 3]; 2 * self.size];
        for b in 0..self.arcs.len().div_ceil(BUCKET) {
            min[self.size + b] = self.bucket_min(b);
        }
        for i in (1..self.size).rev() {
            min[i] = merge(min[2 * i], min[2 * i + 1]);
        }
        min
    }

    pub(super) fn bucket_range(&self, bucket: usize) -> std::ops::Range<usize> {
        let lo = (bucket * BUCKET).min(self.arcs.len());
        lo..((bucket + 1) * BUCKET).min(self.arcs.len())
    }

    pub(super) fn bucket_min(&self, bucket: usize) -> [f64; 3] {
        let range = self.bucket_range(bucket);
        self.prices[range.clone()]
            .iter()
            .zip(&self.arcs[range])
            .fold([f64::INFINITY; 3], |m, (&p, &a)| {
                merge(m, [p, p + a, p - a])
            })
    }

    /// Sets the price at `leaf` and the minima above it, up to the first
    /// that does not change (those above it cannot). A raised price that was
    /// no minimum of its bucket changes none.
    pub(super) fn set(&mut self, leaf: usize, price: f64) {
        let old = std::mem::replace(&mut self.prices[leaf], price);
        let bucket = leaf / BUCKET;
        let mut i = self.size + bucket;
        let a = self.arcs[leaf];
        let was = [old, old + a, old - a];
        let below = self.nodes[i].min;
        if price >= old && (0..3).all(|c| was[c] > below[c]) {
            return;
        }
        let mut min = self.bucket_min(bucket);
        while min != self.nodes[i].min {
            self.nodes[i].min = min;
            if i == 1 {
                break;
            }
            min = merge(min, self.nodes[i ^ 1].min);
            i /= 2;
        }
    }

    /// The positions (indices into `arcs`) a node spans, clipped.
    pub(super) fn span(&self, node: usize) -> (usize, usize) {
        let level = usize::BITS - 1 - node.leading_zeros();
        let width = (self.size >> level) * BUCKET;
        let lo = (node - (1 << level)) * width;
        (lo, (lo + width - 1).min(self.arcs.len().saturating_sub(1)))
    }

    /// An estimate of the least cost + price over a node, for a UAV at
    /// (arc, height), and a lower bound: the estimate less a slack for
    /// rounding.
    ///
    /// On a node wholly to one side of the UAV's foot, the cost is convex in
    /// the arc, so it lies above its tangent at the node's nearer end, whose
    /// slope `t` has magnitude below 1; cost + price is then at least
    /// `c(end) − t·end + t·min(price ± arc) + (1 − t)·min(price)`.
    /// On a node spanning the foot, cost ≥ height. An empty node (no
    /// position: an infinite least price; a position's price is finite)
    /// bounds nothing.
    ///
    /// In floating point the estimate errs by a few units in the last place
    /// of the magnitudes involved (the coordinates, the UAV's arc and
    /// height, the minima): where the UAV sits on a position, the height is
    /// rounding (about 10⁻¹³ m) and the estimate can exceed that position's
    /// value. The lower bound takes off 10⁻¹² of their sum, some 10⁴ times
    /// those errors, so that no node holding a value below the walk's limit
    /// is skipped; the estimate orders the walk.
    #[inline]
    pub(super) fn bound(&self, node: usize, s: f64, h: f64) -> (f64, f64) {
        let Node {
            min: [m0, m_plus, m_minus],
            ends: (a, b),
        } = self.nodes[node];
        if m0 == f64::INFINITY {
            return (f64::INFINITY, f64::INFINITY);
        }
        let margin = |c: f64| c * (1.0 - 1e-12);
        let estimate = if a >= s {
            let c = (h * h + (a - s) * (a - s)).sqrt();
            let t = if c > 0.0 { (a - s) / c } else { 0.0 };
            margin(c) - t * a + t * m_plus + (1.0 - t) * m0
        } else if b <= s {
            let c = (h * h + (s - b) * (s - b)).sqrt();
            let t = if c > 0.0 { (s - b) / c } else { 0.0 };
            margin(c) + t * b + t * m_minus + (1.0 - t) * m0
        } else {
            margin(h) + m0
        };
        let slack = 1e-12 * (self.extent + s.abs() + h + m0.abs() + m_plus.abs() + m_minus.abs());
        (estimate, estimate - slack)
    }
}

pub(super) fn merge(x: [f64; 3], y: [f64; 3]) -> [f64; 3] {
    [x[0].min(y[0]), x[1].min(y[1]), x[2].min(y[2])]
}
