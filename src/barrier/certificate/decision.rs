//! The decision: the boundary word of each convex piece, its free-arc
//! groups, and the groups glued across the pieces' shared diagonals.

use super::{CertificateError, Side};
use crate::barrier::disks::Radii;
use crate::barrier::region::Region;
use crate::geometry::Point;
use crate::geometry::exact::{Exact, RootNumber, compare_distance, compare_distance_sum};
use crate::geometry::point_grid::PointGrid;
use crate::union_find::UnionFind;
use std::cmp::Ordering;
use std::collections::HashMap;

/// One edge of a convex piece: a side of the region or a diagonal.
#[derive(Clone, Debug)]
pub(super) struct PieceEdge {
    pub a: Point,
    pub b: Point,
    /// The region's side this edge is, if it is one.
    pub side: Option<usize>,
    /// The region's corners at its ends.
    pub corners: [usize; 2],
    pub length: f64,
}

/// A free stretch of one piece edge (arc lengths from `a`, approximate),
/// and whether it holds the edge's ends (then those corners are free).
#[derive(Clone, Copy, Debug)]
pub(super) struct Span {
    pub edge: usize,
    pub from: f64,
    pub to: f64,
    pub start_free: bool,
    pub end_free: bool,
    /// Its rank among the edge's free stretches, in walking order.
    pub rank: usize,
}

/// A contact of one disk with one piece edge: the covered stretch
/// `[lo, hi]` in units of `u = s·|b − a|²` for the point `a + s(b − a)`.
struct Contact {
    disk: usize,
    lo: RootNumber,
    hi: RootNumber,
    lo_approx: f64,
    hi_approx: f64,
}

#[derive(Clone, Debug)]
enum Item {
    /// A covered stretch; the disk is any disk of its component.
    Run(usize),
    /// An uncovered stretch.
    Free(Vec<Span>),
}

/// One convex piece's boundary word.
struct Word {
    /// Global disk index of each local disk.
    disks: Vec<usize>,
    edges: Vec<PieceEdge>,
    items: Vec<Item>,
    /// Free items grouped by free component of the piece.
    groups: Vec<Vec<usize>>,
    /// Per edge, the item of each free stretch, by rank.
    stretches: Vec<Vec<usize>>,
    /// Components of the covered set touching this piece's boundary.
    components: usize,
    /// Local disk pairs joined inside the piece.
    overlaps: Vec<(usize, usize)>,
    /// Local disks touching a side of the region.
    on_sides: Vec<bool>,
}

/// The whole region: its pieces' words and the glued groups.
pub(super) struct Analysis {
    /// Centres of the distinct disks that meet the region.
    pub disks: Vec<Point>,
    /// Their radii.
    pub radii: Vec<f64>,
    /// The largest radius (the one radius when all are equal).
    pub r_max: f64,
    /// The least radius (likewise).
    pub r_min: f64,
    /// Per input centre, its disk (`None` when it misses the region).
    pub index: Vec<Option<usize>>,
    words: Vec<Word>,
    /// Free items `(piece, item)` grouped by component of the free space.
    pub groups: Vec<Vec<(usize, usize)>>,
    /// Components touching the boundary (counted per piece).
    pub components: usize,
}

pub(super) fn validate(centres: &[Point], radii: Radii<'_>) -> Result<(), CertificateError> {
    let bad = |r: f64| !(r.is_finite() && r > 0.0);
    match radii {
        Radii::One(r) if bad(r) => return Err(CertificateError::Range(r)),
        Radii::One(_) => {}
        Radii::Each(list) => {
            if list.len() != centres.len() {
                return Err(CertificateError::Radii {
                    centres: centres.len(),
                    radii: list.len(),
                });
            }
            if let Some(&r) = list.iter().find(|&&r| bad(r)) {
                return Err(CertificateError::Range(r));
            }
        }
    }
    if let Some((index, c)) = centres
        .iter()
        .enumerate()
        .find(|(_, c)| !(c.x.is_finite() && c.y.is_finite()))
    {
        return Err(CertificateError::NonFinite {
            index,
            x: c.x,
            y: c.y,
        });
    }
    Ok(())
}

fn e(v: f64) -> Exact {
    Exact::from_f64(v)
}

