//! The witness: a path that gets through, found by a breadth-first search
//! on a grid over the free space (see the parent module's docs).

use super::decision::Analysis;
use super::{Side, Witness};
use crate::barrier::region::Region;
use crate::geometry::point_grid::PointGrid;
use crate::geometry::segment_grid::SegmentGrid;
use crate::geometry::{Point, Segment, segment_relation};
use std::collections::{HashMap, HashSet, VecDeque};

/// Disk centres bucketed for clearance queries.
pub(crate) struct DiskIndex<'a> {
    disks: &'a [Point],
    radii: &'a [f64],
    /// The largest radius.
    r: f64,
    grid: PointGrid,
}

impl<'a> DiskIndex<'a> {
    /// An index of disks of radii `radii` (one per disk) with cells of
    /// side `cell`.
    pub(crate) fn new(disks: &'a [Point], radii: &'a [f64], cell: f64) -> Self {
        DiskIndex {
            disks,
            radii,
            r: radii.iter().copied().fold(0.0, f64::max),
            grid: PointGrid::from_points(disks, cell),
        }
    }

    /// The least of (distance to the segment − radius) over nearby disks;
    /// `+∞` when none is within reach.
    pub(crate) fn clearance(&self, a: Point, b: Point) -> f64 {
        self.grid
            .near_segment(a, b, self.r)
            .map(|i| crate::geometry::Segment::new(a, b).distance_to(self.disks[i]) - self.radii[i])
            .fold(f64::INFINITY, f64::min)
    }

    fn clear(&self, a: Point, b: Point) -> bool {
        self.clearance(a, b) > 1e-12 * self.r
    }
}

/// The region's boundary, for fast "does this short segment stay inside"
/// tests of grid steps.
struct Boundary {
    convex: bool,
    sides: SegmentGrid,
}

impl Boundary {
    fn new(region: &Region) -> Boundary {
        let (lo, hi) = region.bounds();
        let mut sides = SegmentGrid::new(lo.x, lo.y, hi.x, hi.y, region.side_count());
        for k in 0..region.side_count() {
            sides.insert(region.side(k));
        }
        Boundary {
            convex: region.polygon().is_convex(),
            sides,
        }
    }

    /// True when a grid step between two inside points stays in the closed
    /// region: at once when it meets no side, else by the exact test (a
    /// step along a side, or from a grid node on the boundary, is a step
    /// like any other).
    fn step_inside(&mut self, region: &Region, a: Point, b: Point) -> bool {
        if self.convex {
            return true;
        }
        let s = Segment::new(a, b);
        !self
            .sides
            .any_candidate(&s, |_, t| segment_relation(&s, t).intersects())
            || region.polygon().contains_segment(a, b)
    }
}

