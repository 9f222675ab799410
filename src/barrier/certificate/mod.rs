//! The exact penetration certificate: can an intruder cross the region from
//! one side to a different side without entering any closed sensing disk?
//!
//! This is the property the paper's reinforced barrier exists for (§III,
//! Fig. 2: top-down, side-to-side and turning penetrations). Covering both
//! diagonals implies it; this module decides it for *any* set of disks — a
//! formation with a failed UAV, a fleet still moving in, a hand-made layout.
//!
//! # What is decided
//! The region `R = [0, W] × [0, H]` is closed, the disks are closed, the free
//! space is `F = R \ ∪ disks`. A *penetration* is a path in `F` from a point
//! of one side to a point of a different side. Sides are closed segments, so
//! a corner belongs to both of its sides:
//! - a free corner is a penetration (an intruder clips the corner);
//! - a corner covered by a disk, even only on the disk's rim, is covered, but
//!   free points of the two sides near it may still be joined around it (a
//!   disk tangent to the corner from outside the region blocks nothing).
//!
//! # Method (exact)
//! Each disk meets `R` in a convex piece; the union's components are the
//! components of the graph joining two disks whose common lens meets `R`
//! (lens midpoint in `R`, or the two disks' contacts with some side
//! overlapping). Walking the boundary counter-clockwise gives a cyclic word
//! of *runs* (maximal covered stretches, each owned by one component) and
//! *free arcs*. Two free boundary points are in the same component of `F`
//! exactly when no component of the union has runs on both boundary arcs
//! between them: a connected closed set touching both arcs cuts `R` in two
//! (a cross-cut), and if none does, Janiszewski's theorem says that their
//! (disjoint) union does not separate the points either; if a component
//! touches only one arc, the other arc itself is a free path. So free arcs
//! are grouped by the arcs of every multiply-touching component they fall
//! in, and the formation is certified when no group touches two sides.
//!
//! Every decision above — disk meets disk, disk meets side, the order of
//! contact ends `a ± √(r² − h²)` along a side — is made in exact arithmetic
//! ([`crate::geometry::exact`]); nothing is sampled. The certificate is exact for the
//! radius it is given; [`SENSING_TOLERANCE`] is what the CLI adds to the
//! sensing range so that positions computed in floating point (Algorithm 1's
//! first position lies *exactly* `r` from its corner) count as touching.
//!
//! # Witness
//! When some path gets through, [`certify`] also returns one: a polyline
//! found by a breadth-first search on a grid over `F` (refined up to 1024
//! cells a side, plus "gate" points midway between nearly touching disks),
//! every segment of which clears every disk in floating point. The decision
//! never depends on it; a passage narrower than about `10⁻¹²·r` may be
//! reported without a witness.

use crate::barrier::region::Region;
use crate::geometry::Point;
use crate::geometry::exact::{Exact, RootNumber, compare_distance};
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::collections::{HashMap, VecDeque};

/// Relative enlargement of the sensing range used by the command line (and
/// by [`crate::plan::verify`]): disks of radius `r · (1 + SENSING_TOLERANCE)`.
pub const SENSING_TOLERANCE: f64 = 1e-9;

/// A side of the region, in counter-clockwise order from `(0, 0)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// `y = 0`, walked from `(0, 0)` to `(W, 0)`.
    Bottom,
    /// `x = W`, from `(W, 0)` to `(W, H)`.
    Right,
    /// `y = H`, from `(W, H)` to `(0, H)`.
    Top,
    /// `x = 0`, from `(0, H)` to `(0, 0)`.
    Left,
}

impl Side {
    /// All four, counter-clockwise.
    pub const ALL: [Side; 4] = [Side::Bottom, Side::Right, Side::Top, Side::Left];

    /// `bottom`, `right`, `top`, `left`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Bottom => "bottom",
            Side::Right => "right",
            Side::Top => "top",
            Side::Left => "left",
        }
    }

    fn bit(self) -> u8 {
        1 << (self as u8)
    }

    fn length(self, region: &Region) -> f64 {
        match self {
            Side::Bottom | Side::Top => region.width,
            Side::Right | Side::Left => region.height,
        }
    }

    /// The point at arc length `t` along the side (walking direction).
    pub fn point(self, region: &Region, t: f64) -> Point {
        let (w, h) = (region.width, region.height);
        match self {
            Side::Bottom => Point::new(t, 0.0),
            Side::Right => Point::new(w, t),
            Side::Top => Point::new(w - t, h),
            Side::Left => Point::new(0.0, h - t),
        }
    }

    /// Arc length along the side of a point on it.
    fn offset(self, region: &Region, p: Point) -> f64 {
        match self {
            Side::Bottom => p.x,
            Side::Right => p.y,
            Side::Top => region.width - p.x,
            Side::Left => region.height - p.y,
        }
    }

    /// Exact (arc length along the side, inward distance from it) of `c`.
    fn frame(self, region: &Region, c: Point) -> (Exact, Exact) {
        let (x, y) = (Exact::from_f64(c.x), Exact::from_f64(c.y));
        let (w, h) = (
            Exact::from_f64(region.width),
            Exact::from_f64(region.height),
        );
        match self {
            Side::Bottom => (x, y),
            Side::Right => (y, w - x),
            Side::Top => (w - x, h - y),
            Side::Left => (h - y, x),
        }
    }

    /// Inward distance from the side's line, in floating point.
    fn normal_approx(self, region: &Region, c: Point) -> f64 {
        match self {
            Side::Bottom => c.y,
            Side::Right => region.width - c.x,
            Side::Top => region.height - c.y,
            Side::Left => c.x,
        }
    }
}