/// The contact of the disk `(c, r)` with the piece edge, if any (exact, with
/// a floating-point filter in front).
fn contact(edge: &PieceEdge, disk: usize, c: Point, r: f64) -> Option<Contact> {
    let (a, b) = (edge.a, edge.b);
    // Filter: farther than r from the edge's line, or beyond its ends.
    let scale = a.x.abs() + a.y.abs() + b.x.abs() + b.y.abs() + c.x.abs() + c.y.abs() + r;
    let slack = 16.0 * f64::EPSILON * scale;
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let (wx, wy) = (c.x - a.x, c.y - a.y);
    let len = edge.length;
    if len > 0.0 {
        let normal = (dx * wy - dy * wx).abs() / len;
        let along = (dx * wx + dy * wy) / len;
        if normal > r + slack || along < -r - slack || along > len + r + slack {
            return None;
        }
    }
    let (edx, edy) = (e(b.x) - e(a.x), e(b.y) - e(a.y));
    let (ewx, ewy) = (e(c.x) - e(a.x), e(c.y) - e(a.y));
    let p = &(&edx * &ewx) + &(&edy * &ewy);
    let dd = &(&edx * &edx) + &(&edy * &edy);
    let ww = &(&ewx * &ewx) + &(&ewy * &ewy);
    let re = e(r);
    let x = &(&p * &p) - &(&dd * &(&ww - &(&re * &re)));
    if x.signum() < 0 {
        return None;
    }
    let end = RootNumber::rational(dd.clone());
    let zero = RootNumber::rational(Exact::zero());
    let lo = RootNumber {
        p: p.clone(),
        s: -1,
        x: x.clone(),
    };
    let hi = RootNumber { p, s: 1, x };
    if lo.cmp_exact(&end) == Ordering::Greater || hi.cmp_exact(&zero) == Ordering::Less {
        return None;
    }
    let lo = if lo.cmp_exact(&zero) != Ordering::Greater {
        zero
    } else {
        lo
    };
    let hi = if hi.cmp_exact(&end) != Ordering::Less {
        end
    } else {
        hi
    };
    // Reports in metres along the edge: u / |d|² · |d|.
    let to_arc = |v: f64| {
        if len > 0.0 {
            (v / (len * len) * len).clamp(0.0, len)
        } else {
            0.0
        }
    };
    let (lo_approx, hi_approx) = (to_arc(lo.approx()), to_arc(hi.approx()));
    Some(Contact {
        disk,
        lo,
        hi,
        lo_approx,
        hi_approx,
    })
}

/// True when the midpoint of `p` and `q` lies in the closed convex piece
/// (exact: `cross(b − a, p + q − 2a) ≥ 0` for every edge).
///
/// The cross product is the sum of the two orientations `cross(b − a,
/// p − a)` and `cross(b − a, q − a)`, whose signs Shewchuk's predicate gives
/// exactly; only when they differ is the sum computed in exact arithmetic.
fn midpoint_inside(edges: &[PieceEdge], p: Point, q: Point) -> bool {
    let orient = |a: Point, b: Point, c: Point| {
        robust::orient2d(
            robust::Coord { x: a.x, y: a.y },
            robust::Coord { x: b.x, y: b.y },
            robust::Coord { x: c.x, y: c.y },
        )
    };
    edges.iter().all(|edge| {
        let (a, b) = (edge.a, edge.b);
        let (sp, sq) = (orient(a, b, p), orient(a, b, q));
        if sp >= 0.0 && sq >= 0.0 {
            return true;
        }
        if sp <= 0.0 && sq <= 0.0 {
            return false;
        }
        let (dx, dy) = (e(b.x) - e(a.x), e(b.y) - e(a.y));
        let two = e(2.0);
        let mx = &(&e(p.x) + &e(q.x)) - &(&two * &e(a.x));
        let my = &(&e(p.y) + &e(q.y)) - &(&two * &e(a.y));
        (&(&dx * &my) - &(&dy * &mx)).signum() >= 0
    })
}

