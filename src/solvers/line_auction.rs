//! The MUCofRE assignment at fleet scale: an ε-scaling auction in which UAVs
//! bid for positions, each bid answered exactly over **every** position by a
//! best-position query that uses the fact that positions lie on a few
//! lines: the layout's edges (the paper's two diagonals, a Steiner tree's
//! five edges, a perimeter's sides).
//!
//! # The query
//! A UAV at arc `s` along a line and at distance `h` from it is at
//! `√(h² + (s′ − s)²)` from the position at arc `s′`. Each line keeps its
//! positions sorted by arc in a segment tree holding the least price below
//! each node; a node spanning arcs `[a, b]` costs at least
//! `√(h² + gap²) + min price`, with `gap` the distance from `s` to `[a, b]`.
//! A depth-first walk of both trees, the child with the lower bound first
//! and every node pruned against the second cheapest found so far, yields
//! the two cheapest positions (cost + price) exactly, visiting only nodes
//! that could beat them (a best-first walk over a heap visits fewer nodes
//! but spent more time in the heap than it saved: 18 s against 25 s for the
//! auction at 40,000 UAVs). Prices
//! of nearby positions are close at equilibrium, so walks stay short.
//!
//! # Many lines
//! With many regions (or layouts of many edges), trying every line's root
//! would cost each bid as much as the lines are many: 2,000 lines for
//! 1,000 square regions. A `LineIndex` over the lines keeps each
//! subtree's box and least price, and a walk takes only the lines whose
//! bound (distance to the box + least price) is below the `K`-th value it
//! has after the idle objects. A skipped line holds no value that could
//! enter the answer, and the lines walked keep their order, so answers are
//! unchanged, ties included (a test checks every bid of an auction over 48
//! lines against a walk over every line).
//!
//! # A leaf, and where data sits
//! A walk that reaches a leaf first screens its `BUCKET` (64) positions
//! without square roots: `d² ≤ r²` with `r` the room left below the walk's
//! limit after the price, widened by `10⁻¹²` of the limit so that rounding
//! never drops a position whose value is below the limit (`may_beat`
//! carries the proof; four positions at a time with AVX, the same mask).
//! Only those screened in are priced exactly and offered, in arc order as
//! before, so answers are unchanged. Inside the auction, UAVs are numbered
//! along a Z-curve of their starts, so that UAVs that outbid each other
//! sit near each other in memory; each phase still lets them bid first in
//! the instance's order, and every result is given in it (a test checks
//! that the market's order changes nothing).
//!
//! # Recall: answers without a walk
//! Prices only rise, so an object's cost + price for a UAV never falls. A
//! walk for the `K` cheapest objects (`K` = [`RECALL`]) therefore leaves a
//! lasting fact: every other object costs at least the `K`-th value found,
//! the UAV's *floor*. At its next bid, the UAV re-prices its `K` recalled
//! objects (`K` square roots); if the two cheapest of them are below the
//! floor and differ, they are the two cheapest of all, and the cheapest is
//! the one a walk would return (nothing ties with it), so no walk is
//! needed. Otherwise it walks, seeking only values below its `K`-th recalled
//! value: `K` real objects cost at most that, so the answer is among the
//! values below it, or else the second value *is* it, or else the cheapest
//! ties, and only then is the walk made without that limit ([`Market::walk`]).
//! The answers are those of a plain walk in every case, ties included (a
//! test checks every bid of several auctions against one), so plans are
//! unchanged. Recalls pay in the last phases, once prices settle: on the
//! dense 40,000-UAV instance, from ε ≈ 10⁻⁶·scale on, 60–99% of the bids are
//! answered so, against almost none before (where ε-sized raises lift a
//! UAV's recalled objects over its floor between its bids); so walks keep
//! `K` objects only in a phase after one in which a sixth of the tries were
//! answered, and one UAV in [`SAMPLE`] tries in every phase.
//!
//! # The auction and its certificate
//! Bertsekas' forward auction in cost-minimising form, Gauss–Seidel, with ε
//! shrinking by [`SHRINK`] per phase down to `TARGET_GAP · scale / 2`: a UAV
//! without a position takes its cheapest, raising that position's price by
//! the gap to its second cheapest plus ε. With more UAVs than positions,
//! `k − n` interchangeable "stay idle" objects of cost 0 make the problem
//! square. At the end every UAV holds an object within ε of its cheapest over
//! all pairs, and the prices give a dual solution whose objective is within
//! `k · ε` of the total: the returned gap is computed from exact per-UAV
//! minima, and [`super::lap::certify`] re-checks it pair by pair.

use super::lap::{LapSolution, cost};
use super::{Instance, lap::LapError};
use crate::geometry::{Point, Total};
use rayon::prelude::*;
use std::collections::BTreeSet;

/// The relative optimality gap the auction aims to prove.
pub const TARGET_GAP: f64 = 1e-10;
/// The factor by which ε shrinks per phase.
pub const SHRINK: f64 = 3.0;

const FREE: usize = usize::MAX;

/// One layout edge's positions in arc order: where they are along the edge
/// (`arcs`, from `start` in direction `dir`), which positions they are, and
/// their coordinates. A position where edges meet is on each of them.
#[derive(Clone, Debug)]
pub(crate) struct Track {
    pub(crate) start: Point,
    pub(crate) dir: (f64, f64),
    pub(crate) arcs: Vec<f64>,
    pub(crate) position: Vec<usize>,
    pub(crate) points: Vec<Point>,
}

impl Track {
    /// A point's (arc, height) in this track's frame.
    pub(crate) fn frame(&self, u: Point) -> (f64, f64) {
        let (ox, oy) = (u.x - self.start.x, u.y - self.start.y);
        (
            ox * self.dir.0 + oy * self.dir.1,
            (ox * self.dir.1 - oy * self.dir.0).abs(),
        )
    }
}

/// The tracks of every layout edge holding positions, and for each position
/// its (track, index) places (one, or several where edges meet).
pub(crate) fn tracks(instance: &Instance<'_>) -> (Vec<Track>, Vec<Vec<(usize, usize)>>) {
    let n = instance.positions.len();
    let mut leaves = vec![Vec::new(); n];
    let all_points: Vec<Point> = instance.positions.iter().map(|p| p.point).collect();
    // One track per layout edge of every region (on the paper's layout, L1
    // and L2), holding the positions generated on it.
    let mut on_edge: std::collections::HashMap<(usize, usize), Vec<usize>> =
        std::collections::HashMap::new();
    for (i, p) in instance.positions.iter().enumerate() {
        for o in &p.origins {
            let list = on_edge.entry((o.region, o.edge)).or_default();
            if list.last() != Some(&i) {
                list.push(i);
            }
        }
    }
    let mut tracks: Vec<Track> = Vec::new();
    for (region, site) in instance.field.sites.iter().enumerate() {
        for (edge, e) in site.layout.edges.iter().enumerate() {
            let Some(members) = on_edge.get(&(region, edge)) else {
                continue;
            };
            let length = e.length();
            let (s, t) = (e.from, e.to);
            let dir = if length > 0.0 {
                ((t.x - s.x) / length, (t.y - s.y) / length)
            } else {
                (1.0, 0.0)
            };
            let mut entries: Vec<(f64, usize)> = members
                .iter()
                .map(|&i| {
                    let p = all_points[i];
                    let (ox, oy) = (p.x - s.x, p.y - s.y);
                    (ox * dir.0 + oy * dir.1, i)
                })
                .collect();
            entries.sort_by(|a, b| a.0.total_cmp(&b.0));
            let track = Track {
                start: s,
                dir,
                arcs: entries.iter().map(|e| e.0).collect(),
                position: entries.iter().map(|e| e.1).collect(),
                points: entries.iter().map(|e| all_points[e.1]).collect(),
            };
            let l = tracks.len();
            for (leaf, &p) in track.position.iter().enumerate() {
                leaves[p].push((l, leaf));
            }
            tracks.push(track);
        }
    }
    (tracks, leaves)
}

