//! Layouts: the lines along which a region's barrier stands.
//!
//! # Why a tree reaching every corner is a reinforced barrier
//! A path that enters a region through one side and leaves through a
//! different side (the paper's I1, I2, I3) must cross any connected set
//! inside the region that touches every corner. Cut a polygon with `m`
//! sides by a tree `T` inside it that contains every corner: the region
//! minus `T` falls into `m` faces, face `k` bounded by side `k` and by the
//! path of `T` from corner `k + 1` back to corner `k`. Each face touches
//! one side only (its two corners belong to `T`), so a path avoiding `T`
//! stays in one face and leaves by the side it entered. When the sensing
//! disks cover `T`, no intruder crosses unseen. The paper's two diagonals
//! are such a tree (four spokes from the centre); shorter trees need fewer
//! UAVs.
//!
//! # The layouts
//! - [`LayoutKind::Diagonals`] — on a rectangle, the paper's `L1` (`S1 → T1`)
//!   and `L2` (`S2 → T2`), so that Algorithm 1 gives exactly the paper's
//!   positions; on another convex polygon, a star from the corners'
//!   centroid to every corner (refused where a spoke leaves the polygon).
//! - [`LayoutKind::Mst`] — the minimum spanning tree of the corners over
//!   the segments that stay inside the polygon (the visibility graph).
//! - [`LayoutKind::Steiner`] — a Steiner tree of the corners inside the
//!   polygon, never longer than the MST: `w + √3·h` on a `w × h` rectangle
//!   (closed form), the Steiner minimal tree of a convex polygon of up to
//!   [`steiner::EXACT_LIMIT`] corners (every full topology, each optimised),
//!   and beyond that a heuristic (Steiner points inserted into the MST where
//!   edges meet below 120°) whose ratio to the MST is reported.
//! - [`LayoutKind::Perimeter`] — every side: it also sees paths that leave
//!   by the side they entered.
//!
//! Each edge is walked from [`Edge::from`] to [`Edge::to`]: Algorithm 1
//! puts positions at `r, 2r, …` from `from` and always on `to`, never on
//! `from`. Trees are oriented away from a corner of degree one, so every
//! other node is some edge's `to`: junctions are shared positions.
//!
//! # Zones
//! A layout's faces are the zones of Greedy-Point-Movement: face `k` is
//! bounded by side `k` and the layout's path between its corners, and its
//! *pieces* (stretches of edges between nodes) are the positions it may
//! use. On a rectangle the faces are numbered as the paper's Fig. 4(b)
//! (top 1, left 2, bottom 3, right 4); otherwise face `k` is zone `k + 1`.

pub mod diagonals;
pub mod mst;
pub mod steiner;

use crate::barrier::edge::Edge;
use crate::barrier::region::Region;
use crate::geometry::polygon::ring_contains;
use crate::geometry::{Point, Segment};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Which layout: its name in files and on the command line is its
/// variant's, in lower case (`diagonals`, `mst`, `steiner`, `perimeter`).
///
/// # Examples
/// ```
/// use cofre::barrier::layout::LayoutKind;
/// use strum::VariantArray;
/// assert_eq!("steiner".parse::<LayoutKind>(), Ok(LayoutKind::Steiner));
/// assert_eq!(LayoutKind::Mst.name(), "mst");
/// assert_eq!(LayoutKind::VARIANTS.len(), 4);
/// ```
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    Hash,
    Serialize,
    Deserialize,
    strum::Display,
    strum::EnumString,
    strum::IntoStaticStr,
    strum::VariantArray,
)]
#[serde(rename_all = "lowercase")]
#[strum(serialize_all = "lowercase")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum LayoutKind {
    /// The paper's two diagonals (a star from the centroid on other convex
    /// polygons).
    #[default]
    Diagonals,
    /// The minimum spanning tree of the corners, inside the polygon.
    Mst,
    /// A Steiner tree of the corners, inside the polygon.
    Steiner,
    /// Every side.
    Perimeter,
}