/// True when a point of the lens of the disks `(p, rp)` and `(q, rq)`
/// (which meet) lies in the closed convex piece (exact). With equal radii
/// the point is the midpoint of `p` and `q` ([`midpoint_inside`]); with
/// unequal ones, the centre of the smaller disk when the larger holds it,
/// otherwise the chord's midpoint `m = p + t(q − p)`, `t = (D + rp² − rq²)
/// / 2D` with `D = |q − p|²`, tested as `2D·cross(b − a, p − a) + (D + rp²
/// − rq²)·cross(b − a, q − p) ≥ 0` for every edge.
fn lens_inside(edges: &[PieceEdge], p: Point, rp: f64, q: Point, rq: f64) -> bool {
    if rp == rq {
        return midpoint_inside(edges, p, q);
    }
    let (dx, dy) = (e(q.x) - e(p.x), e(q.y) - e(p.y));
    let dd = &(&dx * &dx) + &(&dy * &dy);
    let diff = e(rp) - e(rq);
    if (&dd - &(&diff * &diff)).signum() <= 0 {
        return inside(edges, if rp > rq { q } else { p });
    }
    let n = &(&dd + &(&e(rp) * &e(rp))) - &(&e(rq) * &e(rq));
    let two_dd = &e(2.0) * &dd;
    edges.iter().all(|edge| {
        let (ex, ey) = (e(edge.b.x) - e(edge.a.x), e(edge.b.y) - e(edge.a.y));
        let (px, py) = (e(p.x) - e(edge.a.x), e(p.y) - e(edge.a.y));
        let at_p = &(&ex * &py) - &(&ey * &px);
        let along = &(&ex * &dy) - &(&ey * &dx);
        (&(&two_dd * &at_p) + &(&n * &along)).signum() >= 0
    })
}

/// True when `c` lies in the closed convex piece (exact).
fn inside(edges: &[PieceEdge], c: Point) -> bool {
    midpoint_inside(edges, c, c)
}

/// Appends an edge's item to the word, merging across a corner.
fn push_item(items: &mut Vec<Item>, item: Item, uf: &mut UnionFind) {
    match (items.last_mut(), item) {
        (Some(Item::Free(prev)), Item::Free(spans)) => prev.extend(spans),
        (Some(Item::Run(prev)), Item::Run(d)) => uf.union(*prev, d),
        (_, item) => items.push(item),
    }
}

/// The runs and free stretches along one edge, in walking order; `end` is
/// the edge's end in contact units (`|b − a|²`).
fn walk_edge(
    edge: usize,
    length: f64,
    end: &RootNumber,
    contacts: &mut [Contact],
    uf: &mut UnionFind,
) -> Vec<Item> {
    contacts.sort_by(|a, b| a.lo.cmp_exact(&b.lo).then_with(|| a.hi.cmp_exact(&b.hi)));
    let zero = RootNumber::rational(Exact::zero());
    let mut items = Vec::new();
    let mut rank = 0;
    let mut free = |from: f64, to: f64, start_free: bool, end_free: bool| {
        let span = Span {
            edge,
            from,
            to,
            start_free,
            end_free,
            rank,
        };
        rank += 1;
        Item::Free(vec![span])
    };
    let mut reach: Option<(usize, &RootNumber, f64)> = None;
    for c in contacts.iter() {
        match reach {
            Some((d, hi, hi_approx)) if c.lo.cmp_exact(hi) != Ordering::Greater => {
                uf.union(d, c.disk);
                if c.hi.cmp_exact(hi) == Ordering::Greater {
                    reach = Some((d, &c.hi, c.hi_approx));
                } else {
                    reach = Some((d, hi, hi_approx));
                }
            }
            previous => {
                match previous {
                    Some(p) => items.push(free(p.2, c.lo_approx, false, false)),
                    None if c.lo.cmp_exact(&zero) == Ordering::Greater => {
                        items.push(free(0.0, c.lo_approx, true, false))
                    }
                    None => {}
                }
                items.push(Item::Run(c.disk));
                reach = Some((c.disk, &c.hi, c.hi_approx));
            }
        }
    }
    match reach {
        None => items.push(free(0.0, length, true, true)),
        Some((_, hi, hi_approx)) if hi.cmp_exact(end) == Ordering::Less => {
            items.push(free(hi_approx, length, false, true))
        }
        Some(_) => {}
    }
    items
}

