//! The `steiner` layout: a Steiner tree of a region's corners inside it.
//!
//! - **Rectangles** (`w ≥ h`): the Steiner minimal tree in closed form, two
//!   Steiner points at `(h/(2√3), h/2)` and `(w − h/(2√3), h/2)` in the
//!   rectangle's frame, length `w + √3·h`.
//! - **Convex polygons of up to [`EXACT_LIMIT`] corners**: Smith's
//!   enumeration (W. D. Smith, *How to find Steiner minimal trees in
//!   Euclidean d-space*, Algorithmica 1992). Every full Steiner topology
//!   (`n − 2` Steiner points of degree 3; `(2n − 5)!!` of them) is built by
//!   inserting corners one at a time into an edge; each is optimised (the
//!   length is convex in the Steiner points, so the optimum is global) by
//!   iteratively reweighted least squares, and a partial topology whose
//!   optimum already exceeds the best complete tree is pruned (its
//!   completions can only be longer). Degenerate trees — Steiner points on
//!   corners, fewer Steiner points — are limits of full topologies, so the
//!   minimum over full topologies is the Steiner minimal tree. A convex
//!   polygon contains the convex hull of its corners, where every Steiner
//!   minimal tree lies. Tolerance: each optimisation stops when the length
//!   changes by less than `10⁻¹³` relative; pruning keeps a margin of
//!   `10⁻⁷` relative, so a pruned topology is longer than the best by more
//!   than any optimisation error.
//! - **Otherwise** (concave polygons, more corners): a heuristic. Starting
//!   from the minimum spanning tree, wherever two edges meet at a node at
//!   less than 120°, a Steiner point at the Fermat point of the node and
//!   the two far ends replaces them when the three new edges stay inside
//!   the polygon; the largest saving first, until none is left, then every
//!   Steiner point is re-centred (within the polygon). Never longer than the
//!   MST; its ratio to the MST is reported.

use crate::barrier::region::Region;
use crate::geometry::Point;
use crate::union_find::UnionFind;

/// The most corners for which the Steiner tree of a convex polygon is
/// proven minimal by enumeration.
pub const EXACT_LIMIT: usize = 8;

/// A Steiner tree of the corners of `region`, given its minimum spanning
/// tree `mst`, and whether it is proven minimal (see the module docs).
///
/// Returns the tree's edges as point pairs (corners are exact input
/// points; Steiner points are computed).
///
/// # Examples
/// ```
/// use cofre::barrier::{layout::{mst, steiner}, region::Region};
/// let r = Region::new(3.0, 1.0);
/// let (t, exact) = steiner::tree(&r, &mst::tree(&r));
/// let length: f64 = t.iter().map(|(a, b)| a.distance(*b)).sum();
/// assert!(exact && (length - (3.0 + 3f64.sqrt())).abs() < 1e-12);
/// ```
pub fn tree(region: &Region, mst: &[(Point, Point)]) -> (Vec<(Point, Point)>, bool) {
    let polygon = region.polygon();
    let mst_length = length(mst);
    let (candidate, exact) = if let Some(c) = region.rectangle_corners() {
        (rectangle(c), true)
    } else if polygon.is_convex() && polygon.len() <= EXACT_LIMIT {
        (smith(polygon.corners()), true)
    } else {
        (heuristic(region, mst), false)
    };
    let inside = candidate
        .iter()
        .all(|&(a, b)| polygon.contains_segment(a, b));
    if !inside {
        (mst.to_vec(), false)
    } else if length(&candidate) <= mst_length {
        (candidate, exact)
    } else {
        // The MST is a Steiner tree too: nothing shorter was found (for an
        // exact method, only rounding separates the two).
        (mst.to_vec(), exact)
    }
}

fn length(tree: &[(Point, Point)]) -> f64 {
    tree.iter().map(|(a, b)| a.distance(*b)).sum()
}

/// The closed form on a rectangle with corners `[c0, c1, c2, c3]`
/// counter-clockwise.
fn rectangle(c: [Point; 4]) -> Vec<(Point, Point)> {
    let (w, h) = (c[0].distance(c[1]), c[1].distance(c[2]));
    // Label so that the long sides run c0 → c1 and c3 → c2.
    let c = if w >= h { c } else { [c[1], c[2], c[3], c[0]] };
    let (long, short) = (c[0].distance(c[1]), c[1].distance(c[2]));
    let inset = short / (2.0 * 3f64.sqrt()) / long;
    let mid_start = c[0].lerp(c[3], 0.5);
    let mid_end = c[1].lerp(c[2], 0.5);
    let s1 = mid_start.lerp(mid_end, inset);
    let s2 = mid_start.lerp(mid_end, 1.0 - inset);
    vec![(c[0], s1), (c[3], s1), (s1, s2), (s2, c[1]), (s2, c[2])]
}