impl LayoutKind {
    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// The layout a region gets when its file names none: `diagonals`
    /// where it can be built (the paper's, on every rectangle and convex
    /// polygon), else `steiner` (a concave polygon whose corners' centroid
    /// does not see every corner). Costs one visibility test per corner,
    /// `O(n²)` for `n` corners.
    ///
    /// # Examples
    /// ```
    /// use cofre::barrier::{layout::LayoutKind, region::Region};
    /// use cofre::geometry::Point;
    /// assert_eq!(LayoutKind::default_for(&Region::new(10.0, 5.0)), LayoutKind::Diagonals);
    /// let l = Region::from_corners("l", [(0., 0.), (6., 0.), (6., 2.), (2., 2.), (2., 6.), (0., 6.)]
    ///     .into_iter().map(|(x, y)| Point::new(x, y)).collect()).unwrap();
    /// assert_eq!(LayoutKind::default_for(&l), LayoutKind::Steiner);
    /// ```
    pub fn default_for(region: &Region) -> LayoutKind {
        if diagonals::edges(region).is_ok() {
            LayoutKind::Diagonals
        } else {
            LayoutKind::Steiner
        }
    }
}

/// A stretch of an edge between two nodes, as arc lengths from its `from`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    /// The edge (index into [`Layout::edges`]).
    pub edge: usize,
    /// Where the stretch starts.
    pub from: f64,
    /// Where it ends.
    pub to: f64,
}

/// A face of the region cut by the layout: a zone.
#[derive(Clone, Debug, PartialEq)]
pub struct Face {
    /// The zone's number (see the module docs).
    pub zone: usize,
    /// The side it touches (`None` for the perimeter layout's one face).
    pub side: Option<usize>,
    /// Its outline (closed, possibly with no area when the layout runs
    /// along the side).
    pub outline: Vec<Point>,
    /// The pieces of layout edges on its boundary.
    pub pieces: Vec<Piece>,
}

/// How good a layout is, as far as it is known.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quality {
    /// The total edge length.
    pub length: f64,
    /// The minimum spanning tree's length, for comparison: computed for
    /// the `mst` and `steiner` layouts, which need the tree; `None` for the
    /// others (see [`Layout::mst_length`]).
    pub mst_length: Option<f64>,
    /// True when the layout is proven the shortest of its kind (always for
    /// `mst`; for `steiner` on rectangles and convex polygons of up to
    /// [`steiner::EXACT_LIMIT`] corners).
    pub exact: bool,
}

/// A region's layout: its edges, its nodes, its faces.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Which layout.
    pub kind: LayoutKind,
    /// The edges, in the order Algorithm 1 walks them.
    pub edges: Vec<Edge>,
    /// Per edge, the arc lengths of the nodes on it (both ends, junctions
    /// and crossings), ascending.
    pub stops: Vec<Vec<f64>>,
    /// The faces, by zone number.
    pub faces: Vec<Face>,
    /// Length, and how it compares.
    pub quality: Quality,
}

/// Why a layout cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LayoutError {
    /// A spoke of the star from the centroid leaves the polygon.
    #[error(
        "layout `diagonals`: the spoke from the corners' centroid to corner {corner} leaves the polygon; use `mst` or `steiner`"
    )]
    SpokeOutside {
        /// The corner (0-based, counter-clockwise).
        corner: usize,
    },
}

impl Layout {
    /// Builds the layout `kind` of `region` (see the module docs).
    ///
    /// # Errors
    /// [`LayoutError::SpokeOutside`] for `diagonals` on a polygon whose
    /// centroid does not see every corner.
    ///
    /// # Examples
    /// ```
    /// use cofre::barrier::{layout::{Layout, LayoutKind}, region::Region};
    /// let region = Region::new(2000.0, 1000.0);
    /// let diagonals = Layout::build(&region, LayoutKind::Diagonals).unwrap();
    /// let steiner = Layout::build(&region, LayoutKind::Steiner).unwrap();
    /// // w + √3·h against two diagonals of √(w² + h²) each: 16.5% shorter.
    /// let saving = 1.0 - steiner.quality.length / diagonals.quality.length;
    /// assert!((saving - 0.165).abs() < 1e-3, "{saving}");
    /// assert_eq!(steiner.faces.len(), 4);
    /// ```
    pub fn build(region: &Region, kind: LayoutKind) -> Result<Layout, LayoutError> {
        let corners = region.corners();
        // The spanning tree only where it is needed: on a concave polygon of
        // many corners it is the costliest part of a layout.
        let mst = matches!(kind, LayoutKind::Mst | LayoutKind::Steiner).then(|| mst::tree(region));
        let mst_length = mst
            .as_ref()
            .map(|t| t.iter().map(|&(a, b)| a.distance(b)).sum());
        let (edges, exact) = match kind {
            LayoutKind::Diagonals => (diagonals::edges(region)?, false),
            LayoutKind::Mst => (
                orient_tree(corners, mst.as_deref().unwrap_or_default()),
                true,
            ),
            LayoutKind::Steiner => {
                let (tree, exact) = steiner::tree(region, mst.as_deref().unwrap_or_default());
                (orient_tree(corners, &tree), exact)
            }
            LayoutKind::Perimeter => (
                (0..corners.len())
                    .map(|k| {
                        let s = region.polygon().side(k);
                        Edge { from: s.a, to: s.b }
                    })
                    .collect(),
                false,
            ),
        };
        let length = edges.iter().map(Edge::length).sum();
        let (stops, graph) = node_graph(&edges);
        let faces = faces(region, kind, &graph);
        Ok(Layout {
            kind,
            edges,
            stops,
            faces,
            quality: Quality {
                length,
                mst_length,
                exact,
            },
        })
    }