/// The convex pieces of `region` with their edges.
pub(super) fn pieces(region: &Region) -> Vec<Vec<PieceEdge>> {
    let polygon = region.polygon();
    let corners = polygon.corners();
    let n = corners.len();
    polygon
        .convex_pieces()
        .into_iter()
        .map(|piece| {
            let m = piece.len();
            (0..m)
                .map(|k| {
                    let (i, j) = (piece[k], piece[(k + 1) % m]);
                    let (a, b) = (corners[i], corners[j]);
                    PieceEdge {
                        a,
                        b,
                        side: (j == (i + 1) % n).then_some(i),
                        corners: [i, j],
                        length: (b.x - a.x).hypot(b.y - a.y),
                    }
                })
                .collect()
        })
        .collect()
}

impl Word {
    /// The boundary word of one convex piece, over the region's distinct
    /// disks `disks` (those meeting the piece are taken).
    fn new(
        edges: Vec<PieceEdge>,
        disks: &[Point],
        radii: &[f64],
        grid: &PointGrid,
        r_max: f64,
    ) -> Word {
        // The disks that meet the piece: centre inside, or a contact.
        let (mut lo, mut hi) = (edges[0].a, edges[0].a);
        for ed in &edges {
            lo = Point::new(lo.x.min(ed.a.x), lo.y.min(ed.a.y));
            hi = Point::new(hi.x.max(ed.a.x), hi.y.max(ed.a.y));
        }
        let mid = Point::new((lo.x + hi.x) / 2.0, (lo.y + hi.y) / 2.0);
        // The grid only proposes candidates: a reach a hair too long costs
        // nothing, one rounded short would lose a disk.
        let reach = (lo.distance(hi) / 2.0 + r_max) * (1.0 + 1e-9);
        let mut near: Vec<usize> = grid.near(mid, reach).collect();
        near.sort_unstable();
        let mut local: Vec<usize> = Vec::new();
        let mut contacts: Vec<Vec<Contact>> = edges.iter().map(|_| Vec::new()).collect();
        for g in near {
            let c = disks[g];
            let touching: Vec<(usize, Contact)> = edges
                .iter()
                .enumerate()
                .filter_map(|(k, ed)| contact(ed, local.len(), c, radii[g]).map(|t| (k, t)))
                .collect();
            if !touching.is_empty() || inside(&edges, c) {
                for (k, t) in touching {
                    contacts[k].push(t);
                }
                local.push(g);
            }
        }
        let mut on_sides = vec![false; local.len()];
        for (k, list) in contacts.iter().enumerate() {
            if edges[k].side.is_some() {
                for c in list {
                    on_sides[c.disk] = true;
                }
            }
        }
        let overlaps = overlap_pairs(&edges, &local, disks, radii, r_max, &contacts);
        let mut uf = UnionFind::new(local.len());
        for &(i, j) in &overlaps {
            uf.union(i, j);
        }
        // Walk the boundary.
        let mut items: Vec<Item> = Vec::new();
        for k in 0..edges.len() {
            let (dx, dy) = (
                e(edges[k].b.x) - e(edges[k].a.x),
                e(edges[k].b.y) - e(edges[k].a.y),
            );
            let end = RootNumber::rational(&(&dx * &dx) + &(&dy * &dy));
            for item in walk_edge(k, edges[k].length, &end, &mut contacts[k], &mut uf) {
                push_item(&mut items, item, &mut uf);
            }
        }
        // The seam at the first corner: the word is cyclic.
        if items.len() > 1 {
            match (&items[0], &items[items.len() - 1]) {
                (Item::Free(_), Item::Free(_)) => {
                    if let (Some(Item::Free(mut spans)), Item::Free(first)) =
                        (items.pop(), &mut items[0])
                    {
                        spans.append(first);
                        *first = spans;
                    }
                }
                (Item::Run(a), Item::Run(b)) => {
                    uf.union(*a, *b);
                    items.pop();
                }
                _ => {}
            }
        }
        for item in &mut items {
            if let Item::Run(d) = item {
                *d = uf.find(*d);
            }
        }
        // Group free items: same arc of every component that has two runs.
        let mut runs: HashMap<usize, Vec<usize>> = HashMap::new();
        for (i, item) in items.iter().enumerate() {
            if let Item::Run(d) = item {
                runs.entry(*d).or_default().push(i);
            }
        }
        let components = runs.len();
        let mut splitters: Vec<&Vec<usize>> = runs.values().filter(|v| v.len() > 1).collect();
        splitters.sort();
        let mut by_key: HashMap<Vec<usize>, usize> = HashMap::new();
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut stretches: Vec<Vec<usize>> = edges.iter().map(|_| Vec::new()).collect();
        for (i, item) in items.iter().enumerate() {
            if let Item::Free(spans) = item {
                let key: Vec<usize> = splitters
                    .iter()
                    .map(|q| q.partition_point(|&p| p < i) % q.len())
                    .collect();
                let g = *by_key.entry(key).or_insert_with(|| {
                    groups.push(Vec::new());
                    groups.len() - 1
                });
                groups[g].push(i);
                for span in spans {
                    let list = &mut stretches[span.edge];
                    if list.len() <= span.rank {
                        list.resize(span.rank + 1, usize::MAX);
                    }
                    list[span.rank] = i;
                }
            }
        }
        Word {
            disks: local,
            edges,
            items,
            groups,
            stretches,
            components,
            overlaps,
            on_sides,
        }
    }
}