/// A stretch of the boundary no disk covers (approximate ends, for reports).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FreeArc {
    /// The sides it touches (two or more when it holds a corner).
    pub sides: Vec<Side>,
    /// Where it starts, walking counter-clockwise.
    pub from: [f64; 2],
    /// Where it ends.
    pub to: [f64; 2],
}

/// A path that gets through.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Witness {
    /// The side it enters by.
    pub from: Side,
    /// The side it leaves by.
    pub to: Side,
    /// The polyline, first point on `from`, last on `to`.
    pub path: Vec<[f64; 2]>,
    /// Its least distance to any disk's rim, metres (floating point).
    pub clearance: f64,
}

/// The answer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// True when no path from one side to a different side avoids every
    /// closed disk.
    pub certified: bool,
    /// Disks that meet the region.
    pub disks: usize,
    /// Components of the disks' union that touch the boundary.
    pub boundary_components: usize,
    /// The boundary's uncovered stretches.
    pub free_arcs: Vec<FreeArc>,
    /// Pairs of sides some path joins (empty when certified).
    pub penetrations: Vec<[Side; 2]>,
    /// One path that gets through, when there is one and the search found
    /// it (see the module docs).
    pub witness: Option<Witness>,
}

/// Why a certificate cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CertificateError {
    /// A disk centre is NaN or infinite.
    #[error("disk {index}: coordinate ({x}, {y}) is not a finite number")]
    NonFinite {
        /// Index of the disk.
        index: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
    },
    /// The radius is not a positive finite number.
    #[error("sensing range {0} is not a positive finite number")]
    Range(f64),
    /// The region is empty or not finite.
    #[error("region {0} × {1} is not a positive finite rectangle")]
    Region(f64, f64),
}

/// Decides whether disks of radius `r` at `centres` block every path from
/// one side of `region` to another (see the module docs), and when not,
/// finds a witness path.
///
/// Complexity: `O(n log n)` expected for the decision with `n` disks (a hash
/// grid proposes overlapping pairs; exact arithmetic only near ties), plus
/// `O(m·c)` for `m` free arcs and `c` components touching the boundary
/// twice; the witness search is `O(G)` in grid nodes, at most about 10⁶.
///
/// # Errors
/// [`CertificateError`] for non-finite centres, radius or region.
///
/// # Examples
/// ```
/// use cofre::{barrier::certificate::{certify, Side}, geometry::Point, barrier::region::Region};
/// let region = Region::new(100.0, 100.0);
/// // One disk over the centre leaves room along every side …
/// let c = certify(&region, &[Point::new(50.0, 50.0)], 30.0).unwrap();
/// assert!(!c.certified);
/// assert!(c.witness.is_some());
/// // … one big enough to cover the square blocks everything.
/// let c = certify(&region, &[Point::new(50.0, 50.0)], 71.0).unwrap();
/// assert!(c.certified && c.free_arcs.is_empty());
/// ```
pub fn certify(
    region: &Region,
    centres: &[Point],
    r: f64,
) -> Result<Certificate, CertificateError> {
    let analysis = Analysis::new(region, centres, r)?;
    let mut certificate = analysis.certificate();
    certificate.free_arcs = analysis.free_arcs(region);
    if let Some((group, a, b)) = analysis.widest_penetration() {
        certificate.witness = find_witness(region, &analysis.disks, r, &analysis, group, a, b);
    }
    Ok(certificate)
}

/// One line for reports: what was certified, or which path gets through.
pub fn describe(c: &Certificate, disks: usize) -> String {
    if c.certified {
        return format!(
            "no path from one side to another avoids the {disks} sensing disks (exact)"
        );
    }
    let pairs: Vec<String> = c
        .penetrations
        .iter()
        .map(|[a, b]| format!("{}–{}", a.name(), b.name()))
        .collect();
    let path = match &c.witness {
        Some(w) => format!(
            "; e.g. {} → {} via {}",
            w.from.name(),
            w.to.name(),
            w.path
                .iter()
                .map(|p| format!("({:.1}, {:.1})", p[0], p[1]))
                .collect::<Vec<_>>()
                .join(" → ")
        ),
        None => String::new(),
    };
    format!("paths get through between {}{path}", pairs.join(", "))
}

/// [`certify`]'s decision alone, without the witness search.
///
/// # Errors
/// As [`certify`].
pub fn is_certified(region: &Region, centres: &[Point], r: f64) -> Result<bool, CertificateError> {
    Ok(Analysis::new(region, centres, r)?
        .first_penetration()
        .is_none())
}

/// A contact of one disk with one side: the covered stretch `[lo, hi]` in
/// arc length along the side.
struct Contact {
    disk: usize,
    lo: RootNumber,
    hi: RootNumber,
    lo_approx: f64,
    hi_approx: f64,
}