/// Positions per leaf bucket of a line's tree: a bucket is scanned exactly.
const BUCKET: usize = 64;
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
struct Line {
    start: Point,
    dir: (f64, f64),
    arcs: Vec<f64>,
    position: Vec<usize>,
    /// Coordinates of the positions, in arc order.
    xs: Vec<f64>,
    ys: Vec<f64>,
    prices: Vec<f64>,
    /// Leaves (buckets) in the tree.
    size: usize,
    /// The magnitude of the line's coordinates and arcs, for the rounding
    /// slack of [`Line::bound`].
    extent: f64,
    /// Per node: least price, least price + arc, least price − arc, and the
    /// arcs of its first and last positions (empty nodes: infinite minima).
    nodes: Vec<Node>,
}

/// A tree node of a [`Line`].
#[derive(Clone, Copy, Debug)]
struct Node {
    min: [f64; 3],
    ends: (f64, f64),
}

impl Line {
    fn new(track: Track) -> Line {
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
    fn minima(&self) -> Vec<[f64; 3]> {
        let mut min = vec![[f64::INFINITY; 3]; 2 * self.size];
        for b in 0..self.arcs.len().div_ceil(BUCKET) {
            min[self.size + b] = self.bucket_min(b);
        }
        for i in (1..self.size).rev() {
            min[i] = merge(min[2 * i], min[2 * i + 1]);
        }
        min
    }

    fn bucket_range(&self, bucket: usize) -> std::ops::Range<usize> {
        let lo = (bucket * BUCKET).min(self.arcs.len());
        lo..((bucket + 1) * BUCKET).min(self.arcs.len())
    }

    fn bucket_min(&self, bucket: usize) -> [f64; 3] {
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
    fn set(&mut self, leaf: usize, price: f64) {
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
    fn span(&self, node: usize) -> (usize, usize) {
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
    fn bound(&self, node: usize, s: f64, h: f64) -> (f64, f64) {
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

/// A mask of the positions `j` of a bucket (coordinates `xs[j]`, `ys[j]`,
/// non-negative price `prices[j]`) whose value for a UAV at `u`, computed
/// as `cost(u, p) + price`, may be below `limit`: bit `j` is set for every
/// such position, and for few others. No square root is taken.
///
/// Bit `j` is clear only where `d² > r²`, with `d²` the squared distance
/// and `r = max(limit′ − price, 0)`, `limit′ = limit + 10⁻¹²·|limit| +
/// 10⁻¹⁵⁰`. A value below `limit` has `price < limit` (roots are never
/// negative, and rounding a sum is monotone), so `0 ≤ price < limit`, and
/// its root `d` is below `limit − price` up to a few units in the last
/// place of `limit`; `limit′` exceeds `limit` by some 10⁴ of those, which
/// covers the rounding of `d²`, of `r` and of `r²` too (relative to `r`,
/// itself at least `10⁻¹²·limit`), and the `10⁻¹⁵⁰` keeps `r²` clear of
/// underflow. An infinite `limit` sets every bit. (All this for finite
/// coordinates and prices, as the auction's are.)
///
/// On x86-64 processors with AVX, four positions are screened at a time,
/// with the same operations in the same order, hence the same mask (a test
/// checks it).
///
/// # Panics
/// In debug builds, with more than 64 positions.
#[inline]
fn may_beat(u: Point, xs: &[f64], ys: &[f64], prices: &[f64], limit: f64) -> u64 {
    debug_assert!(xs.len() <= 64 && ys.len() == xs.len() && prices.len() == xs.len());
    let reach = limit + (1e-12 * limit.abs() + 1e-150);
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the processor has AVX, checked just above; nothing else
        // is asked of the caller.
        return unsafe { may_beat_avx(u, xs, ys, prices, reach) };
    }
    may_beat_portable(u, xs, ys, prices, reach)
}

/// Position `j`'s test in [`may_beat`], for `reach` = `limit′`.
#[inline]
fn may_beat_one(u: Point, x: f64, y: f64, price: f64, reach: f64) -> bool {
    let d2 = Point::new(x, y).distance_squared(u);
    let r = (reach - price).max(0.0);
    d2 <= r * r
}

/// [`may_beat`] in portable code, for `reach` = `limit′`.
fn may_beat_portable(u: Point, xs: &[f64], ys: &[f64], prices: &[f64], reach: f64) -> u64 {
    // One byte per position (a loop the compiler vectorises), then the
    // bytes' low bits gathered eight at a time by a multiplication: byte
    // `i` of a chunk lands on bit 56 + i, and no two partial products
    // below meet (so none carries into the top byte).
    let mut keep = [0u8; 64];
    for (((k, &x), &y), &price) in keep.iter_mut().zip(xs).zip(ys).zip(prices) {
        *k = u8::from(may_beat_one(u, x, y, price, reach));
    }
    let mut may = 0u64;
    for (c, chunk) in keep.chunks_exact(8).enumerate() {
        let bytes = u64::from_le_bytes(chunk.try_into().expect("eight bytes"));
        may |= (bytes.wrapping_mul(0x0102_0408_1020_4080) >> 56) << (8 * c);
    }
    may
}

/// [`may_beat`] four positions at a time with AVX, for `reach` = `limit′`:
/// per lane the operations of [`may_beat_one`], in its order.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn may_beat_avx(u: Point, xs: &[f64], ys: &[f64], prices: &[f64], reach: f64) -> u64 {
    use std::arch::x86_64::*;
    let (ux, uy) = (_mm256_set1_pd(u.x), _mm256_set1_pd(u.y));
    let (vr, zero) = (_mm256_set1_pd(reach), _mm256_setzero_pd());
    let mut may = 0u64;
    let quads = xs
        .chunks_exact(4)
        .zip(ys.chunks_exact(4))
        .zip(prices.chunks_exact(4));
    for (c, ((x, y), p)) in quads.enumerate() {
        let x = _mm256_set_pd(x[3], x[2], x[1], x[0]);
        let y = _mm256_set_pd(y[3], y[2], y[1], y[0]);
        let p = _mm256_set_pd(p[3], p[2], p[1], p[0]);
        let (dx, dy) = (_mm256_sub_pd(x, ux), _mm256_sub_pd(y, uy));
        let d2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
        let r = _mm256_max_pd(_mm256_sub_pd(vr, p), zero);
        let kept = _mm256_cmp_pd::<_CMP_LE_OQ>(d2, _mm256_mul_pd(r, r));
        may |= u64::from(_mm256_movemask_pd(kept) as u32) << (4 * c);
    }
    for j in xs.len() / 4 * 4..xs.len() {
        may |= u64::from(may_beat_one(u, xs[j], ys[j], prices[j], reach)) << j;
    }
    may
}

fn merge(x: [f64; 3], y: [f64; 3]) -> [f64; 3] {
    [x[0].min(y[0]), x[1].min(y[1]), x[2].min(y[2])]
}

/// The place of `p` along a Z-curve over the box from `lo` to `hi`, on a
/// grid of 2¹⁶ by 2¹⁶ cells (points outside count as on its border).
fn z_order(p: Point, lo: (f64, f64), hi: (f64, f64)) -> u64 {
    let cell = |v: f64, a: f64, b: f64| {
        let t = if b > a { (v - a) / (b - a) } else { 0.0 };
        (t.clamp(0.0, 1.0) * 65535.0) as u32
    };
    let (x, y) = (cell(p.x, lo.0, hi.0), cell(p.y, lo.1, hi.1));
    (0..16).fold(0u64, |z, bit| {
        z | (u64::from((x >> bit) & 1) << (2 * bit)) | (u64::from((y >> bit) & 1) << (2 * bit + 1))
    })
}

/// The UAVs in Z-order of their starts (ties by index): the market's order
/// of UAVs, so that UAVs near each other, which outbid each other, sit near
/// each other in memory. Nothing in the auction depends on how it numbers
/// UAVs but where their data sits: each phase lets them bid first in the
/// instance's order, and the sample of [`SAMPLE`] is taken by the
/// instance's index.
fn uav_order(starts: &[Point]) -> Vec<u32> {
    let (mut lo, mut hi) = (
        (f64::INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for p in starts {
        lo = (lo.0.min(p.x), lo.1.min(p.y));
        hi = (hi.0.max(p.x), hi.1.max(p.y));
    }
    let count = u32::try_from(starts.len()).expect("fewer than 2³² UAVs");
    let mut order: Vec<u32> = (0..count).collect();
    order.sort_by_key(|&i| (z_order(starts[i as usize], lo, hi), i));
    order
}

/// Lines at or above this count are looked up through a [`LineIndex`]
/// (below it, a walk tries every line's root).
const INDEX_MIN: usize = 16;

/// A tree over the lines (in the order of their boxes' centres along a
/// Z-curve) keeping, per node, the box around its lines' positions and the
/// least price on them: a UAV at distance `d` from a node's box pays at
/// least `d` + that price for any position under it. A walk skips the lines
/// under every node where that bound is no less than the `K`-th value it
/// has found (after the idle objects): no value there could enter its
/// answer, so skipping them changes nothing, ties included (the other
/// lines keep their order). Bounds carry a slack of 10⁻⁹ of the magnitudes
/// involved, far above the rounding of the distances.
struct LineIndex {
    /// Leaves in the tree (a power of two); 0 when lines are few.
    size: usize,
    /// The lines.
    lines: usize,
    /// Per node: box (x0, y0, x1, y1) and least price (empty: infinite).
    nodes: Vec<([f64; 4], f64)>,
    /// Per tree leaf, its line (`u32::MAX`: none).
    line_at: Vec<u32>,
    /// Per line, its tree leaf.
    leaf_of: Vec<usize>,
}

impl LineIndex {
    /// No tree: every one of `count` lines is tried.
    fn every(count: usize) -> LineIndex {
        LineIndex {
            size: 0,
            lines: count,
            nodes: Vec::new(),
            line_at: Vec::new(),
            leaf_of: Vec::new(),
        }
    }

    fn new(lines: &[Line]) -> LineIndex {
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
    fn set(&mut self, line: usize, least: f64) {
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
    fn near(&self, u: Point, limit: f64, mut f: impl FnMut(usize)) {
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

struct Market<'a> {
    /// The UAVs' starts, in the market's order of UAVs (see [`uav_order`]).
    starts: Vec<Point>,
    /// Per UAV of the market, its index in the instance.
    original: Vec<u32>,
    /// The UAVs in the instance's order, as the market numbers them: the
    /// order in which each phase lets them bid first.
    first_bids: Vec<usize>,
    points: Vec<Point>,
    lines: Vec<Line>,
    /// Where the lines are, to skip those far from a UAV (many regions).
    index: LineIndex,
    /// (line, leaf) of each position, one or more (where edges meet):
    /// those of position `p` are `places[place_start[p]..place_start[p +
    /// 1]]` (one array, read in position order, rather than a list apart
    /// per position: a bid's raise reads them).
    place_start: Vec<u32>,
    places: Vec<(u32, u32)>,
    price: Vec<f64>,
    owner: Vec<usize>,
    held: Vec<usize>,
    /// Idle objects by (price, index): each once, at its price.
    idle: BTreeSet<(Total, u32)>,
    bids: usize,
    /// Per UAV (by its index in the instance) and line, the index range
    /// `[lo, hi)` of the positions it may take (all, without a
    /// restriction).
    within: Option<&'a [Vec<(u32, u32)>]>,
}

impl Market<'_> {
    fn n(&self) -> usize {
        self.points.len()
    }

    fn set_price(&mut self, object: usize, p: f64) {
        // Prices start at 0 and only rise ([`may_beat`] relies on it).
        debug_assert!(p >= self.price[object]);
        let old = std::mem::replace(&mut self.price[object], p);
        if object < self.n() {
            let (from, to) = (self.place_start[object], self.place_start[object + 1]);
            for &(line, leaf) in &self.places[from as usize..to as usize] {
                let (line, leaf) = (line as usize, leaf as usize);
                let l = &mut self.lines[line];
                let least = l.nodes[1].min[0];
                l.set(leaf, p);
                if l.nodes[1].min[0] != least {
                    self.index.set(line, l.nodes[1].min[0]);
                }
            }
        } else {
            let removed = self.idle.remove(&(Total(old), object as u32));
            debug_assert!(removed, "idle object {object} at its price");
            self.idle.insert((Total(p), object as u32));
        }
    }

    /// The `K` cheapest idle objects by (price, index), fewer if fewer
    /// exist.
    fn cheapest_idle<const K: usize>(&self) -> Vec<(f64, u32)> {
        self.idle
            .iter()
            .take(K)
            .map(|&(Total(p), o)| (p, o))
            .collect()
    }

    /// The `K` cheapest objects (cost + price) for UAV `i`, cheapest first,
    /// exactly: a depth-first walk over every line's tree that skips each
    /// node that cannot beat the `K`-th cheapest found. `idle` holds the
    /// cheapest idle objects by price (any idle object left out costs at
    /// least the last of them); `stack` is scratch. Missing entries are
    /// `(FREE, limit)`: only objects of value below `limit` are sought.
    ///
    /// Among equal values the one met first in the walk comes first. The
    /// walk's order (the lines by their root bounds, the child of lower
    /// bound first) does not depend on `K`, only which nodes are skipped,
    /// so the first entry and the second value are the same for every `K`
    /// (and every `limit` above the second value).
    fn best<const K: usize>(
        &self,
        i: usize,
        idle: &[(f64, u32)],
        stack: &mut Vec<(f64, u32, u32)>,
        limit: f64,
    ) -> [(usize, f64); K] {
        self.best_in(&self.index, i, idle, stack, limit)
    }

    /// [`Market::best`], with the lines looked up in `index`.
    fn best_in<const K: usize>(
        &self,
        index: &LineIndex,
        i: usize,
        idle: &[(f64, u32)],
        stack: &mut Vec<(f64, u32, u32)>,
        limit: f64,
    ) -> [(usize, f64); K] {
        let u = self.starts[i];
        let mut top: [(usize, f64); K] = [(FREE, limit); K];
        let offer = |top: &mut [(usize, f64); K], object: usize, value: f64| {
            // (A merged position may be met again on its other line.)
            if value >= top[K - 1].1 || top.iter().any(|t| t.0 == object) {
                return;
            }
            // After every entry of at most this value: the first met wins.
            let mut at = K - 1;
            while at > 0 && value < top[at - 1].1 {
                top[at] = top[at - 1];
                at -= 1;
            }
            top[at] = (object, value);
        };
        for &(p, o) in idle {
            offer(&mut top, o as usize, p);
        }
        stack.clear();
        // The UAV's (arc, height) in a line's frame.
        let frame = |line: &Line| {
            let (ox, oy) = (u.x - line.start.x, u.y - line.start.y);
            (
                ox * line.dir.0 + oy * line.dir.1,
                (ox * line.dir.1 - oy * line.dir.0).abs(),
            )
        };
        let range = |l: usize| match self.within {
            Some(w) => {
                let w = &w[self.original[i] as usize];
                (w[l].0 as usize, w[l].1 as usize)
            }
            None => (0, self.lines[l].arcs.len()),
        };
        // Depth first, the line and the child of lower estimate first,
        // pruned by lower bounds against the K-th cheapest found so far.
        // (Lines that hold no value below the K-th found so far, after the
        // idle objects, cannot change the answer: the index skips them.)
        index.near(u, top[K - 1].1, |l| {
            let line = &self.lines[l];
            let (s, h) = frame(line);
            let (lo, hi) = range(l);
            if lo < hi {
                stack.push((line.bound(1, s, h).0, l as u32, 1));
            }
        });
        // By estimate, the lowest last; equal ones the highest line last.
        stack.sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        for root in stack.iter_mut() {
            let line = &self.lines[root.1 as usize];
            let (s, h) = frame(line);
            root.0 = line.bound(1, s, h).1;
        }
        while let Some((key, line, node)) = stack.pop() {
            if key >= top[K - 1].1 {
                continue;
            }
            let l = &self.lines[line as usize];
            let node = node as usize;
            let (lo, hi) = range(line as usize);
            let (a, b) = l.span(node);
            if b < lo || a >= hi {
                continue;
            }
            if node >= l.size {
                let range = l.bucket_range(node - l.size);
                let range = range.start.max(lo)..range.end.min(hi);
                // Which positions may be below the limit, without a square
                // root (no branch), then the exact values of those, offered
                // in order.
                let (xs, ys) = (&l.xs[range.clone()], &l.ys[range.clone()]);
                let prices = &l.prices[range.clone()];
                let mut may = may_beat(u, xs, ys, prices, top[K - 1].1);
                while may != 0 {
                    let j = may.trailing_zeros() as usize;
                    may &= may - 1;
                    let value = cost(u, Point::new(xs[j], ys[j])) + prices[j];
                    if value < top[K - 1].1 {
                        offer(&mut top, l.position[range.start + j], value);
                    }
                }
            } else {
                let (s, h) = frame(l);
                let (b0, b1) = (l.bound(2 * node, s, h), l.bound(2 * node + 1, s, h));
                let (near, far) = if b0.0 <= b1.0 {
                    ((b0.1, 2 * node), (b1.1, 2 * node + 1))
                } else {
                    ((b1.1, 2 * node + 1), (b0.1, 2 * node))
                };
                for (b, child) in [far, near] {
                    if b < top[K - 1].1 {
                        stack.push((b, line, child as u32));
                    }
                }
            }
        }
        top
    }

    /// The current value (cost + price) of `object` for UAV `i`, computed
    /// as the walk of [`Market::best`] computes it.
    fn value(&self, i: usize, object: usize) -> f64 {
        if object < self.n() {
            cost(self.starts[i], self.points[object]) + self.price[object]
        } else {
            self.price[object]
        }
    }

    /// UAV `i`'s cheapest object with its value and the second cheapest
    /// value, as [`Market::best`] finds them: from the UAV's [`Recall`] when
    /// that proves the answer, else by a walk that refills it, of the
    /// [`RECALL`] cheapest while the recall pays ([`Recall::on`]), else of
    /// the two cheapest.
    fn bid_for(
        &mut self,
        i: usize,
        recall: &mut Recall,
        stack: &mut Vec<(f64, u32, u32)>,
    ) -> (usize, f64, f64) {
        let values = recall.values(i, |o| self.value(i, o));
        let answer = if recall.on || self.original[i].is_multiple_of(SAMPLE as u32) {
            recall.tries += 1;
            match recall.answer(i, &values) {
                Some(answer) => {
                    recall.hits += 1;
                    answer
                }
                None => self.walk::<RECALL>(i, recall, stack, &values),
            }
        } else {
            self.walk::<2>(i, recall, stack, &values)
        };
        if recall.check {
            // The answer of a plain walk over everything, as before recalls
            // and the line index; at one bid in eight, the idle objects as
            // a scan of every price finds them.
            let idle = self.cheapest_idle::<2>();
            if self.bids.is_multiple_of(8) {
                let mut scan: Vec<(f64, u32)> = Vec::with_capacity(3);
                for o in self.n()..self.price.len() {
                    let entry = (self.price[o], o as u32);
                    let at = scan.iter().position(|&(p, _)| entry.0 < p);
                    scan.insert(at.unwrap_or(scan.len()), entry);
                    scan.truncate(2);
                }
                assert_eq!(idle, scan, "idle objects");
            }
            let every = LineIndex::every(self.lines.len());
            let [(best, w1), (second, w2)] =
                self.best_in::<2>(&every, i, &idle, stack, f64::INFINITY);
            let w2 = if second == FREE { w1 } else { w2 };
            assert_eq!(answer, (best, w1, w2), "UAV {}", self.original[i]);
        }
        answer
    }

    /// A walk for the `K` cheapest objects of UAV `i`, that stores them in its
    /// recall; `values` are the recalled objects' values today, cheapest
    /// first. Returns as [`Market::bid_for`].
    ///
    /// The walk seeks only values below the `K`-th recalled one, `limit`:
    /// real objects of at most `limit` exist, `K` of them. Found two or more,
    /// they are the walk's answer. Found one, the second value is `limit`
    /// (the recalled objects other than it are all of value `limit`). Found
    /// none, the cheapest value ties, and the walk is made again without the
    /// limit, since only the walk's order tells which comes first.
    fn walk<const K: usize>(
        &mut self,
        i: usize,
        recall: &mut Recall,
        stack: &mut Vec<(f64, u32, u32)>,
        values: &[(f64, usize); RECALL],
    ) -> (usize, f64, f64) {
        let idle = self.cheapest_idle::<K>();
        let mut limit = values[K - 1].0;
        let mut top = self.best::<K>(i, &idle, stack, limit);
        if top[0].0 == FREE && limit.is_finite() {
            recall.redone += 1;
            limit = f64::INFINITY;
            top = self.best::<K>(i, &idle, stack, limit);
        }
        // Every object left out of `top` is of value at least its last
        // entry's (`limit` where it is not full), and every idle object
        // left out of `idle` of at least its last price.
        let mut floor = top[K - 1].1;
        if idle.len() == K {
            floor = floor.min(idle[K - 1].0);
        }
        recall.store(i, &top, floor);
        let (best, w1) = top[0];
        let w2 = match top[1] {
            (FREE, _) if limit.is_finite() => {
                recall.at_limit += 1;
                limit
            }
            (FREE, _) => w1, // the only object
            (_, w2) => w2,
        };
        (best, w1, w2)
    }

    /// Bids until every UAV holds an object (Gauss–Seidel, one bid at a
    /// time, last evicted first; Jacobi rounds in parallel were tried and
    /// need several times the bids here).
    fn phase(&mut self, epsilon: f64, recall: &mut Recall) {
        self.owner.iter_mut().for_each(|o| *o = FREE);
        self.held.iter_mut().for_each(|h| *h = FREE);
        let mut free: Vec<usize> = self.first_bids.iter().rev().copied().collect();
        let mut stack = Vec::new();
        while let Some(i) = free.pop() {
            if self.held[i] != FREE {
                continue;
            }
            self.bids += 1;
            let (best, w1, w2) = self.bid_for(i, recall, &mut stack);
            let raise = (w2 - w1).max(0.0) + epsilon;
            self.set_price(best, self.price[best] + raise);
            let evicted = std::mem::replace(&mut self.owner[best], i);
            self.held[i] = best;
            if evicted != FREE {
                self.held[evicted] = FREE;
                free.push(evicted);
            }
        }
    }
}

/// Objects a UAV's walk keeps in its [`Recall`].
const RECALL: usize = 16;
/// One UAV in this many tries its recall in every phase, to tell whether
/// the recall pays.
const SAMPLE: usize = 8;

/// Per UAV, the (at most [`RECALL`]) cheapest objects its last walk found
/// and a floor below which no other object's value was then.
///
/// Prices only rise, so that floor stays below every other object's value
/// for good. When the two cheapest of the recalled objects, at today's
/// prices, are both below the floor and differ, they are the two cheapest of
/// all, and the cheapest is the one the walk would return: no object ties
/// with it. Otherwise the UAV walks again, seeking only values below its
/// recalled ones ([`Market::walk`]).
///
/// A walk for [`RECALL`] objects costs more than one for two, and pays only
/// once prices settle (in the last phases, most bids are answered from the
/// recall; in the first, almost none): walks keep [`RECALL`] objects in a
/// phase after one in which at least a sixth of the tries (all bids, or
/// those of the sampled UAVs) were answered.
struct Recall {
    objects: Vec<[u32; RECALL]>,
    floor: Vec<f64>,
    /// Tries and answers in this phase.
    tries: usize,
    hits: usize,
    /// Whether walks keep [`RECALL`] objects in this phase.
    on: bool,
    /// Checks every answer against a plain walk (for tests).
    check: bool,
    /// Over the auction: bids answered by the recall (summed at each
    /// phase's close), walks made again without the limit, and walks whose
    /// second value was the limit.
    answered: usize,
    redone: usize,
    at_limit: usize,
}

impl Recall {
    fn new(k: usize, check: bool) -> Recall {
        Recall {
            objects: vec![[u32::MAX; RECALL]; k],
            floor: vec![f64::NEG_INFINITY; k],
            tries: 0,
            hits: 0,
            on: false,
            check,
            answered: 0,
            redone: 0,
            at_limit: 0,
        }
    }

    /// The values today (`value`) of UAV `i`'s recalled objects, with the
    /// objects, cheapest first (a stable sort: the walk's order among equal
    /// values); `(∞, FREE)` past the last.
    fn values(&self, i: usize, value: impl Fn(usize) -> f64) -> [(f64, usize); RECALL] {
        let mut values = [(f64::INFINITY, FREE); RECALL];
        for (v, &o) in values.iter_mut().zip(&self.objects[i]) {
            if o == u32::MAX {
                break;
            }
            *v = (value(o as usize), o as usize);
        }
        values.sort_by(|a, b| a.0.total_cmp(&b.0));
        values
    }

    /// The cheapest object, its value and the second cheapest value for UAV
    /// `i`, if its recalled objects' `values` today prove them.
    fn answer(&self, i: usize, values: &[(f64, usize); RECALL]) -> Option<(usize, f64, f64)> {
        let [(w1, best), (w2, _), ..] = *values;
        (w1 < w2 && w2 < self.floor[i]).then_some((best, w1, w2))
    }

    /// Decides whether walks keep [`RECALL`] objects in the next phase and
    /// starts its count.
    fn close_phase(&mut self) {
        self.on = self.hits * 6 >= self.tries;
        self.answered += self.hits;
        (self.tries, self.hits) = (0, 0);
    }

    /// Keeps the objects of a walk's `top` (as many as fit) and its floor.
    fn store<const K: usize>(&mut self, i: usize, top: &[(usize, f64); K], floor: f64) {
        let slots = &mut self.objects[i];
        slots.fill(u32::MAX);
        for (slot, &(o, _)) in slots.iter_mut().zip(top) {
            if o != FREE {
                *slot = o as u32;
            }
        }
        self.floor[i] = floor;
    }
}

/// The result of [`line_auction`].
#[derive(Clone, Debug, PartialEq)]
pub struct AuctionResult {
    /// The assignment (rows = positions, columns = UAVs) with dual prices.
    pub solution: LapSolution,
    /// Total minus the dual objective: an upper bound on total − optimum.
    pub gap: f64,
    /// Bids made.
    pub bids: usize,
}

/// Assigns UAVs to every position of `instance` at least total distance, to a
/// proven relative gap of about [`TARGET_GAP`].
///
/// Returns the matching with its prices and the proven gap. Complexity:
/// `O(bids · q)` where a best-position query `q` is `O(log n)` node visits
/// times the walk's width; the bids number a few per UAV per phase on
/// uniform instances, over `log_SHRINK(1/TARGET_GAP)` phases.
///
/// # Errors
/// [`LapError::TooFewColumns`] with fewer UAVs than positions.
///
/// # Panics
/// On a non-finite coordinate (prices would loop on NaN).
///
/// # Examples
/// ```
/// use cofre::plan::generate::{generate, GenerateParams};
/// use cofre::solvers::{Instance, lap, line_auction::line_auction};
/// let s = generate(&GenerateParams { width: 1000.0, height: 1000.0, sensing_range: 20.0,
///     uavs: None, seed: 3, safety_distance: 3.0, speed: 10.0, ..Default::default() }).unwrap();
/// let (positions, starts) = (s.positions(), s.starts());
/// let field = s.field();
/// let r = line_auction(&Instance { field: &field, starts: &starts, positions: &positions }).unwrap();
/// assert!(r.gap <= 1e-9 * r.solution.total);
/// // The same total as the dense solver, to the proven gap.
/// let targets: Vec<_> = positions.iter().map(|p| p.point).collect();
/// let dense = lap::assign(&targets, &starts, f64::INFINITY).unwrap();
/// assert!((r.solution.total - dense.total).abs() <= 1e-9 * dense.total);
/// ```
pub fn line_auction(instance: &Instance<'_>) -> Result<AuctionResult, LapError> {
    line_auction_within(instance, None)
}

/// [`line_auction`] with each UAV `i` allowed only the positions of index
/// range `within[i][l]` (`[lo, hi)`) on track `l` of [`tracks`] (and idle
/// objects): the least total over those pairs, to the same proven gap.
/// The restricted problem must have a complete assignment (or the auction
/// would raise prices forever).
pub(crate) fn line_auction_within(
    instance: &Instance<'_>,
    within: Option<&[Vec<(u32, u32)>]>,
) -> Result<AuctionResult, LapError> {
    auction(instance, within, false).map(|(result, _)| result)
}

/// [`line_auction_within`], checking every bid's answer against a plain
/// walk when `check` is set; with the counts of bids answered by recalls,
/// walks made again without their limit, and walks whose second value was
/// the limit.
fn auction(
    instance: &Instance<'_>,
    within: Option<&[Vec<(u32, u32)>]>,
    check: bool,
) -> Result<(AuctionResult, [usize; 3]), LapError> {
    auction_in_order(instance, within, check, uav_order(instance.starts))
}

/// [`auction`] with the market's UAVs in the order `original` (instance
/// indices; any order gives the same result, only the memory layout
/// differs).
fn auction_in_order(
    instance: &Instance<'_>,
    within: Option<&[Vec<(u32, u32)>]>,
    check: bool,
    original: Vec<u32>,
) -> Result<(AuctionResult, [usize; 3]), LapError> {
    let (n, k) = (instance.positions.len(), instance.starts.len());
    if k < n {
        return Err(LapError::TooFewColumns {
            rows: n,
            columns: k,
        });
    }
    for p in instance.starts {
        assert!(p.x.is_finite() && p.y.is_finite(), "non-finite start {p:?}");
    }
    let (tracks, leaves) = tracks(instance);
    let lines: Vec<Line> = tracks.into_iter().map(Line::new).collect();
    let index = LineIndex::new(&lines);
    let mut place_start = Vec::with_capacity(n + 1);
    let mut places = Vec::with_capacity(n);
    place_start.push(0u32);
    for at in &leaves {
        places.extend(at.iter().map(|&(l, leaf)| (l as u32, leaf as u32)));
        place_start.push(u32::try_from(places.len()).expect("fewer than 2³² places"));
    }
    let mut first_bids = vec![0; k];
    for (i, &o) in original.iter().enumerate() {
        first_bids[o as usize] = i;
    }
    let mut market = Market {
        starts: original
            .iter()
            .map(|&o| instance.starts[o as usize])
            .collect(),
        original,
        first_bids,
        points: instance.positions.iter().map(|p| p.point).collect(),
        lines,
        index,
        place_start,
        places,
        price: vec![0.0; k],
        owner: vec![FREE; k],
        held: vec![FREE; k],
        idle: (n..k).map(|o| (Total(0.0), o as u32)).collect(),
        bids: 0,
        within,
    };
    // Per UAV of the instance, in its order, a value per UAV of the market.
    let by_instance = |values: Vec<f64>, market: &Market<'_>| {
        let mut out = vec![0.0; k];
        for (i, value) in values.into_iter().enumerate() {
            out[market.original[i] as usize] = value;
        }
        out
    };
    // Scale: the mean distance of a UAV to its nearest position.
    let scale = if k == 0 || n == 0 {
        1.0
    } else {
        // (Over the UAVs that may take some position: with a restriction,
        // the others can only stay idle. Each UAV's nearest in parallel,
        // summed in UAV order.)
        let nearest: Vec<f64> = (0..k)
            .into_par_iter()
            .map_init(Vec::new, |stack, i| {
                market.best::<1>(i, &[], stack, f64::INFINITY)[0].1
            })
            .collect();
        let (sum, count) = by_instance(nearest, &market)
            .into_iter()
            .filter(|m| m.is_finite())
            .fold((0.0, 0usize), |(s, c), m| (s + m, c + 1));
        (sum / count.max(1) as f64).max(1e-9)
    };
    let final_epsilon = TARGET_GAP * scale / 2.0;
    let mut epsilon = scale * 2.0;
    let mut recall = Recall::new(k, check);
    loop {
        market.phase(epsilon, &mut recall);
        recall.close_phase();
        if epsilon <= final_epsilon {
            break;
        }
        epsilon = (epsilon / SHRINK).max(final_epsilon);
    }
    // Duals. Objects: u = −price; UAVs: v = exact least cost + price. Shift
    // so that the cheapest idle object (or, with none, nothing) sits at 0.
    let idle = market.cheapest_idle::<1>();
    let minima: Vec<f64> = (0..k)
        .into_par_iter()
        .map_init(Vec::new, |heap, i| {
            market.best::<1>(i, &idle, heap, f64::INFINITY)[0].1
        })
        .collect();
    let minima = by_instance(minima, &market);
    let floor = market.price[n..]
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let shift = if floor.is_finite() { floor } else { 0.0 };
    let mut column_of_row = vec![FREE; n];
    for (p, c) in column_of_row.iter_mut().enumerate() {
        *c = market.original[market.owner[p]] as usize;
    }
    let u: Vec<f64> = market.price[..n].iter().map(|p| shift - p).collect();
    let v: Vec<f64> = minima.iter().map(|m| m - shift).collect();
    let total: f64 = column_of_row
        .iter()
        .enumerate()
        .map(|(p, &i)| cost(market.points[p], instance.starts[i]))
        .sum();
    // Square dual: Σ minima − Σ prices (idle objects cost 0).
    let dual = minima.iter().sum::<f64>() - market.price.iter().sum::<f64>();
    let result = AuctionResult {
        solution: LapSolution {
            column_of_row,
            u,
            v,
            total,
        },
        gap: (total - dual).max(0.0),
        bids: market.bids,
    };
    Ok((result, [recall.answered, recall.redone, recall.at_limit]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::splitmix;

    /// A line of `count` positions at random arcs, as [`Line::new`] builds it.
    fn line(count: usize, state: &mut u64) -> Line {
        let mut arcs: Vec<f64> = (0..count).map(|_| splitmix(state) * 1000.0).collect();
        arcs.sort_by(f64::total_cmp);
        Line::new(Track {
            start: Point::new(0.0, 0.0),
            dir: (1.0, 0.0),
            points: arcs.iter().map(|&a| Point::new(a, 0.0)).collect(),
            position: (0..count).collect(),
            arcs,
        })
    }

    /// A scenario of `count` squares of side 20 m, 50 m apart, r = 5 m, and
    /// one UAV every 7 m over the box around them.
    fn many_regions(count: usize) -> crate::plan::scenario::Scenario {
        let regions: Vec<String> = (0..count)
            .map(|i| {
                let (x, y) = ((i % 8) as f64 * 50.0, (i / 8) as f64 * 50.0);
                format!(
                    r#"{{"id": "r{i}", "polygon": [[{x}, {y}], [{}, {y}], [{}, {}], [{x}, {}]]}}"#,
                    x + 20.0,
                    x + 20.0,
                    y + 20.0,
                    y + 20.0
                )
            })
            .collect();
        let (w, h) = (400.0, (count.div_ceil(8) as f64) * 50.0);
        let mut uavs = Vec::new();
        for gx in 0..(w / 7.0) as usize {
            for gy in 0..(h / 7.0) as usize {
                let id = uavs.len();
                uavs.push(format!(
                    r#"{{"id": "u{id}", "x": {}, "y": {}}}"#,
                    gx as f64 * 7.0 + 0.5,
                    gy as f64 * 7.0 + 1.5
                ));
            }
        }
        let text = format!(
            r#"{{"regions": [{}], "area": {{"width": {w}, "height": {h}}}, "sensing_range": 5.0, "safety_distance": 3.0, "speed": 10.0, "uavs": [{}]}}"#,
            regions.join(", "),
            uavs.join(", ")
        );
        crate::plan::scenario::Scenario::new(
            crate::plan::scenario::ScenarioFile::from_json(&text).unwrap(),
        )
        .unwrap()
    }

    /// The line index reports every line holding a value below the limit
    /// (checked position by position) and skips most of the others, for
    /// UAVs on positions, inside regions and between them, as prices rise.
    #[test]
    fn line_index_keeps_every_line_that_could_answer() {
        let s = many_regions(40);
        let (positions, starts) = (s.positions(), s.starts());
        let field = s.field();
        let instance = Instance {
            field,
            starts: &starts,
            positions: &positions,
        };
        let (tracks, _) = tracks(&instance);
        let mut lines: Vec<Line> = tracks.into_iter().map(Line::new).collect();
        assert!(lines.len() >= INDEX_MIN, "{} lines", lines.len());
        let mut index = LineIndex::new(&lines);
        let mut state = 5;
        let (mut kept, mut tried) = (0, 0);
        for round in 0..6 {
            for (l, line) in lines.iter_mut().enumerate() {
                for leaf in 0..line.arcs.len() {
                    if splitmix(&mut state) < 0.3 {
                        let p = line.prices[leaf] + splitmix(&mut state) * 4.0 * round as f64;
                        line.set(leaf, p);
                    }
                }
                index.set(l, line.nodes[1].min[0]);
            }
            let uavs = starts
                .iter()
                .copied()
                .chain(positions.iter().map(|p| p.point));
            for u in uavs.step_by(3) {
                let least = |line: &Line| {
                    (0..line.arcs.len())
                        .map(|j| cost(u, Point::new(line.xs[j], line.ys[j])) + line.prices[j])
                        .fold(f64::INFINITY, f64::min)
                };
                let cheapest = lines.iter().map(least).fold(f64::INFINITY, f64::min);
                let limit = cheapest + splitmix(&mut state) * 20.0;
                let mut near = vec![false; lines.len()];
                index.near(u, limit, |l| near[l] = true);
                for (l, line) in lines.iter().enumerate() {
                    assert!(
                        near[l] || least(line) >= limit,
                        "line {l} skipped for {u:?}"
                    );
                }
                kept += near.iter().filter(|&&n| n).count();
                tried += lines.len();
            }
        }
        assert!(kept * 4 < tried, "the index kept {kept} of {tried}");
    }

    /// Every bid's answer, from a recall, from a walk seeking values below
    /// the recalled ones, or from one made again without that limit, is the
    /// plain walk's (the check in [`Market::bid_for`]): with idle objects
    /// (all of price 0 at first: ties), UAVs at one place and mirrored
    /// across a diagonal, and UAVs exactly on positions (whose height from
    /// the line is rounding, where bounds need their slack). Each way of
    /// answering occurs.
    #[test]
    fn recalled_answers_are_the_walks() {
        use crate::plan::generate::{GenerateParams, generate};
        let mut counts = [0; 3];
        for (seed, extra) in [(1, 0), (2, 40), (3, 400)] {
            let s = generate(&GenerateParams {
                width: 1000.0,
                height: 1000.0,
                sensing_range: 5.0,
                seed,
                safety_distance: 2.0,
                speed: 10.0,
                ..Default::default()
            })
            .unwrap();
            let positions = s.positions();
            let mut starts = s.starts();
            let n = starts.len();
            for j in 0..extra {
                let p = starts[j % n];
                starts.push(if j % 2 == 0 { p } else { Point::new(p.y, p.x) });
            }
            for j in (0..n).step_by(5) {
                starts[j] = starts[(j + 1) % n];
            }
            for j in (2..n).step_by(7) {
                starts[j] = positions[(j * 13) % positions.len()].point;
            }
            let field = s.field();
            let instance = Instance {
                field,
                starts: &starts,
                positions: &positions,
            };
            let (checked, seen) = auction(&instance, None, true).unwrap();
            assert_eq!(checked, line_auction(&instance).unwrap(), "seed {seed}");
            // The market's order of UAVs changes nothing: in the instance's
            // order, or reversed, the same result and the same counts.
            let k = starts.len() as u32;
            for order in [(0..k).collect::<Vec<u32>>(), (0..k).rev().collect()] {
                let other = auction_in_order(&instance, None, false, order).unwrap();
                assert_eq!(other, (checked.clone(), seen), "seed {seed}");
            }
            assert!(checked.gap <= 1e-9 * checked.solution.total);
            for (c, s) in counts.iter_mut().zip(seen) {
                *c += s;
            }
        }
        let [answered, redone, at_limit] = counts;
        assert!(answered > 1000 && redone > 0 && at_limit > 0, "{counts:?}");
    }

    /// With many regions, the walks that skip far lines through the index
    /// answer every bid as a walk over every line does (the check in
    /// [`Market::bid_for`]), with idle UAVs, UAVs at one place and UAVs
    /// exactly on positions.
    #[test]
    fn indexed_walks_are_the_walks_over_every_line() {
        let s = many_regions(24);
        let positions = s.positions();
        let mut starts = s.starts();
        let n = starts.len();
        for j in (0..n).step_by(9) {
            starts[j] = starts[(j + 1) % n];
        }
        for j in (4..n).step_by(11) {
            starts[j] = positions[(j * 7) % positions.len()].point;
        }
        let field = s.field();
        let instance = Instance {
            field,
            starts: &starts,
            positions: &positions,
        };
        assert!(tracks(&instance).0.len() >= INDEX_MIN);
        assert!(starts.len() > positions.len());
        let (checked, _) = auction(&instance, None, true).unwrap();
        assert_eq!(checked, line_auction(&instance).unwrap());
        assert!(checked.gap <= 1e-9 * checked.solution.total);
    }

    /// A node's lower bound is below every position's value under it, as
    /// [`Market::best`] computes values, on a diagonal line (whose points
    /// are off the line by rounding) and for UAVs exactly on positions
    /// (whose height is rounding) as well as elsewhere.
    #[test]
    fn bounds_are_below_every_value() {
        let mut state = 11;
        let dir = (0.6, 0.8);
        let start = Point::new(3500.25, -1200.5);
        let count = 700;
        let mut arcs: Vec<f64> = (0..count).map(|_| splitmix(&mut state) * 3000.0).collect();
        arcs.sort_by(f64::total_cmp);
        let points: Vec<Point> = arcs
            .iter()
            .map(|&a| Point::new(start.x + a * dir.0, start.y + a * dir.1))
            .collect();
        let track = Track {
            start,
            dir,
            position: (0..count).collect(),
            points: points.clone(),
            arcs: Vec::new(),
        };
        // Arcs as `tracks` measures them.
        let arcs = points.iter().map(|&p| track.frame(p).0).collect();
        let mut line = Line::new(Track { arcs, ..track });
        for leaf in 0..count {
            line.set(leaf, splitmix(&mut state) * 0.5);
        }
        let mut uavs: Vec<Point> = points.iter().step_by(3).copied().collect();
        uavs.extend((0..200).map(|_| {
            let (a, off) = (
                splitmix(&mut state) * 3000.0,
                splitmix(&mut state) * 40.0 - 20.0,
            );
            Point::new(
                start.x + a * dir.0 - off * dir.1,
                start.y + a * dir.1 + off * dir.0,
            )
        }));
        for u in uavs {
            let (ox, oy) = (u.x - line.start.x, u.y - line.start.y);
            let (s, h) = (
                ox * line.dir.0 + oy * line.dir.1,
                (ox * line.dir.1 - oy * line.dir.0).abs(),
            );
            for node in 1..2 * line.size {
                let (lo, hi) = line.span(node);
                if lo >= count {
                    continue;
                }
                let least = (lo..=hi)
                    .map(|j| cost(u, Point::new(line.xs[j], line.ys[j])) + line.prices[j])
                    .fold(f64::INFINITY, f64::min);
                let (_, lower) = line.bound(node, s, h);
                assert!(lower <= least, "UAV {u:?}, node {node}: {lower} > {least}");
            }
        }
    }

    /// [`may_beat`] keeps every position whose value is below the limit,
    /// at limits just above a value (the next float up), at every scale
    /// from 10⁻¹⁶⁰ m to 10¹⁴⁰ m, with UAVs on positions and prices of 0, and
    /// with an infinite limit; and it drops most of those clearly above.
    #[test]
    fn may_beat_keeps_every_value_below_the_limit() {
        let mut state = 3;
        let (mut dropped, mut above) = (0, 0);
        for round in 0..4000 {
            let scale = 10f64.powi((round % 31) * 10 - 160);
            let count = 1 + round as usize % 64;
            let mut coordinate = || (splitmix(&mut state) - 0.5) * scale;
            let u = Point::new(coordinate(), coordinate());
            let mut xs: Vec<f64> = (0..count).map(|_| coordinate()).collect();
            let mut ys: Vec<f64> = (0..count).map(|_| coordinate()).collect();
            if round % 3 == 0 {
                ys[0] = u.y;
            }
            let mut prices: Vec<f64> = (0..count)
                .map(|j| {
                    if j % 4 == 0 {
                        0.0
                    } else {
                        splitmix(&mut state) * scale
                    }
                })
                .collect();
            if round % 5 == 0 {
                (xs[0], ys[0], prices[0]) = (u.x, u.y, 0.0);
            }
            let values: Vec<f64> = (0..count)
                .map(|j| cost(u, Point::new(xs[j], ys[j])) + prices[j])
                .collect();
            let pick = values[round as usize % count];
            for limit in [
                pick.next_up(),
                pick,
                pick * 1.5 + scale * 1e-3,
                f64::INFINITY,
            ] {
                let may = may_beat(u, &xs, &ys, &prices, limit);
                for (j, &v) in values.iter().enumerate() {
                    let kept = may >> j & 1 == 1;
                    assert!(kept || v >= limit, "round {round}: {v} < {limit} dropped");
                    if v >= limit * (1.0 + 1e-6) {
                        above += 1;
                        dropped += usize::from(!kept);
                    }
                }
                assert_eq!(
                    may.checked_shr(count as u32).unwrap_or(0),
                    0,
                    "bits past the bucket"
                );
            }
        }
        assert!(dropped * 10 > above * 9, "dropped {dropped} of {above}");
    }

    /// The AVX screen gives the portable one's mask, bit for bit (where
    /// the processor has AVX), on every bucket length and on positions at,
    /// just inside and just outside the reach.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn may_beat_with_avx_is_the_portable_mask() {
        if !std::arch::is_x86_feature_detected!("avx") {
            return;
        }
        let mut state = 9;
        for round in 0..3000 {
            let count = 1 + round % 64;
            let u = Point::new(splitmix(&mut state) * 100.0, splitmix(&mut state) * 100.0);
            let xs: Vec<f64> = (0..count).map(|_| splitmix(&mut state) * 100.0).collect();
            let ys: Vec<f64> = (0..count).map(|_| splitmix(&mut state) * 100.0).collect();
            let mut prices: Vec<f64> = (0..count).map(|_| splitmix(&mut state) * 50.0).collect();
            // A reach some positions meet exactly, or miss by one float.
            let j = round % count;
            let reach = Point::new(xs[j], ys[j]).distance_squared(u).sqrt() + prices[j];
            if round % 3 == 1 {
                prices[j] = prices[j].next_up();
            }
            for reach in [reach, reach.next_down(), reach * 0.5, f64::INFINITY] {
                // SAFETY: AVX is present (checked above).
                let avx = unsafe { may_beat_avx(u, &xs, &ys, &prices, reach) };
                let portable = may_beat_portable(u, &xs, &ys, &prices, reach);
                assert_eq!(avx, portable, "round {round}, reach {reach}");
            }
        }
    }

    /// `set` stops early (a raised price that was no bucket minimum; a node
    /// whose minima do not change): after thousands of raises, as an auction
    /// makes them, every node's minima are still those of its prices.
    #[test]
    fn minima_stay_exact_under_raises() {
        let mut state = 7;
        for count in [1, 63, 64, 65, 300, 1000] {
            let mut line = line(count, &mut state);
            for step in 0..4000 {
                let leaf = (splitmix(&mut state) * count as f64) as usize % count;
                // Small raises often (prices ε apart), large ones now and then.
                let raise = if step % 7 == 0 { 50.0 } else { 1e-3 } * splitmix(&mut state);
                line.set(leaf, line.prices[leaf] + raise);
            }
            let fresh = line.minima();
            for (node, want) in fresh.iter().enumerate().skip(1) {
                assert_eq!(&line.nodes[node].min, want, "count {count}, node {node}");
            }
        }
    }
}