/// The local disk pairs whose common lens meets the convex piece: the
/// lens's midpoint lies in it, or the two disks' contacts with one of its
/// edges overlap (a lens meeting the piece with its midpoint outside
/// crosses the boundary).
fn overlap_pairs(
    edges: &[PieceEdge],
    local: &[usize],
    disks: &[Point],
    radii: &[f64],
    r_max: f64,
    contacts: &[Vec<Contact>],
) -> Vec<(usize, usize)> {
    let cell = 2.0 * r_max;
    let centres: Vec<Point> = local.iter().map(|&g| disks[g]).collect();
    let rs: Vec<f64> = local.iter().map(|&g| radii[g]).collect();
    let grid = PointGrid::from_points(&centres, cell);
    let mut on_edge: HashMap<(usize, usize), &Contact> = HashMap::new();
    for (k, list) in contacts.iter().enumerate() {
        for c in list {
            on_edge.insert((c.disk, k), c);
        }
    }
    let mut pairs = Vec::new();
    for (i, &p) in centres.iter().enumerate() {
        // Widened past rounding: the sum of two radii in floating point
        // may fall a hair short of a partner exactly that far away.
        let reach = (rs[i] + r_max) * (1.0 + 1e-9);
        let mut near: Vec<usize> = grid.near(p, reach).filter(|&j| j > i).collect();
        near.sort_unstable();
        for j in near {
            let q = centres[j];
            let apart = if rs[i] == rs[j] {
                compare_distance([p.x, p.y], [q.x, q.y], 2.0 * rs[i])
            } else {
                compare_distance_sum([p.x, p.y], [q.x, q.y], rs[i], rs[j])
            };
            if apart > 0 {
                continue;
            }
            let meets = lens_inside(edges, p, rs[i], q, rs[j])
                || (0..edges.len()).any(|k| match (on_edge.get(&(i, k)), on_edge.get(&(j, k))) {
                    (Some(a), Some(b)) => {
                        a.lo.cmp_exact(&b.hi) != Ordering::Greater
                            && b.lo.cmp_exact(&a.hi) != Ordering::Greater
                    }
                    _ => false,
                });
            if meets {
                pairs.push((i, j));
            }
        }
    }
    pairs
}