fn contact(region: &Region, side: Side, disk: usize, c: Point, r: f64) -> Option<Contact> {
    // A conservative float filter first: farther than r from the line.
    let slack = 8.0 * f64::EPSILON * (c.x.abs() + c.y.abs() + region.width + region.height + r);
    if side.normal_approx(region, c).abs() > r + slack {
        return None;
    }
    let (a, h) = side.frame(region, c);
    let re = Exact::from_f64(r);
    let x = &(&re * &re) - &(&h * &h);
    if x.signum() < 0 {
        return None;
    }
    let length = RootNumber::rational(Exact::from_f64(side.length(region)));
    let zero = RootNumber::rational(Exact::zero());
    let lo = RootNumber {
        p: a.clone(),
        s: -1,
        x: x.clone(),
    };
    let hi = RootNumber { p: a, s: 1, x };
    if lo.cmp_exact(&length) == Ordering::Greater || hi.cmp_exact(&zero) == Ordering::Less {
        return None;
    }
    let lo = if lo.cmp_exact(&zero) != Ordering::Greater {
        zero
    } else {
        lo
    };
    let hi = if hi.cmp_exact(&length) != Ordering::Less {
        length
    } else {
        hi
    };
    let (lo_approx, hi_approx) = (lo.approx(), hi.approx());
    Some(Contact {
        disk,
        lo,
        hi,
        lo_approx,
        hi_approx,
    })
}

/// An item of the boundary word.
#[derive(Clone, Debug)]
enum Item {
    /// A covered stretch; the disk is any disk of its component.
    Run(usize),
    /// An uncovered stretch: its sides and, per side, `(side, from, to)`.
    Free(Vec<(Side, f64, f64)>),
}

struct UnionFind(Vec<usize>);

impl UnionFind {
    fn find(&mut self, mut i: usize) -> usize {
        while self.0[i] != i {
            self.0[i] = self.0[self.0[i]];
            i = self.0[i];
        }
        i
    }
    fn union(&mut self, a: usize, b: usize) {
        let (a, b) = (self.find(a), self.find(b));
        if a != b {
            self.0[a.max(b)] = a.min(b);
        }
    }
}

/// The boundary word and its free-arc groups.
struct Analysis {
    /// Centres of the disks that meet the region.
    disks: Vec<Point>,
    /// The cyclic word; runs hold their component's root.
    items: Vec<Item>,
    /// Free items (indices into `items`) grouped by free component.
    groups: Vec<Vec<usize>>,
    components: usize,
}

fn sides_of(spans: &[(Side, f64, f64)]) -> u8 {
    spans.iter().fold(0, |m, s| m | s.0.bit())
}

impl Analysis {
    fn new(region: &Region, centres: &[Point], r: f64) -> Result<Analysis, CertificateError> {
        validate(region, centres, r)?;
        let (disks, mut contacts, _) = prepare(region, centres, r);
        let mut uf = UnionFind((0..disks.len()).collect());
        for (i, j) in overlap_edges(region, &disks, r, &contacts) {
            uf.union(i, j);
        }

        // Walk the boundary.
        let mut items: Vec<Item> = Vec::new();
        for (k, side) in Side::ALL.into_iter().enumerate() {
            let side_items = walk_side(side, side.length(region), &mut contacts[k], &mut uf);
            for item in side_items {
                push_item(&mut items, item, &mut uf);
            }
        }
        // The seam at (0, 0): the word is cyclic.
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
        for (i, item) in items.iter().enumerate() {
            if matches!(item, Item::Free(_)) {
                let key: Vec<usize> = splitters
                    .iter()
                    .map(|q| q.partition_point(|&p| p < i) % q.len())
                    .collect();
                let g = *by_key.entry(key).or_insert_with(|| {
                    groups.push(Vec::new());
                    groups.len() - 1
                });
                groups[g].push(i);
            }
        }
        Ok(Analysis {
            disks,
            items,
            groups,
            components,
        })
    }

    fn spans(&self, group: usize) -> Vec<(Side, f64, f64)> {
        self.groups[group]
            .iter()
            .flat_map(|&i| match &self.items[i] {
                Item::Free(spans) => spans.clone(),
                Item::Run(_) => Vec::new(),
            })
            .collect()
    }

    fn mask(&self, group: usize) -> u8 {
        sides_of(&self.spans(group))
    }

    /// The first group touching two sides, and two of its sides.
    fn first_penetration(&self) -> Option<(usize, Side, Side)> {
        (0..self.groups.len()).find_map(|g| {
            let mask = self.mask(g);
            let sides: Vec<Side> = Side::ALL
                .into_iter()
                .filter(|s| mask & s.bit() != 0)
                .collect();
            (sides.len() >= 2).then(|| (g, sides[0], sides[1]))
        })
    }

    /// The group touching two sides with the longest free boundary (the
    /// widest hole, the clearest witness), and two of its sides.
    fn widest_penetration(&self) -> Option<(usize, Side, Side)> {
        (0..self.groups.len())
            .filter_map(|g| {
                let spans = self.spans(g);
                let mask = sides_of(&spans);
                let sides: Vec<Side> = Side::ALL
                    .into_iter()
                    .filter(|s| mask & s.bit() != 0)
                    .collect();
                let length: f64 = spans.iter().map(|s| s.2 - s.1).sum();
                (sides.len() >= 2).then(|| (length, g, sides[0], sides[1]))
            })
            .max_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)))
            .map(|(_, g, a, b)| (g, a, b))
    }

    fn certificate(&self) -> Certificate {
        let mut penetrations = Vec::new();
        for g in 0..self.groups.len() {
            let mask = self.mask(g);
            for (i, &a) in Side::ALL.iter().enumerate() {
                for &b in &Side::ALL[i + 1..] {
                    if mask & a.bit() != 0 && mask & b.bit() != 0 && !penetrations.contains(&[a, b])
                    {
                        penetrations.push([a, b]);
                    }
                }
            }
        }
        penetrations.sort();
        Certificate {
            certified: penetrations.is_empty(),
            disks: self.disks.len(),
            boundary_components: self.components,
            free_arcs: Vec::new(),
            penetrations,
            witness: None,
        }
    }
}