/// A topology: terminals `0..n`, Steiner points `n..`, edges between them.
#[derive(Clone)]
struct Topology {
    edges: Vec<(usize, usize)>,
    steiner: Vec<Point>,
}

/// Optimises the Steiner points of `t` for `terminals` in place; returns
/// the length.
fn optimise(terminals: &[Point], t: &mut Topology, scale: f64) -> f64 {
    let n = terminals.len();
    let k = t.steiner.len();
    let at = |t: &Topology, i: usize| {
        if i < n {
            terminals[i]
        } else {
            t.steiner[i - n]
        }
    };
    let total = |t: &Topology| -> f64 {
        t.edges
            .iter()
            .map(|&(a, b)| at(t, a).distance(at(t, b)))
            .sum()
    };
    let floor = 1e-15 * scale;
    let mut current = total(t);
    for _ in 0..4000 {
        // Weighted least squares with weights 1/length, solved exactly
        // (k ≤ EXACT_LIMIT − 2 unknown points: dense elimination).
        let mut m = vec![vec![0.0f64; k]; k];
        let mut rhs = vec![(0.0f64, 0.0f64); k];
        for &(a, b) in &t.edges {
            let w = 1.0 / at(t, a).distance(at(t, b)).max(floor);
            for (u, v) in [(a, b), (b, a)] {
                if u >= n {
                    let i = u - n;
                    m[i][i] += w;
                    if v >= n {
                        m[i][v - n] -= w;
                    } else {
                        rhs[i].0 += w * terminals[v].x;
                        rhs[i].1 += w * terminals[v].y;
                    }
                }
            }
        }
        let solved = solve(m, rhs);
        let before = t.steiner.clone();
        t.steiner = solved.iter().map(|&(x, y)| Point::new(x, y)).collect();
        let next = total(t);
        if !next.is_finite() || next > current {
            t.steiner = before;
            break;
        }
        let done = current - next <= 1e-13 * current;
        current = next;
        if done {
            break;
        }
    }
    current
}

/// Gaussian elimination with partial pivoting (the matrix is symmetric and
/// diagonally dominant).
fn solve(mut m: Vec<Vec<f64>>, mut rhs: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let k = m.len();
    for col in 0..k {
        let pivot = (col..k)
            .max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))
            .unwrap_or(col);
        m.swap(col, pivot);
        rhs.swap(col, pivot);
        let p = m[col][col];
        if p == 0.0 {
            continue;
        }
        for row in col + 1..k {
            let f = m[row][col] / p;
            if f != 0.0 {
                let pivot_row = m[col].clone();
                for (cell, &above) in m[row].iter_mut().zip(&pivot_row).skip(col) {
                    *cell -= f * above;
                }
                rhs[row].0 -= f * rhs[col].0;
                rhs[row].1 -= f * rhs[col].1;
            }
        }
    }
    let mut x = vec![(0.0, 0.0); k];
    for row in (0..k).rev() {
        let (mut sx, mut sy) = rhs[row];
        for c in row + 1..k {
            sx -= m[row][c] * x[c].0;
            sy -= m[row][c] * x[c].1;
        }
        let p = m[row][row];
        x[row] = if p != 0.0 {
            (sx / p, sy / p)
        } else {
            (0.0, 0.0)
        };
    }
    x
}