impl Analysis {
    /// Analyses disks of radii `radii` at `centres` over `region`.
    ///
    /// # Errors
    /// [`CertificateError`] for non-finite centres or radii, or as many
    /// radii as centres.
    pub fn new(
        region: &Region,
        centres: &[Point],
        radii: Radii<'_>,
    ) -> Result<Analysis, CertificateError> {
        validate(centres, radii)?;
        // Coincident centres are one disk (10,000 of them once made the
        // overlap search quadratic); disks missing the region are dropped.
        let sides: Vec<PieceEdge> = (0..region.side_count())
            .map(|k| {
                let s = region.side(k);
                PieceEdge {
                    a: s.a,
                    b: s.b,
                    side: Some(k),
                    corners: [k, (k + 1) % region.side_count()],
                    length: (s.b.x - s.a.x).hypot(s.b.y - s.a.y),
                }
            })
            .collect();
        let mut seen: HashMap<(u64, u64, u64), Option<usize>> = HashMap::new();
        let mut disks = Vec::new();
        let mut kept_radii = Vec::new();
        let mut index = Vec::with_capacity(centres.len());
        for (i, &c) in centres.iter().enumerate() {
            let r = radii.of(i);
            let key = ((c.x + 0.0).to_bits(), (c.y + 0.0).to_bits(), r.to_bits());
            let known = *seen.entry(key).or_insert_with(|| {
                let meets =
                    region.contains(c) || sides.iter().any(|s| contact(s, 0, c, r).is_some());
                meets.then(|| {
                    disks.push(c);
                    kept_radii.push(r);
                    disks.len() - 1
                })
            });
            index.push(known);
        }
        let (r_min, r_max) = match radii {
            Radii::One(r) => (r, r),
            // Without a disk meeting the region, any radius sizes the
            // (empty) grid.
            Radii::Each(_) if kept_radii.is_empty() => (1.0, 1.0),
            Radii::Each(_) => (
                kept_radii.iter().copied().fold(f64::INFINITY, f64::min),
                kept_radii.iter().copied().fold(0.0, f64::max),
            ),
        };
        let grid = PointGrid::from_points(&disks, (2.0 * r_max).max(f64::MIN_POSITIVE));
        let words: Vec<Word> = pieces(region)
            .into_iter()
            .map(|edges| Word::new(edges, &disks, &kept_radii, &grid, r_max))
            .collect();
        // Glue groups across shared diagonals.
        let mut offsets = Vec::new();
        let mut total = 0;
        for w in &words {
            offsets.push(total);
            total += w.groups.len();
        }
        let mut group_of: HashMap<(usize, usize), usize> = HashMap::new();
        for (p, w) in words.iter().enumerate() {
            for (g, items) in w.groups.iter().enumerate() {
                for &i in items {
                    group_of.insert((p, i), offsets[p] + g);
                }
            }
        }
        let mut uf: UnionFind = UnionFind::new(total);
        let mut diagonals: HashMap<(usize, usize), Vec<(usize, usize)>> = HashMap::new();
        for (p, w) in words.iter().enumerate() {
            for (k, ed) in w.edges.iter().enumerate() {
                if ed.side.is_none() {
                    let key = (
                        ed.corners[0].min(ed.corners[1]),
                        ed.corners[0].max(ed.corners[1]),
                    );
                    diagonals.entry(key).or_default().push((p, k));
                }
            }
        }
        for sharing in diagonals.values() {
            if let [(p, k), (q, l)] = sharing[..] {
                let (a, b) = (&words[p].stretches[k], &words[q].stretches[l]);
                // The same free stretches, walked in opposite directions.
                for (j, &i) in a.iter().enumerate() {
                    if let Some(&i2) = b.get(b.len().wrapping_sub(1 + j))
                        && i != usize::MAX
                        && i2 != usize::MAX
                    {
                        uf.union(group_of[&(p, i)], group_of[&(q, i2)]);
                    }
                }
            }
        }
        let mut merged: HashMap<usize, Vec<(usize, usize)>> = HashMap::new();
        let mut order = Vec::new();
        for (p, w) in words.iter().enumerate() {
            for (g, items) in w.groups.iter().enumerate() {
                let root = uf.find(offsets[p] + g);
                if !merged.contains_key(&root) {
                    order.push(root);
                }
                merged
                    .entry(root)
                    .or_default()
                    .extend(items.iter().map(|&i| (p, i)));
            }
        }
        let groups = order
            .into_iter()
            .map(|root| merged.remove(&root).expect("a group"))
            .collect();
        Ok(Analysis {
            disks,
            radii: kept_radii,
            r_max,
            r_min,
            index,
            components: words.iter().map(|w| w.components).sum(),
            words,
            groups,
        })
    }

    /// The free spans of group `g`, with the region's side (if any) and
    /// corners of their piece edges.
    pub fn spans(&self, g: usize) -> Vec<(Span, PieceEdge)> {
        self.groups[g]
            .iter()
            .flat_map(|&(p, i)| match &self.words[p].items[i] {
                Item::Free(spans) => spans
                    .iter()
                    .map(|s| (*s, self.words[p].edges[s.edge].clone()))
                    .collect(),
                Item::Run(_) => Vec::new(),
            })
            .collect()
    }