    /// The minimum spanning tree's length of `region` (this layout's
    /// region), for comparison: the recorded one, or computed now.
    ///
    /// # Examples
    /// ```
    /// use cofre::barrier::{layout::{Layout, LayoutKind}, region::Region};
    /// let r = Region::new(3.0, 1.0);
    /// let l = Layout::build(&r, LayoutKind::Diagonals).unwrap();
    /// assert_eq!(l.quality.mst_length, None);
    /// assert_eq!(l.mst_length(&r), 5.0);
    /// ```
    pub fn mst_length(&self, region: &Region) -> f64 {
        self.quality
            .mst_length
            .unwrap_or_else(|| mst::tree(region).iter().map(|&(a, b)| a.distance(b)).sum())
    }

    /// The zones a point at arc `arc` of edge `edge` is related to: every
    /// face with a piece of that edge holding `arc` (within
    /// [`crate::barrier::edge::ARC_TOLERANCE`] of the edge's
    /// length), in zone order.
    pub fn zones_at(&self, edge: usize, arc: f64) -> Vec<usize> {
        let tol = crate::barrier::edge::ARC_TOLERANCE * self.edges[edge].length();
        self.faces
            .iter()
            .filter(|f| {
                f.pieces
                    .iter()
                    .any(|p| p.edge == edge && arc >= p.from - tol && arc <= p.to + tol)
            })
            .map(|f| f.zone)
            .collect()
    }

    /// The zone holding `p`: the lowest-numbered face whose closed outline
    /// contains it (exact), or `None` outside every face.
    pub fn zone_of(&self, p: Point) -> Option<usize> {
        self.faces
            .iter()
            .find(|f| ring_contains(&f.outline, p))
            .map(|f| f.zone)
    }
}

/// The index of `p` among `nodes` (exact equality), adding it when new.
fn node_id(nodes: &mut Vec<Point>, p: Point) -> usize {
    match nodes.iter().position(|&q| q == p) {
        Some(i) => i,
        None => {
            nodes.push(p);
            nodes.len() - 1
        }
    }
}

/// Orients tree edges away from a corner of degree one (the first such
/// corner), breadth first, each edge listed when reached.
fn orient_tree(corners: &[Point], tree: &[(Point, Point)]) -> Vec<Edge> {
    let mut nodes: Vec<Point> = Vec::new();
    let links: Vec<(usize, usize)> = tree
        .iter()
        .map(|&(a, b)| (node_id(&mut nodes, a), node_id(&mut nodes, b)))
        .collect();
    let mut adjacency = vec![Vec::new(); nodes.len()];
    for &(a, b) in &links {
        adjacency[a].push(b);
        adjacency[b].push(a);
    }
    let root = corners
        .iter()
        .filter_map(|c| nodes.iter().position(|q| q == c))
        .find(|&i| adjacency[i].len() == 1)
        .unwrap_or(0);
    let mut seen = vec![false; nodes.len()];
    let mut queue = VecDeque::from([root]);
    seen[root] = true;
    let mut edges = Vec::new();
    while let Some(u) = queue.pop_front() {
        for &v in &adjacency[u] {
            if !seen[v] {
                seen[v] = true;
                edges.push(Edge {
                    from: nodes[u],
                    to: nodes[v],
                });
                queue.push_back(v);
            }
        }
    }
    edges
}