fn validate(region: &Region, centres: &[Point], r: f64) -> Result<(), CertificateError> {
    if !(region.width.is_finite() && region.height.is_finite())
        || region.width <= 0.0
        || region.height <= 0.0
    {
        return Err(CertificateError::Region(region.width, region.height));
    }
    if !(r.is_finite() && r > 0.0) {
        return Err(CertificateError::Range(r));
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

/// Appends a side's item to the boundary word, merging across a corner.
fn push_item(items: &mut Vec<Item>, item: Item, uf: &mut UnionFind) {
    match (items.last_mut(), item) {
        (Some(Item::Free(prev)), Item::Free(spans)) => prev.extend(spans),
        (Some(Item::Run(prev)), Item::Run(d)) => uf.union(*prev, d),
        (_, item) => items.push(item),
    }
}

/// The runs and free stretches along one side, in walking order.
fn walk_side(side: Side, length: f64, contacts: &mut [Contact], uf: &mut UnionFind) -> Vec<Item> {
    contacts.sort_by(|a, b| a.lo.cmp_exact(&b.lo).then_with(|| a.hi.cmp_exact(&b.hi)));
    let zero = RootNumber::rational(Exact::zero());
    let mut items = Vec::new();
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
                let from = previous.map_or(0.0, |p| p.2);
                if previous.is_some() || c.lo.cmp_exact(&zero) == Ordering::Greater {
                    items.push(Item::Free(vec![(side, from, c.lo_approx)]));
                }
                items.push(Item::Run(c.disk));
                reach = Some((c.disk, &c.hi, c.hi_approx));
            }
        }
    }
    let end = RootNumber::rational(Exact::from_f64(length));
    match reach {
        None => items.push(Item::Free(vec![(side, 0.0, length)])),
        Some((_, hi, hi_approx)) if hi.cmp_exact(&end) == Ordering::Less => {
            items.push(Item::Free(vec![(side, hi_approx, length)]))
        }
        Some(_) => {}
    }
    items
}

/// The disks that meet the region, their contacts with each side, and for
/// each centre its disk index (`None` when it misses the region).
fn prepare(
    region: &Region,
    centres: &[Point],
    r: f64,
) -> (Vec<Point>, Vec<Vec<Contact>>, Vec<Option<usize>>) {
    let mut contacts: Vec<Vec<Contact>> = Side::ALL.iter().map(|_| Vec::new()).collect();
    let mut disks = Vec::new();
    let mut index = Vec::with_capacity(centres.len());
    // Coincident centres are one disk (10,000 of them once made the overlap
    // search quadratic).
    let mut seen: HashMap<(u64, u64), Option<usize>> = HashMap::new();
    for &c in centres {
        let key = ((c.x + 0.0).to_bits(), (c.y + 0.0).to_bits());
        if let Some(&known) = seen.get(&key) {
            index.push(known);
            continue;
        }
        let touching: Vec<(usize, Contact)> = Side::ALL
            .iter()
            .enumerate()
            .filter_map(|(k, &side)| contact(region, side, disks.len(), c, r).map(|t| (k, t)))
            .collect();
        if region.contains(c) || !touching.is_empty() {
            for (k, t) in touching {
                contacts[k].push(t);
            }
            index.push(Some(disks.len()));
            seen.insert(key, Some(disks.len()));
            disks.push(c);
        } else {
            index.push(None);
            seen.insert(key, None);
        }
    }
    (disks, contacts, index)
}

/// The graph whose components are those of the union of disks within the
/// region: what [`certify`] joins, for callers that reason about it
/// ([`crate::barrier::failures`]).
#[derive(Clone, Debug, PartialEq)]
pub struct OverlapGraph {
    /// Per input centre: its vertex, or `None` when its disk misses the
    /// region (such a disk changes nothing).
    pub vertex: Vec<Option<usize>>,
    /// Per vertex: whether its disk meets the region's boundary.
    pub touches_boundary: Vec<bool>,
    /// Vertex pairs whose disks' common lens meets the region.
    pub edges: Vec<(usize, usize)>,
}

/// The overlap graph of disks of radius `r` at `centres` within `region`,
/// with the same exact predicates as [`certify`].
///
/// # Errors
/// As [`certify`].
pub fn overlap_graph(
    region: &Region,
    centres: &[Point],
    r: f64,
) -> Result<OverlapGraph, CertificateError> {
    validate(region, centres, r)?;
    let (disks, contacts, vertex) = prepare(region, centres, r);
    let mut touches_boundary = vec![false; disks.len()];
    for c in contacts.iter().flatten() {
        touches_boundary[c.disk] = true;
    }
    Ok(OverlapGraph {
        vertex,
        touches_boundary,
        edges: overlap_edges(region, &disks, r, &contacts),
    })
}