    /// The sides group `g` touches (ascending): those its spans lie on,
    /// and both sides of every corner it holds.
    pub fn sides(&self, region: &Region, g: usize) -> Vec<usize> {
        let n = region.side_count();
        let mut sides = Vec::new();
        for (s, ed) in self.spans(g) {
            sides.extend(ed.side);
            if s.start_free {
                sides.extend([(ed.corners[0] + n - 1) % n, ed.corners[0]]);
            }
            if s.end_free {
                sides.extend([(ed.corners[1] + n - 1) % n, ed.corners[1]]);
            }
        }
        sides.sort_unstable();
        sides.dedup();
        sides
    }

    /// Every pair of different sides some free component touches.
    pub fn penetrations(&self, region: &Region) -> Vec<[usize; 2]> {
        let mut pairs = Vec::new();
        for g in 0..self.groups.len() {
            let sides = self.sides(region, g);
            for (i, &a) in sides.iter().enumerate() {
                for &b in &sides[i + 1..] {
                    pairs.push([a, b]);
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        pairs
    }

    /// The first group touching two sides, and two of its sides.
    pub fn first_penetration(&self, region: &Region) -> Option<(usize, usize, usize)> {
        (0..self.groups.len()).find_map(|g| {
            let sides = self.sides(region, g);
            (sides.len() >= 2).then(|| (g, sides[0], sides[1]))
        })
    }

    /// The group touching two sides with the longest free boundary (the
    /// widest hole, the clearest witness), and two of its sides.
    pub fn widest_penetration(&self, region: &Region) -> Option<(usize, usize, usize)> {
        (0..self.groups.len())
            .filter_map(|g| {
                let sides = self.sides(region, g);
                let length: f64 = self
                    .spans(g)
                    .iter()
                    .filter(|(_, ed)| ed.side.is_some())
                    .map(|(s, _)| s.to - s.from)
                    .sum();
                (sides.len() >= 2).then(|| (length, g, sides[0], sides[1]))
            })
            .max_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)))
            .map(|(_, g, a, b)| (g, a, b))
    }

    /// Uncovered stretches of the region's boundary: per free item, its
    /// spans on the region's sides.
    pub fn free_arcs(&self, region: &Region) -> Vec<super::FreeArc> {
        let mut arcs = Vec::new();
        for w in &self.words {
            for item in &w.items {
                let Item::Free(spans) = item else { continue };
                let on_sides: Vec<&Span> = spans
                    .iter()
                    .filter(|s| w.edges[s.edge].side.is_some())
                    .collect();
                let (Some(first), Some(last)) = (on_sides.first(), on_sides.last()) else {
                    continue;
                };
                let mut sides: Vec<Side> = on_sides
                    .iter()
                    .map(|s| Side::of(region, w.edges[s.edge].side.expect("a side")))
                    .collect();
                sides.dedup();
                let at = |s: &Span, t: f64| {
                    let ed = &w.edges[s.edge];
                    if ed.length > 0.0 {
                        ed.a.lerp(ed.b, t / ed.length)
                    } else {
                        ed.a
                    }
                };
                let (p, q) = (at(first, first.from), at(last, last.to));
                arcs.push(super::FreeArc {
                    sides,
                    from: [p.x, p.y],
                    to: [q.x, q.y],
                });
            }
        }
        arcs
    }

    /// The overlap graph over the region's distinct disks: pairs joined in
    /// some piece, and the disks touching a side.
    pub fn overlap_graph(&self) -> (Vec<(usize, usize)>, Vec<bool>) {
        let mut edges = Vec::new();
        let mut touches = vec![false; self.disks.len()];
        for w in &self.words {
            for &(i, j) in &w.overlaps {
                let (a, b) = (w.disks[i], w.disks[j]);
                edges.push((a.min(b), a.max(b)));
            }
            for (l, &on) in w.on_sides.iter().enumerate() {
                touches[w.disks[l]] |= on;
            }
        }
        edges.sort_unstable();
        edges.dedup();
        (edges, touches)
    }
}