/// The nodes of a set of edges and how pieces join them.
struct NodeGraph {
    nodes: Vec<Point>,
    /// (node a, node b, piece).
    pieces: Vec<(usize, usize, Piece)>,
}

/// Splits each edge at the nodes on it: its ends, other edges' ends lying
/// on it, and crossings of two edges (exact predicates; a crossing point is
/// taken as the midpoint when both edges pass through the other's midpoint,
/// as the paper's diagonals do, and computed otherwise).
fn node_graph(edges: &[Edge]) -> (Vec<Vec<f64>>, NodeGraph) {
    use crate::geometry::{SegmentRelation, point_on_segment, segment_relation};
    let mut nodes: Vec<Point> = Vec::new();
    let mut id = |p: Point| node_id(&mut nodes, p);
    let mut on_edge: Vec<Vec<(f64, usize)>> = vec![Vec::new(); edges.len()];
    for (e, edge) in edges.iter().enumerate() {
        on_edge[e].push((0.0, id(edge.from)));
        on_edge[e].push((edge.length(), id(edge.to)));
    }
    for i in 0..edges.len() {
        for j in 0..edges.len() {
            if i == j {
                continue;
            }
            let (s, t) = (edges[i].segment(), edges[j].segment());
            for end in [t.a, t.b] {
                if end != s.a && end != s.b && point_on_segment(end, &s) {
                    on_edge[i].push((s.a.distance(end), id(end)));
                }
            }
            if j > i && segment_relation(&s, &t) == SegmentRelation::ProperCrossing {
                let x = crossing(&s, &t);
                let k = id(x);
                // At a midpoint the arc is half the length, as Algorithm 1
                // measures `D/2`.
                let arc = |e: &Edge, seg: &Segment| {
                    if x == Point::new((seg.a.x + seg.b.x) / 2.0, (seg.a.y + seg.b.y) / 2.0) {
                        e.length() / 2.0
                    } else {
                        seg.a.distance(x)
                    }
                };
                on_edge[i].push((arc(&edges[i], &s), k));
                on_edge[j].push((arc(&edges[j], &t), k));
            }
        }
    }
    let mut stops = Vec::new();
    let mut pieces = Vec::new();
    for (e, list) in on_edge.iter_mut().enumerate() {
        list.sort_by(|a, b| a.0.total_cmp(&b.0));
        list.dedup_by(|a, b| a.1 == b.1);
        stops.push(list.iter().map(|s| s.0).collect());
        for w in list.windows(2) {
            pieces.push((
                w[0].1,
                w[1].1,
                Piece {
                    edge: e,
                    from: w[0].0,
                    to: w[1].0,
                },
            ));
        }
    }
    (stops, NodeGraph { nodes, pieces })
}

/// Where two properly crossing segments meet.
fn crossing(s: &Segment, t: &Segment) -> Point {
    let ms = Point::new((s.a.x + s.b.x) / 2.0, (s.a.y + s.b.y) / 2.0);
    let mt = Point::new((t.a.x + t.b.x) / 2.0, (t.a.y + t.b.y) / 2.0);
    if ms == mt {
        return ms; // the paper's diagonals: the centre, exactly
    }
    let (d1, d2) = (
        (s.b.x - s.a.x, s.b.y - s.a.y),
        (t.b.x - t.a.x, t.b.y - t.a.y),
    );
    let den = d1.0 * d2.1 - d1.1 * d2.0;
    let u = ((t.a.x - s.a.x) * d2.1 - (t.a.y - s.a.y) * d2.0) / den;
    s.a.lerp(s.b, u)
}