/// The pairs of disks whose common lens meets the region.
fn overlap_edges(
    region: &Region,
    disks: &[Point],
    r: f64,
    contacts: &[Vec<Contact>],
) -> Vec<(usize, usize)> {
    let mut edges = Vec::new();
    let cell = 2.0 * r;
    let index = DiskIndex::new(disks, r, cell);
    // Each disk's contact per side, for lenses outside the region.
    let mut on_side: HashMap<(usize, usize), &Contact> = HashMap::new();
    for (k, list) in contacts.iter().enumerate() {
        for c in list {
            on_side.insert((c.disk, k), c);
        }
    }
    let (w, h) = (
        Exact::from_f64(region.width),
        Exact::from_f64(region.height),
    );
    let inside = |a: Point, b: Point| {
        // Midpoint (a + b) / 2 in R ⇔ 0 ≤ a + b ≤ 2W (and likewise for y).
        let sx = Exact::from_f64(a.x) + Exact::from_f64(b.x);
        let sy = Exact::from_f64(a.y) + Exact::from_f64(b.y);
        let two = Exact::from_f64(2.0);
        sx.signum() >= 0
            && sy.signum() >= 0
            && sx.sign_of_difference(&(&two * &w)) != Ordering::Greater
            && sy.sign_of_difference(&(&two * &h)) != Ordering::Greater
    };
    for (i, &p) in disks.iter().enumerate() {
        for j in index.near(p, cell) {
            if j <= i || compare_distance([p.x, p.y], [disks[j].x, disks[j].y], cell) > 0 {
                continue;
            }
            let meets = inside(p, disks[j])
                || (0..4).any(|k| match (on_side.get(&(i, k)), on_side.get(&(j, k))) {
                    (Some(a), Some(b)) => {
                        a.lo.cmp_exact(&b.hi) != Ordering::Greater
                            && b.lo.cmp_exact(&a.hi) != Ordering::Greater
                    }
                    _ => false,
                });
            if meets {
                edges.push((i, j));
            }
        }
    }
    edges
}

impl Analysis {
    fn free_arcs(&self, region: &Region) -> Vec<FreeArc> {
        self.items
            .iter()
            .filter_map(|item| match item {
                Item::Free(spans) => {
                    let (first, last) = (spans[0], spans[spans.len() - 1]);
                    let mut sides: Vec<Side> = spans.iter().map(|s| s.0).collect();
                    sides.dedup();
                    let p = first.0.point(region, first.1);
                    let q = last.0.point(region, last.2);
                    Some(FreeArc {
                        sides,
                        from: [p.x, p.y],
                        to: [q.x, q.y],
                    })
                }
                Item::Run(_) => None,
            })
            .collect()
    }
}

/// Buckets of disk centres for clearance queries.
pub(crate) struct DiskIndex<'a> {
    disks: &'a [Point],
    r: f64,
    cell: f64,
    buckets: HashMap<(i64, i64), Vec<usize>>,
}

impl<'a> DiskIndex<'a> {
    pub(crate) fn new(disks: &'a [Point], r: f64, cell: f64) -> Self {
        let mut buckets: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        for (i, p) in disks.iter().enumerate() {
            buckets
                .entry(((p.x / cell).floor() as i64, (p.y / cell).floor() as i64))
                .or_default()
                .push(i);
        }
        DiskIndex {
            disks,
            r,
            cell,
            buckets,
        }
    }

    /// Disks whose centres may lie within `reach` of `p` (a superset).
    fn near(&self, p: Point, reach: f64) -> Vec<usize> {
        let cells = |v: f64| {
            ((v - reach) / self.cell).floor() as i64..=((v + reach) / self.cell).floor() as i64
        };
        let mut out = Vec::new();
        for gx in cells(p.x) {
            for gy in cells(p.y) {
                out.extend(self.buckets.get(&(gx, gy)).into_iter().flatten());
            }
        }
        out
    }

    /// The least of (distance to the segment − r) over nearby disks; `+∞`
    /// when none is within reach.
    pub(crate) fn clearance(&self, a: Point, b: Point) -> f64 {
        let reach = self.r;
        let (x0, x1) = (a.x.min(b.x) - reach, a.x.max(b.x) + reach);
        let (y0, y1) = (a.y.min(b.y) - reach, a.y.max(b.y) + reach);
        let mut least = f64::INFINITY;
        for gx in (x0 / self.cell).floor() as i64..=(x1 / self.cell).floor() as i64 {
            for gy in (y0 / self.cell).floor() as i64..=(y1 / self.cell).floor() as i64 {
                for &i in self.buckets.get(&(gx, gy)).into_iter().flatten() {
                    least = least.min(distance_to_segment(self.disks[i], a, b) - self.r);
                }
            }
        }
        least
    }

    fn clear(&self, a: Point, b: Point) -> bool {
        self.clearance(a, b) > 1e-12 * self.r
    }
}

/// Euclidean distance from `c` to the segment `ab`.
pub fn distance_to_segment(c: Point, a: Point, b: Point) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((c.x - a.x) * dx + (c.y - a.y) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (c.x - (a.x + t * dx)).hypot(c.y - (a.y + t * dy))
}