/// A path of the free-space group `group` from side `a` to side `b`, when
/// the search finds one (refining the grid up to 1024 cells a side).
pub(super) fn find(
    region: &Region,
    analysis: &Analysis,
    group: usize,
    a: usize,
    b: usize,
) -> Option<Witness> {
    // The group's free stretches on the two sides, as points along them.
    let mut spans: Vec<(usize, Point, Point)> = Vec::new();
    let n = region.side_count();
    for (s, ed) in analysis.spans(group) {
        let at = |t: f64| {
            if ed.length > 0.0 {
                ed.a.lerp(ed.b, t / ed.length)
            } else {
                ed.a
            }
        };
        if let Some(side) = ed.side
            && (side == a || side == b)
        {
            spans.push((side, at(s.from), at(s.to)));
        }
        // A free corner lies on both its sides.
        for (free, corner) in [(s.start_free, ed.corners[0]), (s.end_free, ed.corners[1])] {
            if free {
                let p = region.corners()[corner];
                for side in [(corner + n - 1) % n, corner] {
                    if side == a || side == b {
                        spans.push((side, p, p));
                    }
                }
            }
        }
    }
    let (lo, hi) = region.bounds();
    let longest = (hi.x - lo.x).max(hi.y - lo.y);
    // Start where a cell is at most r/2 (coarser grids cannot pass between
    // disks), then refine, up to 1024 cells a side.
    let r = analysis.r_min;
    let first = (longest / (r / 2.0)).ceil().clamp(64.0, 1024.0) as usize;
    let resolutions = [first, (first * 4).min(1024), 1024];
    let mut boundary = Boundary::new(region);
    for (k, &cells) in resolutions.iter().enumerate() {
        if k > 0 && cells == resolutions[k - 1] {
            continue;
        }
        let step = longest / cells as f64;
        let index = DiskIndex::new(
            &analysis.disks,
            &analysis.radii,
            (2.0 * analysis.r_max).max(step),
        );
        let found = grid_search(region, &mut boundary, &index, &spans, a, b, step, true)
            .or_else(|| grid_search(region, &mut boundary, &index, &spans, a, b, step, false));
        if let Some(path) = found {
            let path = shortcut(region, &index, path);
            let clearance = path
                .windows(2)
                .map(|w| index.clearance(w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            return Some(Witness {
                from: Side::of(region, a),
                to: Side::of(region, b),
                path: path.iter().map(|p| [p.x, p.y]).collect(),
                clearance,
            });
        }
    }
    None
}

#[allow(clippy::too_many_arguments)]
fn grid_search(
    region: &Region,
    boundary: &mut Boundary,
    index: &DiskIndex,
    spans: &[(usize, Point, Point)],
    a: usize,
    b: usize,
    step: f64,
    midpoints_only: bool,
) -> Option<Vec<Point>> {
    let (lo, hi) = region.bounds();
    let (w, h) = (hi.x - lo.x, hi.y - lo.y);
    let nx = (w / step).ceil().max(1.0) as usize;
    let ny = (h / step).ceil().max(1.0) as usize;
    let (hx, hy) = (w / nx as f64, h / ny as f64);
    let grid_nodes = (nx + 1) * (ny + 1);
    let mut nodes: Vec<Point> = (0..grid_nodes)
        .map(|k| {
            let (i, j) = (k % (nx + 1), k / (nx + 1));
            // Exact bounds for the last row and column.
            let x = if i == nx { hi.x } else { lo.x + i as f64 * hx };
            let y = if j == ny { hi.y } else { lo.y + j as f64 * hy };
            Point::new(x, y)
        })
        .collect();
    let rectangle = region.is_rectangle() && region.extent().is_some();
    let inside: Vec<bool> = if rectangle {
        vec![true; grid_nodes]
    } else {
        nodes.iter().map(|&p| region.contains(p)).collect()
    };
    let mut extra: HashMap<usize, Vec<usize>> = HashMap::new();
    let link = |extra: &mut HashMap<usize, Vec<usize>>, u: usize, v: usize| {
        extra.entry(u).or_default().push(v);
        extra.entry(v).or_default().push(u);
    };
    let cell_of = |p: Point| {
        let i = (((p.x - lo.x) / hx).floor().max(0.0) as usize).min(nx - 1);
        let j = (((p.y - lo.y) / hy).floor().max(0.0) as usize).min(ny - 1);
        [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)].map(|(i, j)| j * (nx + 1) + i)
    };
    // Points of the free stretches, and gates between nearly touching disks.
    let mut sources = Vec::new();
    let mut targets = Vec::new();
    let mut gates: Vec<[usize; 2]> = Vec::new();
    let mut extras: Vec<(Point, Option<usize>)> = Vec::new();
    for &(side, p, q) in spans {
        extras.push((Point::new((p.x + q.x) / 2.0, (p.y + q.y) / 2.0), Some(side)));
        if !midpoints_only && !rectangle {
            let length = p.distance(q);
            let count = ((length / step) as usize).min(4096);
            for k in 1..count {
                extras.push((p.lerp(q, k as f64 / count as f64), Some(side)));
            }
        }
    }
    for (i, &p) in index.disks.iter().enumerate() {
        let ri = index.radii[i];
        let mut near: Vec<usize> = index
            .grid
            .near(p, ri + index.r + step)
            .filter(|&j| j > i)
            .collect();
        near.sort_unstable();
        for j in near {
            let q = index.disks[j];
            let (d, rj) = (p.distance(q), index.radii[j]);
            // Gaps narrower than a cell, which the grid may not pass.
            if d > ri + rj && d < ri + rj + step {
                // The gap's middle: the midpoint for equal radii.
                let m = if ri == rj {
                    Point::new((p.x + q.x) / 2.0, (p.y + q.y) / 2.0)
                } else {
                    p.lerp(q, (ri + (d - ri - rj) / 2.0) / d)
                };
                let nrm = Point::new(-(q.y - p.y) / d, (q.x - p.x) / d);
                let first = extras.len();
                for t in [-2.0 * step, 0.0, 2.0 * step] {
                    let g = Point::new(m.x + t * nrm.x, m.y + t * nrm.y);
                    if region.contains(g) {
                        extras.push((g, None));
                    }
                }
                gates.push([first, extras.len()]);
            }
        }
    }
    for (p, side) in extras {
        let k = nodes.len();
        nodes.push(p);
        for g in cell_of(p) {
            if inside[g]
                && index.clear(p, nodes[g])
                && region.polygon().contains_segment(p, nodes[g])
            {
                link(&mut extra, k, g);
            }
        }
        if side == Some(a) {
            sources.push(k);
        }
        if side == Some(b) {
            targets.push(k);
        }
    }
    // The points of one gate see each other along its bisector.
    for [first, end] in gates {
        for k in grid_nodes + first..grid_nodes + end {
            for l in k + 1..grid_nodes + end {
                if index.clear(nodes[k], nodes[l])
                    && region.polygon().contains_segment(nodes[k], nodes[l])
                {
                    link(&mut extra, k, l);
                }
            }
        }
    }
    // On a rectangle, grid nodes on the two sides inside the free stretches.
    if rectangle && !midpoints_only {
        for (k, &p) in nodes.iter().enumerate().take(grid_nodes) {
            for &(side, s, e) in spans {
                // Axis-parallel sides: on the side's line, strictly inside
                // the free stretch.
                let within = |u: f64, v: f64, t: f64| u.min(v) < t && t < u.max(v);
                let on = if s.x == e.x {
                    p.x == s.x && within(s.y, e.y, p.y)
                } else {
                    s.y == e.y && p.y == s.y && within(s.x, e.x, p.x)
                };
                if on && index.clear(p, p) {
                    if side == a {
                        sources.push(k);
                    }
                    if side == b {
                        targets.push(k);
                    }
                }
            }
        }
    }
    let is_target: HashSet<usize> = targets.iter().copied().collect();
    let mut parent = vec![usize::MAX; nodes.len()];
    let mut room_at = vec![f64::NAN; nodes.len()];
    let mut queue = VecDeque::new();
    for &s in &sources {
        if parent[s] == usize::MAX && index.clear(nodes[s], nodes[s]) {
            parent[s] = s;
            queue.push_back(s);
        }
    }
    while let Some(u) = queue.pop_front() {
        if is_target.contains(&u) {
            let mut path = vec![nodes[u]];
            let mut v = u;
            while parent[v] != v {
                v = parent[v];
                path.push(nodes[v]);
            }
            path.reverse();
            return Some(path);
        }
        let mut next: Vec<(usize, bool)> = extra
            .get(&u)
            .map(|v| v.iter().map(|&x| (x, true)).collect())
            .unwrap_or_default();
        if u < grid_nodes {
            let (i, j) = ((u % (nx + 1)) as i64, (u / (nx + 1)) as i64);
            for (di, dj) in [
                (1, 0),
                (-1, 0),
                (0, 1),
                (0, -1),
                (1, 1),
                (1, -1),
                (-1, 1),
                (-1, -1),
            ] {
                let (ni, nj) = (i + di, j + dj);
                if ni >= 0 && nj >= 0 && ni <= nx as i64 && nj <= ny as i64 {
                    let v = nj as usize * (nx + 1) + ni as usize;
                    if inside[v] {
                        next.push((v, false));
                    }
                }
            }
        }
        for (v, checked) in next {
            if parent[v] != usize::MAX {
                continue;
            }
            if !checked && !boundary.step_inside(region, nodes[u], nodes[v]) {
                continue;
            }
            // A segment shorter than an end's clearance lies in that end's
            // free ball; only the others need the full check.
            let length = nodes[u].distance(nodes[v]);
            let mut room = |k: usize| {
                if room_at[k].is_nan() {
                    room_at[k] = index.clearance(nodes[k], nodes[k]);
                }
                room_at[k]
            };
            let clear = if room(u) > length || room(v) > length {
                true
            } else {
                room(v) > 0.0 && index.clear(nodes[u], nodes[v])
            };
            if clear {
                parent[v] = u;
                queue.push_back(v);
            }
        }
    }
    None
}

/// Drops corners of the path while the shortcut stays clear and inside.
fn shortcut(region: &Region, index: &DiskIndex, path: Vec<Point>) -> Vec<Point> {
    let mut out = vec![path[0]];
    let mut i = 0;
    while i + 1 < path.len() {
        let mut j = path.len() - 1;
        while j > i + 1
            && !(index.clear(path[i], path[j])
                && region.polygon().contains_segment(path[i], path[j]))
        {
            j -= 1;
        }
        out.push(path[j]);
        i = j;
    }
    out
}