/// The faces of `region` cut by the layout (see the module docs).
fn faces(region: &Region, kind: LayoutKind, graph: &NodeGraph) -> Vec<Face> {
    let corners = region.corners();
    let m = corners.len();
    if kind == LayoutKind::Perimeter {
        return vec![Face {
            zone: 1,
            side: None,
            outline: corners.to_vec(),
            pieces: graph.pieces.iter().map(|p| p.2).collect(),
        }];
    }
    let mut adjacency = vec![Vec::new(); graph.nodes.len()];
    for (k, &(a, b, _)) in graph.pieces.iter().enumerate() {
        adjacency[a].push((b, k));
        adjacency[b].push((a, k));
    }
    let node_of = |p: Point| graph.nodes.iter().position(|&q| q == p);
    // The path of pieces between two nodes (breadth first; a tree has one).
    let path = |from: usize, to: usize| -> Option<(Vec<usize>, Vec<usize>)> {
        let mut previous = vec![None; graph.nodes.len()];
        let mut seen = vec![false; graph.nodes.len()];
        seen[from] = true;
        let mut queue = VecDeque::from([from]);
        while let Some(u) = queue.pop_front() {
            if u == to {
                let (mut nodes, mut pieces) = (vec![to], Vec::new());
                let mut v = to;
                while let Some((w, k)) = previous[v] {
                    pieces.push(k);
                    nodes.push(w);
                    v = w;
                }
                nodes.reverse();
                return Some((nodes, pieces));
            }
            for &(w, k) in &adjacency[u] {
                if !seen[w] {
                    seen[w] = true;
                    previous[w] = Some((u, k));
                    queue.push_back(w);
                }
            }
        }
        None
    };
    let first_zone_side = if region.is_rectangle() { 2 } else { 0 };
    let mut faces: Vec<Face> = (0..m)
        .filter_map(|k| {
            let (a, b) = (node_of(corners[k])?, node_of(corners[(k + 1) % m])?);
            let (nodes, pieces) = path(b, a)?;
            let mut outline = vec![corners[k]];
            outline.extend(nodes.iter().map(|&i| graph.nodes[i]));
            outline.pop(); // back at corner k
            Some(Face {
                zone: (k + m - first_zone_side) % m + 1,
                side: Some(k),
                outline,
                pieces: pieces.iter().map(|&i| graph.pieces[i].2).collect(),
            })
        })
        .collect();
    faces.sort_by_key(|f| f.zone);
    faces
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::barrier::region::Region;
    use strum::VariantArray;

    #[test]
    fn the_paper_diagonals_give_the_paper_zones() {
        let region = Region::new(1000.0, 600.0);
        let layout = Layout::build(&region, LayoutKind::Diagonals).unwrap();
        assert_eq!(layout.edges.len(), 2);
        assert_eq!(layout.faces.len(), 4);
        let d = region.diagonal_length().unwrap();
        // Zone 1 (top) holds the first half of L1 and the second half of L2.
        let top = &layout.faces[0];
        assert_eq!(top.side, Some(2));
        let halves: Vec<(usize, bool)> = top
            .pieces
            .iter()
            .map(|p| (p.edge, p.from < d / 4.0))
            .collect();
        assert!(halves.contains(&(0, true)) && halves.contains(&(1, false)));
        assert_eq!(layout.zones_at(0, d / 2.0), vec![1, 2, 3, 4]);
        assert_eq!(layout.zone_of(Point::new(500.0, 590.0)), Some(1));
        assert_eq!(layout.zone_of(Point::new(10.0, 300.0)), Some(2));
        assert_eq!(layout.zone_of(Point::new(500.0, 10.0)), Some(3));
        assert_eq!(layout.zone_of(Point::new(990.0, 300.0)), Some(4));
    }

    #[test]
    fn every_layout_of_a_rectangle_reaches_every_corner() {
        let region = Region::new(800.0, 500.0);
        for kind in LayoutKind::VARIANTS.iter().copied() {
            let layout = Layout::build(&region, kind).unwrap();
            let ends: Vec<Point> = layout.edges.iter().flat_map(|e| [e.from, e.to]).collect();
            for c in region.corners() {
                assert!(ends.contains(c), "{kind}: corner {c:?}");
            }
            for e in &layout.edges {
                assert!(region.polygon().contains_segment(e.from, e.to), "{kind}");
            }
        }
        let l = |k| Layout::build(&region, k).unwrap().quality.length;
        assert!((l(LayoutKind::Steiner) - (800.0 + 3f64.sqrt() * 500.0)).abs() < 1e-9);
        assert!(l(LayoutKind::Steiner) <= l(LayoutKind::Mst));
        assert_eq!(l(LayoutKind::Mst), 500.0 + 800.0 + 500.0);
        assert_eq!(l(LayoutKind::Perimeter), 2600.0);
    }
}