/// Breadth-first search for a path from a free stretch of side `a` to one of
/// side `b` in free-space group `group`.
fn find_witness(
    region: &Region,
    disks: &[Point],
    r: f64,
    analysis: &Analysis,
    group: usize,
    a: Side,
    b: Side,
) -> Option<Witness> {
    let spans = analysis.spans(group);
    let longest = region.width.max(region.height);
    // Start where a cell is at most r/2 (coarser grids cannot pass between
    // disks), then refine, up to 1024 cells a side.
    let first = (longest / (r / 2.0)).ceil().clamp(64.0, 1024.0) as usize;
    let resolutions = [first, (first * 4).min(1024), 1024];
    for (k, &cells) in resolutions.iter().enumerate() {
        if k > 0 && cells == resolutions[k - 1] {
            continue;
        }
        let step = longest / cells as f64;
        let index = DiskIndex::new(disks, r, (2.0 * r).max(step));
        // From the middle of a free stretch to the middle of another draws
        // the hole best; any free boundary node will do otherwise.
        let found = grid_search(region, &index, &spans, a, b, step, true)
            .or_else(|| grid_search(region, &index, &spans, a, b, step, false));
        if let Some(path) = found {
            let path = shortcut(&index, path);
            let clearance = path
                .windows(2)
                .map(|w| index.clearance(w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            return Some(Witness {
                from: a,
                to: b,
                path: path.iter().map(|p| [p.x, p.y]).collect(),
                clearance,
            });
        }
    }
    None
}

fn grid_search(
    region: &Region,
    index: &DiskIndex,
    spans: &[(Side, f64, f64)],
    a: Side,
    b: Side,
    step: f64,
    midpoints_only: bool,
) -> Option<Vec<Point>> {
    let nx = (region.width / step).ceil().max(1.0) as usize;
    let ny = (region.height / step).ceil().max(1.0) as usize;
    let (hx, hy) = (region.width / nx as f64, region.height / ny as f64);
    let grid_nodes = (nx + 1) * (ny + 1);
    let mut nodes: Vec<Point> = (0..grid_nodes)
        .map(|k| {
            let (i, j) = (k % (nx + 1), k / (nx + 1));
            // Exact boundary coordinates for the last row and column.
            let x = if i == nx { region.width } else { i as f64 * hx };
            let y = if j == ny {
                region.height
            } else {
                j as f64 * hy
            };
            Point::new(x, y)
        })
        .collect();
    let mut extra: HashMap<usize, Vec<usize>> = HashMap::new();
    let link = |extra: &mut HashMap<usize, Vec<usize>>, u: usize, v: usize| {
        extra.entry(u).or_default().push(v);
        extra.entry(v).or_default().push(u);
    };
    let cell_of = |p: Point| {
        let i = ((p.x / hx).floor() as usize).min(nx - 1);
        let j = ((p.y / hy).floor() as usize).min(ny - 1);
        [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)].map(|(i, j)| j * (nx + 1) + i)
    };
    // Midpoints of free stretches, and gates between nearly touching disks.
    let mut sources = Vec::new();
    let mut targets = Vec::new();
    let mut gates: Vec<[usize; 2]> = Vec::new();
    let mut extras: Vec<(Point, Option<Side>)> = spans
        .iter()
        .filter(|s| s.0 == a || s.0 == b)
        .map(|s| (s.0.point(region, (s.1 + s.2) / 2.0), Some(s.0)))
        .collect();
    let r = index.r;
    for (i, &p) in index.disks.iter().enumerate() {
        for j in index.near(p, 2.0 * r + step) {
            if j <= i {
                continue;
            }
            let q = index.disks[j];
            let d = p.distance(q);
            // Gaps narrower than a cell, which the grid may not pass.
            if d > 2.0 * r && d < 2.0 * r + step {
                let m = Point::new((p.x + q.x) / 2.0, (p.y + q.y) / 2.0);
                let n = Point::new(-(q.y - p.y) / d, (q.x - p.x) / d);
                let first = extras.len();
                for t in [-2.0 * step, 0.0, 2.0 * step] {
                    let g = Point::new(m.x + t * n.x, m.y + t * n.y);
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
            if index.clear(p, nodes[g]) {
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
                if index.clear(nodes[k], nodes[l]) {
                    link(&mut extra, k, l);
                }
            }
        }
    }
    // Boundary grid nodes inside the group's free stretches.
    let inside_span = |side: Side, p: Point| {
        let t = side.offset(region, p);
        spans.iter().any(|s| s.0 == side && s.1 < t && t < s.2)
    };
    for (k, &p) in nodes.iter().enumerate().take(grid_nodes) {
        if midpoints_only {
            break;
        }
        let on = |s: Side| match s {
            Side::Bottom => p.y == 0.0,
            Side::Right => p.x == region.width,
            Side::Top => p.y == region.height,
            Side::Left => p.x == 0.0,
        };
        if on(a) && inside_span(a, p) && index.clear(p, p) {
            sources.push(k);
        }
        if on(b) && inside_span(b, p) && index.clear(p, p) {
            targets.push(k);
        }
    }
    let is_target: std::collections::HashSet<usize> = targets.iter().copied().collect();
    let mut parent = vec![usize::MAX; nodes.len()];
    let mut room_at = vec![f64::NAN; nodes.len()];
    let mut queue = VecDeque::new();
    for &s in &sources {
        if parent[s] == usize::MAX {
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
        let mut next: Vec<usize> = extra.get(&u).cloned().unwrap_or_default();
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
                    next.push(nj as usize * (nx + 1) + ni as usize);
                }
            }
        }
        for v in next {
            if parent[v] != usize::MAX {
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

/// Drops corners of the path while the shortcut stays clear.
fn shortcut(index: &DiskIndex, path: Vec<Point>) -> Vec<Point> {
    let mut out = vec![path[0]];
    let mut i = 0;
    while i + 1 < path.len() {
        let mut j = path.len() - 1;
        while j > i + 1 && !index.clear(path[i], path[j]) {
            j -= 1;
        }
        out.push(path[j]);
        i = j;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::splitmix;

    fn pts(list: &[(f64, f64)]) -> Vec<Point> {
        list.iter().map(|&(x, y)| Point::new(x, y)).collect()
    }

    /// The side pairs joined by free space on a `nx × ny` raster of pixel
    /// centres (4-connected flood fill): the independent check.
    fn raster(region: &Region, centres: &[Point], r: f64, nx: usize, ny: usize) -> Vec<[Side; 2]> {
        let (px, py) = (region.width / nx as f64, region.height / ny as f64);
        let free: Vec<bool> = (0..nx * ny)
            .map(|k| {
                let p = Point::new(((k % nx) as f64 + 0.5) * px, ((k / nx) as f64 + 0.5) * py);
                centres.iter().all(|c| c.distance(p) > r)
            })
            .collect();
        let mut label = vec![usize::MAX; nx * ny];
        let mut pairs = Vec::new();
        for seed in 0..nx * ny {
            if !free[seed] || label[seed] != usize::MAX {
                continue;
            }
            let mut mask = 0u8;
            let mut stack = vec![seed];
            label[seed] = seed;
            while let Some(k) = stack.pop() {
                let (i, j) = (k % nx, k / nx);
                if j == 0 {
                    mask |= Side::Bottom.bit();
                }
                if i == nx - 1 {
                    mask |= Side::Right.bit();
                }
                if j == ny - 1 {
                    mask |= Side::Top.bit();
                }
                if i == 0 {
                    mask |= Side::Left.bit();
                }
                let mut near = Vec::new();
                if i > 0 {
                    near.push(k - 1);
                }
                if i + 1 < nx {
                    near.push(k + 1);
                }
                if j > 0 {
                    near.push(k - nx);
                }
                if j + 1 < ny {
                    near.push(k + nx);
                }
                for n in near {
                    if free[n] && label[n] == usize::MAX {
                        label[n] = seed;
                        stack.push(n);
                    }
                }
            }
            for (i, &a) in Side::ALL.iter().enumerate() {
                for &b in &Side::ALL[i + 1..] {
                    if mask & a.bit() != 0 && mask & b.bit() != 0 && !pairs.contains(&[a, b]) {
                        pairs.push([a, b]);
                    }
                }
            }
        }
        pairs.sort();
        pairs
    }

    /// Every witness segment clears every disk, starts and ends on its sides.
    fn check_witness(region: &Region, centres: &[Point], r: f64, w: &Witness) {
        let on = |s: Side, p: [f64; 2]| {
            let q = Point::new(p[0], p[1]);
            (s.point(region, s.offset(region, q)).distance(q)) < 1e-9
        };
        assert!(
            on(w.from, w.path[0]),
            "{:?} starts off {:?}",
            w.path[0],
            w.from
        );
        assert!(on(w.to, *w.path.last().unwrap()), "ends off {:?}", w.to);
        for s in w.path.windows(2) {
            let (a, b) = (Point::new(s[0][0], s[0][1]), Point::new(s[1][0], s[1][1]));
            assert!(region.contains(a) && region.contains(b));
            for c in centres {
                assert!(
                    distance_to_segment(*c, a, b) > r,
                    "segment {a:?}–{b:?} enters {c:?}"
                );
            }
        }
    }

    #[test]
    fn random_disk_sets_agree_with_a_raster() {
        let region = Region::new(100.0, 80.0);
        let (nx, ny) = (200, 160);
        let margin = 3.0 * 0.5;
        let mut state = 5;
        let mut draw = |lo: f64, hi: f64| lo + (hi - lo) * splitmix(&mut state);
        let (mut compared, mut blocked) = (0, 0);
        while compared < 120 {
            let r = draw(8.0, 30.0);
            let centres: Vec<Point> = if compared % 2 == 0 {
                // Sparse: a few disks anywhere near the region.
                let n = 1 + (draw(0.0, 14.0) as usize);
                (0..n)
                    .map(|_| Point::new(draw(-15.0, 115.0), draw(-15.0, 95.0)))
                    .collect()
            } else {
                // Dense: a jittered lattice with some disks missing.
                let spacing = 1.4 * r;
                let mut list = Vec::new();
                for i in 0..=(100.0 / spacing) as usize + 1 {
                    for j in 0..=(80.0 / spacing) as usize + 1 {
                        let jx = draw(-0.3, 0.3) * r;
                        let jy = draw(-0.3, 0.3) * r;
                        if draw(0.0, 1.0) > 0.12 {
                            list.push(Point::new(i as f64 * spacing + jx, j as f64 * spacing + jy));
                        }
                    }
                }
                list
            };
            // Skip instances whose answer hinges on gaps thinner than the
            // raster: near-tangent pairs, sides or corners.
            let corners = [(0.0, 0.0), (100.0, 0.0), (100.0, 80.0), (0.0, 80.0)];
            let near = centres.iter().enumerate().any(|(i, c)| {
                centres[i + 1..]
                    .iter()
                    .any(|d| (c.distance(*d) - 2.0 * r).abs() < margin)
                    || [c.y, 100.0 - c.x, 80.0 - c.y, c.x]
                        .iter()
                        .any(|h| (h.abs() - r).abs() < margin)
                    || corners
                        .iter()
                        .any(|&(x, y)| (c.distance(Point::new(x, y)) - r).abs() < margin)
            });
            if near {
                continue;
            }
            compared += 1;
            let cert = certify(&region, &centres, r).unwrap();
            assert_eq!(
                cert.penetrations,
                raster(&region, &centres, r, nx, ny),
                "{centres:?} r={r}"
            );
            assert_eq!(cert.certified, cert.penetrations.is_empty());
            match &cert.witness {
                Some(w) => check_witness(&region, &centres, r, w),
                None => assert!(cert.certified, "no witness for {centres:?} r={r}"),
            }
            blocked += usize::from(cert.certified);
        }
        // The sample must exercise both answers.
        assert!(blocked > 5 && blocked < 115, "{blocked} of 120 certified");
    }

    #[test]
    fn a_wall_of_tangent_disks_blocks_top_to_bottom_only() {
        // Five disks of radius 10 at x = 10, 30, …, 90: consecutive ones
        // touch, the first touches the left side and the last the right.
        let region = Region::new(100.0, 100.0);
        let wall = pts(&[
            (10.0, 50.0),
            (30.0, 50.0),
            (50.0, 50.0),
            (70.0, 50.0),
            (90.0, 50.0),
        ]);
        let c = certify(&region, &wall, 10.0).unwrap();
        assert!(!c.penetrations.contains(&[Side::Bottom, Side::Top]));
        assert!(c.penetrations.contains(&[Side::Right, Side::Left]));
        assert_eq!(c.penetrations.len(), 5);
        // Parted by the least amount a double can: now top meets bottom.
        let mut parted = wall.clone();
        parted[2].x = 50.0f64.next_up();
        let c = certify(&region, &parted, 10.0).unwrap();
        assert!(c.penetrations.contains(&[Side::Bottom, Side::Top]));
    }

    #[test]
    fn a_disk_that_only_touches_the_side_still_closes_the_wall() {
        let region = Region::new(100.0, 100.0);
        let mut wall = pts(&[
            (10.0, 50.0),
            (30.0, 50.0),
            (50.0, 50.0),
            (70.0, 50.0),
            (90.0, 50.0),
        ]);
        assert!(
            !certify(&region, &wall, 10.0)
                .unwrap()
                .penetrations
                .contains(&[Side::Bottom, Side::Top])
        );
        // The last disk touches x = 100 at one point; move it off by an ulp.
        wall[4].x = 90.0f64.next_down();
        wall[3].x = 70.0f64.next_down();
        wall[2].x = 50.0f64.next_down();
        wall[1].x = 30.0f64.next_down();
        wall[0].x = 10.0f64.next_down();
        let c = certify(&region, &wall, 10.0).unwrap();
        assert!(
            c.penetrations.contains(&[Side::Bottom, Side::Top]),
            "{:?}",
            c.penetrations
        );
    }

    #[test]
    fn a_gap_exactly_at_the_corners() {
        // The 60 × 80 rectangle is inscribed in the circle of radius 50
        // about (30, 40): all four corners lie on the rim, so it is covered.
        let region = Region::new(60.0, 80.0);
        let centre = pts(&[(30.0, 40.0)]);
        let c = certify(&region, &centre, 50.0).unwrap();
        assert!(c.certified, "{c:?}");
        assert!(c.free_arcs.is_empty());
        // An ulp smaller and each corner is free: four corner-clipping paths.
        let c = certify(&region, &centre, 50.0f64.next_down()).unwrap();
        assert_eq!(
            c.penetrations,
            vec![
                [Side::Bottom, Side::Right],
                [Side::Bottom, Side::Left],
                [Side::Right, Side::Top],
                [Side::Top, Side::Left]
            ]
        );
        assert_eq!(c.free_arcs.len(), 4);
        assert!(c.free_arcs.iter().all(|a| a.sides.len() == 2));
    }

    #[test]
    fn a_disk_tangent_to_a_corner_from_outside_blocks_nothing() {
        let region = Region::new(50.0, 50.0);
        let c = certify(&region, &pts(&[(-3.0, -4.0)]), 5.0).unwrap();
        assert!(!c.certified);
        assert_eq!(c.boundary_components, 1);
        assert!(c.penetrations.contains(&[Side::Bottom, Side::Left]));
    }

    #[test]
    fn disks_joined_only_outside_the_region_do_not_block() {
        // Two disks poke into the left and right sides; a third, above the
        // region, joins them outside it. Top to bottom stays open.
        let region = Region::new(100.0, 100.0);
        let disks = pts(&[(-5.0, 110.0), (50.0, 135.0), (105.0, 110.0)]);
        let c = certify(&region, &disks, 30.0).unwrap();
        assert!(c.penetrations.contains(&[Side::Bottom, Side::Top]));
        assert_eq!(c.penetrations, raster(&region, &disks, 30.0, 200, 200));
    }

    #[test]
    fn bad_input_is_an_error() {
        let region = Region::new(10.0, 10.0);
        assert!(matches!(
            certify(&region, &pts(&[(f64::NAN, 1.0)]), 1.0),
            Err(CertificateError::NonFinite { index: 0, .. })
        ));
        assert!(matches!(
            certify(&region, &[], 0.0),
            Err(CertificateError::Range(_))
        ));
        assert!(matches!(
            certify(&Region::new(0.0, 1.0), &[], 1.0),
            Err(CertificateError::Region(..))
        ));
    }

    /// 10,000 disks at one point used to take the overlap search through
    /// 50 million pairs; coincident centres are now one disk.
    #[test]
    fn coincident_centres_are_one_disk() {
        let region = Region::new(100.0, 100.0);
        let many = vec![Point::new(50.0, 50.0); 10_000];
        let started = std::time::Instant::now();
        let c = certify(&region, &many, 80.0).unwrap();
        assert!(c.certified);
        assert_eq!(c.disks, 1);
        let c = certify(&region, &many, 30.0).unwrap();
        assert!(!c.certified && c.witness.is_some());
        assert!(started.elapsed().as_secs_f64() < 5.0);
    }

    #[test]
    fn no_disks_no_barrier() {
        let c = certify(&Region::new(10.0, 20.0), &[], 1.0).unwrap();
        assert_eq!(c.penetrations.len(), 6);
        assert_eq!(c.free_arcs.len(), 1);
        assert!(c.witness.is_some());
    }
}