/// Smith's enumeration with pruning (see the module docs); the result with
/// degenerate edges contracted.
fn smith(terminals: &[Point]) -> Vec<(Point, Point)> {
    let n = terminals.len();
    let centroid = {
        let (sx, sy) = terminals
            .iter()
            .fold((0.0, 0.0), |a, p| (a.0 + p.x, a.1 + p.y));
        Point::new(sx / n as f64, sy / n as f64)
    };
    let scale = terminals
        .iter()
        .map(|p| p.distance(centroid))
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let start = Topology {
        edges: vec![(0, n), (1, n), (2, n)],
        steiner: vec![Point::new(
            (terminals[0].x + terminals[1].x + terminals[2].x) / 3.0,
            (terminals[0].y + terminals[1].y + terminals[2].y) / 3.0,
        )],
    };
    if n == 3 {
        let mut t = start;
        optimise(terminals, &mut t, scale);
        return contract(terminals, &t, scale);
    }
    // An upper bound to prune against: the MST over all pairs.
    let mut best_length = complete_mst_length(terminals);
    let mut best: Option<Topology> = None;
    let mut stack: Vec<(Topology, usize)> = vec![(start, 3)];
    while let Some((mut t, next)) = stack.pop() {
        // Terminals from `next` on are not in `t` yet.
        let len = optimise(terminals, &mut t, scale);
        if len > best_length * (1.0 + 1e-7) {
            continue;
        }
        if next == n {
            if len < best_length || best.is_none() {
                best_length = len;
                best = Some(t);
            }
            continue;
        }
        // Insert terminal `next` into each edge.
        let mut children: Vec<(f64, Topology)> = Vec::new();
        for e in 0..t.edges.len() {
            let (u, v) = t.edges[e];
            let s = n + t.steiner.len();
            let mut child = t.clone();
            let pu = point_of(terminals, &t, u);
            let pv = point_of(terminals, &t, v);
            let pt = terminals[next];
            child.steiner.push(Point::new(
                (pu.x + pv.x + pt.x) / 3.0,
                (pu.y + pv.y + pt.y) / 3.0,
            ));
            child.edges[e] = (u, s);
            child.edges.push((s, v));
            child.edges.push((next, s));
            let guess = len + pt.distance(Point::new((pu.x + pv.x) / 2.0, (pu.y + pv.y) / 2.0));
            children.push((guess, child));
        }
        // Most promising last, so it is explored first.
        children.sort_by(|a, b| b.0.total_cmp(&a.0));
        stack.extend(children.into_iter().map(|(_, c)| (c, next + 1)));
    }
    match best {
        Some(t) => contract(terminals, &t, scale),
        None => Vec::new(),
    }
}

fn point_of(terminals: &[Point], t: &Topology, i: usize) -> Point {
    if i < terminals.len() {
        terminals[i]
    } else {
        t.steiner[i - terminals.len()]
    }
}

/// The MST length over all pairs (an upper bound on the Steiner minimal
/// tree).
fn complete_mst_length(p: &[Point]) -> f64 {
    let n = p.len();
    let mut in_tree = vec![false; n];
    let mut best = vec![f64::INFINITY; n];
    best[0] = 0.0;
    let mut total = 0.0;
    for _ in 0..n {
        let u = (0..n)
            .filter(|&i| !in_tree[i])
            .min_by(|&a, &b| best[a].total_cmp(&best[b]))
            .expect("a vertex is left");
        in_tree[u] = true;
        total += best[u];
        for v in 0..n {
            if !in_tree[v] {
                best[v] = best[v].min(p[u].distance(p[v]));
            }
        }
    }
    total
}

/// The topology's edges as point pairs, with edges shorter than
/// `10⁻⁹ · scale` contracted (a Steiner point on a corner becomes the
/// corner; two coinciding Steiner points become one).
fn contract(terminals: &[Point], t: &Topology, scale: f64) -> Vec<(Point, Point)> {
    let n = terminals.len();
    let total = n + t.steiner.len();
    let mut sets: UnionFind = UnionFind::new(total);
    let at = |i: usize| point_of(terminals, t, i);
    for &(a, b) in &t.edges {
        if at(a).distance(at(b)) < 1e-9 * scale {
            // Terminals (the lower indices) win: the merged node sits on
            // the corner.
            sets.union(a, b);
        }
    }
    let mut out = Vec::new();
    for &(a, b) in &t.edges {
        let (ra, rb) = (sets.find(a), sets.find(b));
        if ra != rb {
            out.push((at(ra), at(rb)));
        }
    }
    out
}

/// The Fermat point of three points: the point of least total distance
/// (Weiszfeld's iteration; a vertex when its angle is 120° or more).
fn fermat(a: Point, b: Point, c: Point) -> Point {
    let pts = [a, b, c];
    for (i, &p) in pts.iter().enumerate() {
        let (q, r) = (pts[(i + 1) % 3], pts[(i + 2) % 3]);
        let (u, v) = ((q.x - p.x, q.y - p.y), (r.x - p.x, r.y - p.y));
        let cos = (u.0 * v.0 + u.1 * v.1) / (u.0.hypot(u.1) * v.0.hypot(v.1));
        if cos <= -0.5 {
            return p;
        }
    }
    weiszfeld(
        &pts,
        Point::new((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0),
    )
}

/// The heuristic of the module docs.
fn heuristic(region: &Region, mst: &[(Point, Point)]) -> Vec<(Point, Point)> {
    let polygon = region.polygon();
    let mut nodes: Vec<Point> = Vec::new();
    let mut edges: Vec<(usize, usize)> = mst
        .iter()
        .map(|&(a, b)| (super::node_id(&mut nodes, a), super::node_id(&mut nodes, b)))
        .collect();
    let corners = nodes.len();
    let (lo, hi) = polygon.bounds();
    let scale = lo.distance(hi);
    // Each node's edges, by ascending edge index, and its best insertion:
    // a node's best depends only on it and its neighbours, so after an
    // insertion only the four nodes whose edges changed are looked at again.
    let mut adjacent: Vec<Vec<usize>> = vec![Vec::new(); nodes.len()];
    for (k, &(a, b)) in edges.iter().enumerate() {
        adjacent[a].push(k);
        adjacent[b].push(k);
    }
    let best_at = |v: usize, nodes: &[Point], edges: &[(usize, usize)], adjacent: &[Vec<usize>]| {
        let around: Vec<(usize, usize)> = adjacent[v]
            .iter()
            .map(|&k| {
                (
                    k,
                    if edges[k].0 == v {
                        edges[k].1
                    } else {
                        edges[k].0
                    },
                )
            })
            .collect();
        let mut best: Option<(f64, usize, usize, Point)> = None;
        for i in 0..around.len() {
            for j in i + 1..around.len() {
                let (ea, a) = around[i];
                let (eb, b) = around[j];
                let (p, q, r) = (nodes[v], nodes[a], nodes[b]);
                let s = fermat(p, q, r);
                let gain =
                    p.distance(q) + p.distance(r) - (s.distance(p) + s.distance(q) + s.distance(r));
                if gain > 1e-9 * scale
                    && best.is_none_or(|b| gain > b.0)
                    && [p, q, r].iter().all(|&t| polygon.contains_segment(s, t))
                {
                    best = Some((gain, ea, eb, s));
                }
            }
        }
        best
    };
    let mut cached: Vec<Option<(f64, usize, usize, Point)>> = (0..nodes.len())
        .map(|v| best_at(v, &nodes, &edges, &adjacent))
        .collect();
    for _ in 0..4 * corners + 16 {
        // The largest gain; ties to the lowest node (as a full scan in node
        // order would choose).
        let mut best: Option<(f64, usize, usize, usize, Point)> = None;
        for (v, c) in cached.iter().enumerate() {
            if let Some((gain, ea, eb, s)) = *c
                && best.is_none_or(|b| gain > b.0)
            {
                best = Some((gain, ea, eb, v, s));
            }
        }
        let Some((_, ea, eb, v, s)) = best else {
            break;
        };
        let (far_a, far_b) = (
            if edges[ea].0 == v {
                edges[ea].1
            } else {
                edges[ea].0
            },
            if edges[eb].0 == v {
                edges[eb].1
            } else {
                edges[eb].0
            },
        );
        nodes.push(s);
        let k = nodes.len() - 1;
        edges[ea] = (k, far_a);
        edges[eb] = (k, far_b);
        edges.push((k, v));
        let new_edge = edges.len() - 1;
        adjacent[v].retain(|&e| e != ea && e != eb);
        adjacent[v].push(new_edge);
        adjacent.push(vec![ea, eb, new_edge]);
        for u in [far_a, far_b, v, k] {
            adjacent[u].sort_unstable();
        }
        cached.push(None);
        for u in [v, far_a, far_b, k] {
            cached[u] = best_at(u, &nodes, &edges, &adjacent);
        }
    }
    recentre(polygon, &mut nodes, &edges, corners, scale);
    contract_short(polygon, &mut nodes, &mut edges, corners, scale);
    recentre(polygon, &mut nodes, &edges, corners, scale);
    edges
        .iter()
        .filter(|&&(a, b)| nodes[a] != nodes[b])
        .map(|&(a, b)| (nodes[a], nodes[b]))
        .collect()
}

/// The neighbours of node `s`.
fn neighbours(edges: &[(usize, usize)], s: usize) -> Vec<usize> {
    edges
        .iter()
        .filter_map(|&(a, b)| match (a == s, b == s) {
            (true, _) => Some(b),
            (_, true) => Some(a),
            _ => None,
        })
        .collect()
}

/// The point of least total distance to `points` (Weiszfeld's iteration).
fn weiszfeld(points: &[Point], start: Point) -> Point {
    let mut x = start;
    for _ in 0..500 {
        let (mut sx, mut sy, mut sw) = (0.0, 0.0, 0.0);
        for p in points {
            let w = 1.0 / p.distance(x).max(1e-300);
            sx += w * p.x;
            sy += w * p.y;
            sw += w;
        }
        let next = Point::new(sx / sw, sy / sw);
        if next == x {
            break;
        }
        x = next;
    }
    x
}

/// Moves each Steiner point to the point of least distance to its
/// neighbours, when its edges stay inside and the tree gets shorter.
fn recentre(
    polygon: &crate::geometry::polygon::Polygon,
    nodes: &mut [Point],
    edges: &[(usize, usize)],
    corners: usize,
    scale: f64,
) {
    for _ in 0..50 {
        let mut moved = false;
        for s in corners..nodes.len() {
            let near: Vec<Point> = neighbours(edges, s).iter().map(|&j| nodes[j]).collect();
            if near.len() < 3 {
                continue;
            }
            let to = weiszfeld(&near, nodes[s]);
            let before: f64 = near.iter().map(|p| p.distance(nodes[s])).sum();
            let after: f64 = near.iter().map(|p| p.distance(to)).sum();
            if after < before - 1e-12 * scale
                && near.iter().all(|&p| polygon.contains_segment(to, p))
            {
                nodes[s] = to;
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
}

/// Contracts edges shorter than 2% of the region's size that end at a
/// Steiner point (insertions around one node leave chains of them, each a
/// junction where positions crowd): the Steiner point merges into a corner
/// at the other end, or two Steiner points merge at the point of least
/// distance to their neighbours — when every edge of the merged node stays
/// inside. Steiner points left with two edges are dropped for the straight
/// edge when it stays inside.
fn contract_short(
    polygon: &crate::geometry::polygon::Polygon,
    nodes: &mut [Point],
    edges: &mut Vec<(usize, usize)>,
    corners: usize,
    scale: f64,
) {
    let short = 0.02 * scale;
    let mut refused: std::collections::HashSet<(usize, usize)> = std::collections::HashSet::new();
    loop {
        let candidate = edges
            .iter()
            .copied()
            .filter(|&(a, b)| (a >= corners || b >= corners) && !refused.contains(&(a, b)))
            .filter(|&(a, b)| nodes[a].distance(nodes[b]) < short)
            .min_by(|&(a, b), &(c, d)| {
                nodes[a]
                    .distance(nodes[b])
                    .total_cmp(&nodes[c].distance(nodes[d]))
            });
        let Some((a, b)) = candidate else { break };
        // Keep the corner if there is one; else the merged Steiner point.
        let (keep, gone) = if b < corners { (b, a) } else { (a, b) };
        let mut around: Vec<usize> = neighbours(edges, keep)
            .into_iter()
            .chain(neighbours(edges, gone))
            .filter(|&j| j != keep && j != gone)
            .collect();
        around.sort_unstable();
        around.dedup();
        let at = if keep < corners {
            nodes[keep]
        } else {
            let near: Vec<Point> = around.iter().map(|&j| nodes[j]).collect();
            weiszfeld(&near, nodes[keep].lerp(nodes[gone], 0.5))
        };
        if !around
            .iter()
            .all(|&j| polygon.contains_segment(at, nodes[j]))
        {
            refused.insert((a, b));
            continue;
        }
        nodes[keep] = at;
        edges.retain(|&e| e != (a, b) && e != (b, a));
        for e in edges.iter_mut() {
            if e.0 == gone {
                e.0 = keep;
            }
            if e.1 == gone {
                e.1 = keep;
            }
        }
        edges.sort_unstable_by_key(|&(x, y)| (x.min(y), x.max(y)));
        edges.dedup_by_key(|&mut (x, y)| (x.min(y), x.max(y)));
    }
    // Steiner points with two edges: one straight edge when it fits.
    loop {
        let two = (corners..nodes.len()).find(|&s| {
            let n = neighbours(edges, s);
            n.len() == 2 && polygon.contains_segment(nodes[n[0]], nodes[n[1]])
        });
        let Some(s) = two else { break };
        let n = neighbours(edges, s);
        edges.retain(|&(x, y)| x != s && y != s);
        edges.push((n[0], n[1]));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::barrier::layout::mst;
    use crate::test_rng::splitmix;

    fn region(points: Vec<Point>) -> Region {
        Region::from_corners("r", points).unwrap()
    }

    /// A random convex polygon with `n` corners (sorted angles on an ellipse
    /// with noise in the radius kept convex by taking the hull order).
    fn convex(n: usize, state: &mut u64) -> Vec<Point> {
        let mut angles: Vec<f64> = (0..n)
            .map(|_| splitmix(state) * std::f64::consts::TAU)
            .collect();
        angles.sort_by(f64::total_cmp);
        angles
            .iter()
            .map(|a| Point::new(100.0 * a.cos(), 60.0 * a.sin()))
            .collect()
    }

    /// Nelder–Mead over every Steiner point of one full topology: a
    /// different optimiser from the one under test.
    /// Nelder–Mead, restarted from its best point with shrinking steps (a
    /// single run stalls near degenerate optima).
    fn minimise(f: &dyn Fn(&[f64]) -> f64, start: Vec<f64>, step: f64) -> f64 {
        let mut best = (f(&start), start);
        let mut step = step;
        for _ in 0..12 {
            let (value, point) = nelder_mead(f, best.1.clone(), step);
            if value < best.0 {
                best = (value, point);
            }
            step *= 0.5;
        }
        best.0
    }

    fn nelder_mead(f: &dyn Fn(&[f64]) -> f64, start: Vec<f64>, step: f64) -> (f64, Vec<f64>) {
        let d = start.len();
        let mut simplex: Vec<Vec<f64>> = vec![start.clone()];
        for i in 0..d {
            let mut p = start.clone();
            p[i] += step;
            simplex.push(p);
        }
        let mut values: Vec<f64> = simplex.iter().map(|p| f(p)).collect();
        for _ in 0..20_000 {
            let mut order: Vec<usize> = (0..=d).collect();
            order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
            simplex = order.iter().map(|&i| simplex[i].clone()).collect();
            values = order.iter().map(|&i| values[i]).collect();
            if values[d] - values[0] < 1e-12 * values[0].abs().max(1.0) {
                break;
            }
            let centre: Vec<f64> = (0..d)
                .map(|j| simplex[..d].iter().map(|p| p[j]).sum::<f64>() / d as f64)
                .collect();
            let along = |t: f64| -> Vec<f64> {
                (0..d)
                    .map(|j| centre[j] + t * (simplex[d][j] - centre[j]))
                    .collect()
            };
            let reflected = along(-1.0);
            let fr = f(&reflected);
            if fr < values[0] {
                let expanded = along(-2.0);
                let fe = f(&expanded);
                if fe < fr {
                    simplex[d] = expanded;
                    values[d] = fe;
                } else {
                    simplex[d] = reflected;
                    values[d] = fr;
                }
            } else if fr < values[d - 1] {
                simplex[d] = reflected;
                values[d] = fr;
            } else {
                let contracted = along(0.5);
                let fc = f(&contracted);
                if fc < values[d] {
                    simplex[d] = contracted;
                    values[d] = fc;
                } else {
                    for i in 1..=d {
                        simplex[i] = (0..d)
                            .map(|j| simplex[0][j] + 0.5 * (simplex[i][j] - simplex[0][j]))
                            .collect();
                        values[i] = f(&simplex[i]);
                    }
                }
            }
        }
        let best = (0..=d)
            .min_by(|&a, &b| values[a].total_cmp(&values[b]))
            .expect("a vertex");
        (values[best], simplex[best].clone())
    }

    /// Every full topology of `n` terminals, by insertion (no pruning).
    fn all_topologies(n: usize) -> Vec<Vec<(usize, usize)>> {
        let mut level = vec![vec![(0, n), (1, n), (2, n)]];
        for next in 3..n {
            let mut grown = Vec::new();
            for t in &level {
                for e in 0..t.len() {
                    let s = n + next - 2;
                    let (u, v) = t[e];
                    let mut c = t.clone();
                    c[e] = (u, s);
                    c.push((s, v));
                    c.push((next, s));
                    grown.push(c);
                }
            }
            level = grown;
        }
        level
    }

    /// Brute force: every full topology, each optimised by Nelder–Mead from
    /// several starts. The enumeration under test must match it.
    #[test]
    fn smith_equals_brute_force_on_small_convex_polygons() {
        let mut state = 11;
        for n in [4, 5] {
            for _ in 0..4 {
                let t = convex(n, &mut state);
                let got = length(&smith(&t));
                let mut brute = f64::INFINITY;
                for topo in all_topologies(n) {
                    let k = n - 2;
                    let f = |x: &[f64]| -> f64 {
                        let at = |i: usize| {
                            if i < n {
                                t[i]
                            } else {
                                Point::new(x[2 * (i - n)], x[2 * (i - n) + 1])
                            }
                        };
                        topo.iter().map(|&(a, b)| at(a).distance(at(b))).sum()
                    };
                    for seed in 0..3 {
                        let start: Vec<f64> = (0..2 * k)
                            .map(|j| {
                                let p = t[(j / 2 + seed) % n];
                                if j % 2 == 0 { p.x * 0.3 } else { p.y * 0.3 }
                            })
                            .collect();
                        brute = brute.min(minimise(&f, start, 20.0));
                    }
                }
                assert!(
                    (got - brute).abs() <= 1e-6 * brute,
                    "n = {n}: enumeration {got}, brute force {brute}"
                );
            }
        }
    }

    #[test]
    fn triangles_meet_at_the_fermat_point() {
        // Equilateral: the centre, three 120° edges.
        let t = [
            Point::new(0.0, 0.0),
            Point::new(2.0, 0.0),
            Point::new(1.0, 3f64.sqrt()),
        ];
        let tree = smith(&t);
        assert_eq!(tree.len(), 3);
        assert!((length(&tree) - 2.0 * 3f64.sqrt()).abs() < 1e-9);
        // An obtuse corner of 150°: the tree is its two sides.
        let t = [
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Point::new(5.0 + 5.0 * 3f64.sqrt(), 5.0),
        ];
        let tree = smith(&t);
        assert_eq!(tree.len(), 2, "{tree:?}");
    }

    #[test]
    fn steiner_points_have_three_edges_at_120_degrees() {
        let mut state = 5;
        for n in [6, 7, 8] {
            let t = convex(n, &mut state);
            let tree = smith(&t);
            let steiner: Vec<Point> = tree
                .iter()
                .flat_map(|&(a, b)| [a, b])
                .filter(|p| !t.contains(p))
                .collect();
            for s in &steiner {
                let dirs: Vec<(f64, f64)> = tree
                    .iter()
                    .filter_map(|&(a, b)| {
                        if a == *s {
                            Some(b)
                        } else if b == *s {
                            Some(a)
                        } else {
                            None
                        }
                    })
                    .map(|q| {
                        let d = s.distance(q);
                        ((q.x - s.x) / d, (q.y - s.y) / d)
                    })
                    .collect();
                assert_eq!(dirs.len(), 3, "n = {n}");
                for i in 0..3 {
                    let (u, v) = (dirs[i], dirs[(i + 1) % 3]);
                    let cos = u.0 * v.0 + u.1 * v.1;
                    assert!((cos + 0.5).abs() < 1e-4, "n = {n}: cos {cos}");
                }
            }
            let r = region(t.clone());
            assert!(length(&tree) <= length(&mst::tree(&r)) + 1e-9);
        }
    }

    #[test]
    fn concave_polygons_get_a_tree_inside_no_longer_than_the_mst() {
        // An L-shape: the notch forbids the straight corner-to-corner line.
        let l = region(vec![
            Point::new(0.0, 0.0),
            Point::new(300.0, 0.0),
            Point::new(300.0, 100.0),
            Point::new(100.0, 100.0),
            Point::new(100.0, 300.0),
            Point::new(0.0, 300.0),
        ]);
        let mst = mst::tree(&l);
        let (tree, exact) = tree(&l, &mst);
        assert!(!exact);
        assert!(length(&tree) < length(&mst));
        for (a, b) in &tree {
            assert!(l.polygon().contains_segment(*a, *b));
        }
    }
}
