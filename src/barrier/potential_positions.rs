//! Potential-Positions (the paper's Algorithm 1) along every edge of every
//! region's layout, with the merge of positions too close to host two UAVs.
//!
//! Along each edge from its `from` end toward its `to` end, positions are
//! placed at arc lengths `r, 2r, 3r, …` while the distance left to `to` is
//! greater than `r`; then `to` itself. `from` is never a position of its
//! edge, `to` always is. On a rectangle with the `diagonals` layout the
//! edges are the paper's `L1` (`S1 → T1`) and `L2` (`S2 → T2`): this is
//! Algorithm 1 exactly, with its numbering. On a tree layout, edges leave a
//! corner of degree one, so every junction is the `to` of some edge (a
//! shared position) and every corner lies within `r` of a position; along
//! every edge consecutive positions are at most `r` apart, so the disks of
//! radius `r` cover the whole layout.
//!
//! Two positions closer than the safety distance (or coincident) cannot
//! both host a UAV (closer than `d · (1 − 10⁻⁹)`: see [`MERGE_TOLERANCE`]),
//! so the later one (regions in order, edges in order, each from `from` to
//! `to`) is merged into the earlier: the kept position records every edge
//! and every zone either original was related to. Positions are numbered
//! `p1, p2, …` consecutively over the kept ones, across all regions.
//!
//! A merge moves a point by up to the safety distance, which can leave the
//! stretch it covered (its edge's `from` corner above all) more than `r`
//! from every position. So after the merge, on every edge that had one,
//! each stretch no position covers is filled by new positions on the edge,
//! each within `r` of the stretch's start and at least the safety distance
//! from every position (numbered after the others; a stretch with no such
//! place stays uncovered, and `verify` says so). Without a merge nothing is
//! added: the paper's rectangles keep Algorithm 1's positions exactly.
//!
//! # Tolerances
//! Arc-length tests are made on `L/r` and on the arcs of an edge's nodes
//! with a relative tolerance of [`ARC_TOLERANCE`], so that an edge that is
//! an exact multiple of `r` in decimal (`D = 500`, `r = 100`) is treated as
//! one even when `hypot` rounds.

use crate::barrier::Terrain;
use crate::barrier::coverage::edge_gaps;
use crate::barrier::edge::{ARC_TOLERANCE, Edge};
use crate::geometry::Point;
use crate::geometry::point_grid::PointGrid;

/// Relative tolerance of the merge: positions closer than
/// `safety_distance · (1 − MERGE_TOLERANCE)` are merged, so that positions
/// exactly `d` apart in real numbers, a hair closer in floating point, stay
/// apart (with `r = d`, consecutive positions are `d` apart).
pub const MERGE_TOLERANCE: f64 = 1e-9;

/// Where a potential position was generated: which region, which edge,
/// how far along it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Origin {
    /// The region (index into the field's sites).
    pub region: usize,
    /// The edge (index into the region's layout edges; files number it
    /// from 1).
    pub edge: usize,
    /// Arc length from the edge's `from` end, in metres.
    pub arc_length: f64,
}

/// A kept potential position.
#[derive(Clone, Debug, PartialEq)]
pub struct PotentialPosition {
    /// Where a UAV hovers.
    pub point: Point,
    /// The generated points merged here, the kept one first.
    pub origins: Vec<Origin>,
    /// The global zones (see [`Terrain::zone_index`]) this position is
    /// related to, ascending.
    pub zones: Vec<usize>,
}

impl PotentialPosition {
    /// The region of the kept point.
    pub fn region(&self) -> usize {
        self.origins[0].region
    }

    /// The edges (1-based numbers) of its region this position serves, in
    /// order, without repeats. On the paper's layout: 1 for `L1`, 2 for
    /// `L2`.
    pub fn barriers(&self) -> Vec<usize> {
        let region = self.region();
        let mut b: Vec<usize> = self
            .origins
            .iter()
            .filter(|o| o.region == region)
            .map(|o| o.edge + 1)
            .collect();
        b.sort();
        b.dedup();
        b
    }

    /// True when the position is related to global zone `zone`.
    pub fn serves_zone(&self, zone: usize) -> bool {
        self.zones.binary_search(&zone).is_ok()
    }
}

/// The file name of the position with 0-based index `index`: `p1`, `p2`, …
pub fn position_id(index: usize) -> String {
    format!("p{}", index + 1)
}

/// How many points Algorithm 1 places on one line of length `diagonal` with
/// range `r`, `T` included, before any merge.
///
/// # Examples
/// ```
/// use cofre::barrier::potential_positions::points_per_line;
/// assert_eq!(points_per_line(500.0, 100.0), 5); // 100, 200, 300, 400, T
/// assert_eq!(points_per_line(1000.0 * 2f64.sqrt(), 180.0), 8); // Fig. 4(a)
/// assert_eq!(points_per_line(50.0, 100.0), 1); // T alone
/// ```
pub fn points_per_line(diagonal: f64, r: f64) -> usize {
    // Interior points k·r with D − k·r > r, i.e. k < D/r − 1.
    let q = diagonal / r - 1.0;
    let interior = if q <= ARC_TOLERANCE * (q.abs() + 1.0) {
        0.0
    } else {
        // Smallest k with k >= q, with q within tolerance of an integer snapped.
        let k = q.round();
        if (q - k).abs() <= ARC_TOLERANCE * q.abs().max(1.0) {
            k
        } else {
            q.ceil()
        }
    };
    // Saturating: an absurd count (r tiny against D) must not wrap to 0;
    // validation refuses it against the position limit.
    (interior as usize).saturating_add(1)
}

/// How many positions Algorithm 1 places on a field with range `r`
/// before any merge (saturating).
pub fn position_count(terrain: &Terrain, r: f64) -> usize {
    count_spaced(terrain, &Spacing::uniform(r))
}

/// [`position_count`] with each edge spaced as `spacing` says.
fn count_spaced(terrain: &Terrain, spacing: &Spacing) -> usize {
    terrain.sites.iter().enumerate().fold(0usize, |n, (k, s)| {
        s.layout.edges.iter().enumerate().fold(n, |n, (e, edge)| {
            n.saturating_add(points_per_line(edge.length(), spacing.of(k, e)))
        })
    })
}

impl From<f64> for Spacing {
    fn from(r: f64) -> Spacing {
        Spacing::uniform(r)
    }
}

impl From<&Spacing> for Spacing {
    fn from(s: &Spacing) -> Spacing {
        s.clone()
    }
}

/// How far apart Algorithm 1 places positions, edge by edge: one spacing
/// for every edge (the paper's `r`), or for a fleet of mixed ranges some
/// edges at another of its ranges ([`crate::solvers::mixed_ranges`]).
///
/// # Examples
/// ```
/// use cofre::barrier::potential_positions::Spacing;
/// let s = Spacing::uniform(180.0).with_edge(0, 1, 250.0);
/// assert_eq!((s.of(0, 0), s.of(0, 1)), (180.0, 250.0));
/// assert!(!s.is_uniform());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Spacing {
    /// The spacing of every edge not listed in `edges`.
    pub base: f64,
    /// `(region, edge, spacing)` (0-based indices), ascending by edge (it
    /// is bisected), each edge once, none equal to `base`.
    pub edges: Vec<(usize, usize, f64)>,
}

impl Spacing {
    /// Every edge `r` apart.
    pub fn uniform(r: f64) -> Spacing {
        Spacing {
            base: r,
            edges: Vec::new(),
        }
    }

    /// This spacing with edge `edge` of region `region` spaced `r` apart.
    pub fn with_edge(mut self, region: usize, edge: usize, r: f64) -> Spacing {
        self.edges.retain(|&(k, e, _)| (k, e) != (region, edge));
        if r != self.base {
            self.edges.push((region, edge, r));
            self.edges.sort_by_key(|a| (a.0, a.1));
        }
        self
    }

    /// The spacing of edge `edge` of region `region`.
    pub fn of(&self, region: usize, edge: usize) -> f64 {
        self.edges
            .binary_search_by_key(&(region, edge), |&(k, e, _)| (k, e))
            .map_or(self.base, |i| self.edges[i].2)
    }

    /// True when every edge has the base spacing.
    pub fn is_uniform(&self) -> bool {
        self.edges.is_empty()
    }

    /// The least range a UAV standing on `p` needs: the largest spacing of
    /// the edges it serves (its neighbours along each stand that far off).
    pub fn need(&self, p: &PotentialPosition) -> f64 {
        p.origins
            .iter()
            .map(|o| self.of(o.region, o.edge))
            .fold(0.0, f64::max)
    }
}

/// Algorithm 1 with merging over every layout edge of `terrain`: the kept
/// potential positions, in numbering order (see the module docs), spaced
/// as `spacing` says: one spacing `r` for every edge (an `f64`: the
/// paper's), or edge by edge ([`Spacing`]).
///
/// Runs in `O(n)` expected time for `n` generated points (a hash grid finds
/// merge partners).
///
/// # Panics
/// When a spacing is not finite and positive; the scenario validation
/// rejects such input first (and counts the positions against the limit).
///
/// # Examples
/// ```
/// use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
/// use cofre::barrier::potential_positions::{Spacing, potential_positions};
/// // The paper's Fig. 4(a): eight positions per diagonal, sixteen in all.
/// let terrain = Terrain::single(Region::new(1000.0, 1000.0), LayoutKind::Diagonals).unwrap();
/// assert_eq!(potential_positions(&terrain, 180.0, 3.0).len(), 16);
/// // L1 every 180 m (8 positions), L2 every 250 m (6).
/// let p = potential_positions(&terrain, Spacing::uniform(180.0).with_edge(0, 1, 250.0), 3.0);
/// assert_eq!(p.len(), 14);
/// ```
pub fn potential_positions(
    terrain: &Terrain,
    spacing: impl Into<Spacing>,
    safety_distance: f64,
) -> Vec<PotentialPosition> {
    let spacing = &spacing.into();
    let ok = |r: f64| r.is_finite() && r > 0.0;
    assert!(
        ok(spacing.base) && spacing.edges.iter().all(|e| ok(e.2)),
        "sensing range must be finite and positive"
    );
    let count = count_spaced(terrain, spacing);
    let mut kept: Vec<PotentialPosition> = Vec::with_capacity(count.min(1 << 20));
    let least = spacing
        .edges
        .iter()
        .map(|e| e.2)
        .fold(spacing.base, f64::min);
    let cell = if safety_distance > 0.0 {
        safety_distance
    } else {
        least
    };
    let mut grid = PointGrid::new(cell);
    let merge_below = safety_distance * (1.0 - MERGE_TOLERANCE);
    // (region, edge, kept position) of every generated point, in order.
    let mut chains: Vec<(usize, usize, usize)> = Vec::with_capacity(count.min(1 << 20));
    for (region, site) in terrain.sites.iter().enumerate() {
        for (edge, e) in site.layout.edges.iter().enumerate() {
            let length = e.length();
            let r = spacing.of(region, edge);
            let per_line = points_per_line(length, r);
            for k in 1..=per_line {
                let (point, arc_length) = if k == per_line {
                    (e.to, length)
                } else {
                    let arc = k as f64 * r;
                    (e.point_at(arc), arc)
                };
                let origin = Origin {
                    region,
                    edge,
                    arc_length,
                };
                let zones = zones_at(terrain, region, edge, arc_length);
                let partner = grid
                    .near(point, cell)
                    .filter(|&i| {
                        let d = kept[i].point.distance(point);
                        d < merge_below || d == 0.0
                    })
                    .min();
                chains.push((region, edge, partner.unwrap_or(kept.len())));
                match partner {
                    Some(i) => {
                        kept[i].origins.push(origin);
                        let mut all = std::mem::take(&mut kept[i].zones);
                        all.extend(zones);
                        all.sort_unstable();
                        all.dedup();
                        kept[i].zones = all;
                    }
                    None => {
                        grid.insert(kept.len(), point);
                        kept.push(PotentialPosition {
                            point,
                            origins: vec![origin],
                            zones,
                        });
                    }
                }
            }
        }
    }
    fill_gaps(
        terrain,
        spacing,
        merge_below,
        &mut grid,
        cell,
        &chains,
        &mut kept,
    );
    kept
}

/// Covers what the merge uncovered. A point merged into a position up to
/// the safety distance away can leave the stretch it covered, the `from`
/// corner of its edge above all, more than `r` from every position (a
/// hexagon with a side shorter than the safety distance, its two corners'
/// first points merged). Each edge's stretches left uncovered by every
/// position within reach are filled, one position at a time, at the arc
/// farthest along (within `r` of the gap's start) that is at least the
/// safety distance from every position; a gap with no such arc stays
/// (`verify` reports it), and the next is tried. Edges without a merge are
/// skipped: Algorithm 1 leaves no gap.
fn fill_gaps(
    terrain: &Terrain,
    spacing: &Spacing,
    merge_below: f64,
    grid: &mut PointGrid,
    cell: f64,
    chains: &[(usize, usize, usize)],
    kept: &mut Vec<PotentialPosition>,
) {
    let mut start = 0;
    while start < chains.len() {
        let (region, edge, _) = chains[start];
        let end = start
            + chains[start..]
                .iter()
                .take_while(|c| (c.0, c.1) == (region, edge))
                .count();
        let chain: Vec<usize> = chains[start..end].iter().map(|c| c.2).collect();
        start = end;
        let merged = chain
            .iter()
            .any(|&i| kept[i].origins[0].region != region || kept[i].origins[0].edge != edge);
        if !merged {
            continue;
        }
        let site = &terrain.sites[region];
        let e = &site.layout.edges[edge];
        let (length, r) = (e.length(), spacing.of(region, edge));
        let mut centres: Vec<Point> = chain.iter().map(|&i| kept[i].point).collect();
        // Gaps ending at or before `passed` had no free place: the next.
        let mut passed = f64::NEG_INFINITY;
        for _ in 0..4 * (chain.len() + 2) {
            let gaps = uncovered(e, &centres, r, spacing, grid, kept);
            let Some(&(g0, g1)) = gaps.iter().find(|g| g.1 > passed) else {
                break;
            };
            // Candidates from g0 + r back to g0 − r: the first far enough
            // from every position.
            let found = (0..=16).find_map(|j| {
                let arc = (g0 + r - j as f64 * r / 8.0).clamp(0.0, length);
                let point = e.point_at(arc);
                let crowded = grid
                    .near(point, cell)
                    .any(|i| kept[i].point.distance(point) < merge_below);
                (!crowded && (arc - g0).abs() <= r).then_some((arc, point))
            });
            let Some((arc, point)) = found else {
                passed = g1;
                continue;
            };
            grid.insert(kept.len(), point);
            centres.push(point);
            kept.push(PotentialPosition {
                point,
                origins: vec![Origin {
                    region,
                    edge,
                    arc_length: arc,
                }],
                zones: zones_at(terrain, region, edge, arc),
            });
        }
    }
}

/// The field's zones (numbered across regions) of the point at `arc` on an
/// edge of region `region`.
fn zones_at(terrain: &Terrain, region: usize, edge: usize, arc: f64) -> Vec<usize> {
    terrain.sites[region]
        .layout
        .zones_at(edge, arc)
        .into_iter()
        .map(|z| terrain.zone_index(region, z))
        .collect()
}

/// The stretches of `e` that no position covers with radius `r`: first
/// against `centres` (the edge's own), then each such stretch against every
/// position within reach of it.
///
/// A neighbour covers with its own need ([`Spacing::need`]: the largest
/// spacing of the edges it serves, which its UAV sees at least), not with
/// `r`: under mixed spacings a neighbour on a shorter-spaced edge holds a
/// UAV that may see less than `r`.
fn uncovered(
    e: &Edge,
    centres: &[Point],
    r: f64,
    spacing: &Spacing,
    grid: &PointGrid,
    kept: &[PotentialPosition],
) -> Vec<(f64, f64)> {
    let reach = spacing
        .edges
        .iter()
        .map(|e| e.2)
        .fold(spacing.base, f64::max);
    edge_gaps(e, centres, r)
        .into_iter()
        .flat_map(|(a, b)| {
            let (pa, pb) = (e.point_at(a), e.point_at(b));
            let (near, radii): (Vec<Point>, Vec<f64>) = grid
                .near_segment(pa, pb, reach)
                .map(|i| (kept[i].point, spacing.need(&kept[i])))
                .unzip();
            let piece = Edge { from: pa, to: pb };
            edge_gaps(&piece, &near, radii.as_slice())
                .into_iter()
                .map(move |(x, y)| (a + x, a + y))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::barrier::layout::LayoutKind;
    use crate::barrier::region::Region;
    use strum::VariantArray;

    fn terrain(w: f64, h: f64) -> Terrain {
        Terrain::single(Region::new(w, h), LayoutKind::Diagonals).unwrap()
    }

    fn paper(w: f64, h: f64, r: f64, d: f64) -> Vec<PotentialPosition> {
        potential_positions(&terrain(w, h), r, d)
    }

    /// Zones 0..4 are the paper's zones 1..4 (top, left, bottom, right).
    const TOP: usize = 0;

    #[test]
    fn paper_fig4_square() {
        let p = paper(1000.0, 1000.0, 180.0, 3.0);
        assert_eq!(p.len(), 16);
        // p1 is r from S1 along L1, p8 is T1, p9 is r from S2, p16 is T2.
        let step = 180.0 / 2f64.sqrt();
        assert!(
            (p[0].point.x - step).abs() < 1e-9 && (p[0].point.y - (1000.0 - step)).abs() < 1e-9
        );
        assert_eq!(p[7].point, Point::new(1000.0, 0.0));
        assert_eq!(p[15].point, Point::new(1000.0, 1000.0));
        assert!(p.iter().all(|q| q.origins.len() == 1));
        // D/2 = 707.1 lies between 4r = 720 and 3r = 540: p1..p3 on the
        // first half, p4.. on the second.
        // Fig. 4(b) lists p1–p4 and p13–p16 for zone 1, four per line; by arc
        // length p4 (arc 720) lies just past D/2 = 707.1, so the half rule
        // gives zone 1 p1–p3 on L1 and p12–p16 (arcs 720 … D) on L2.
        let zone1: Vec<usize> = (0..16)
            .filter(|&i| p[i].serves_zone(TOP))
            .map(|i| i + 1)
            .collect();
        assert_eq!(zone1, vec![1, 2, 3, 12, 13, 14, 15, 16]);
        assert_eq!(p[2].zones, vec![0, 1]);
        assert_eq!(p[3].zones, vec![2, 3]);
    }

    #[test]
    fn exact_multiple_counts_t_once() {
        // 300 × 400: D = 500 exactly; r = 100 gives 100, 200, 300, 400 and T.
        let p = paper(300.0, 400.0, 100.0, 3.0);
        assert_eq!(p.len(), 10);
        let arcs: Vec<f64> = p[..5].iter().map(|q| q.origins[0].arc_length).collect();
        assert_eq!(arcs, vec![100.0, 200.0, 300.0, 400.0, 500.0]);
    }

    #[test]
    fn centre_merge_when_half_diagonal_is_a_multiple_of_r() {
        // D = 500, r = 125: both lines put a point at arc 250, the centre.
        let p = paper(300.0, 400.0, 125.0, 3.0);
        // 4 per line (125, 250, 375, T), centre shared: 7 kept.
        assert_eq!(p.len(), 7);
        let centre = &p[1];
        assert_eq!(centre.point, Point::new(150.0, 200.0));
        assert_eq!(centre.barriers(), vec![1, 2]);
        assert_eq!(centre.origins.len(), 2);
        assert_eq!(centre.zones, vec![0, 1, 2, 3]);
        // Numbering continues over the kept positions: L2's points are p5..p7.
        assert_eq!(p[4].origins[0].edge, 1);
        assert_eq!(p[4].origins[0].arc_length, 125.0);
        assert_eq!(p[5].origins[0].arc_length, 375.0);
    }

    #[test]
    fn near_centre_points_merge_within_safety_distance() {
        // Points of L1 and L2 near the centre but not on it merge when closer
        // than the safety distance, and not otherwise.
        let d = 1000.0f64.hypot(1000.0);
        let r = d / 2.0 - 0.5; // first point 0.5 m short of the centre on both lines
        // The two points are 0.5·√2 ≈ 0.707 m apart.
        // (Each line also ends with a 1 m step to T, which neither value merges.)
        let merged = paper(1000.0, 1000.0, r, 0.9);
        assert_eq!(paper(1000.0, 1000.0, r, 0.5).len(), 6);
        // Merged, L2's first point no longer reaches its corner S2 (it is
        // r + 0.35 m from L1's point): a position fills the stretch, within
        // r of S2 and numbered last.
        assert_eq!(merged.len(), 6);
        let fill = &merged[5];
        assert_eq!(fill.origins.len(), 1);
        assert_eq!(fill.origins[0].edge, 1);
        assert!(fill.origins[0].arc_length <= r);
        assert!(
            merged[..5]
                .iter()
                .all(|p| p.point.distance(fill.point) >= 0.9)
        );
    }

    #[test]
    fn rectangle_and_last_short_step() {
        // 400 × 300 (D = 500), r = 120: 120, 240, 360, 480 (20 m left ≤ r), T.
        let p = paper(400.0, 300.0, 120.0, 3.0);
        assert_eq!(p.len(), 10);
        assert_eq!(p[4].point, Point::new(400.0, 0.0));
        // A last step shorter than the safety distance merges T into the point before.
        // r = 124: 124, 248, 372, 496, then T 4 m on, merged into 496. And
        // arc 248 on both lines lies 2 m short of the centre; the two points
        // are 2.4 m apart, also closer than 5: L2's merges into L1's.
        let p = paper(400.0, 300.0, 124.0, 5.0);
        assert_eq!(p.len(), 7);
        assert_eq!(p[3].origins.len(), 2);
        assert_eq!(p[3].origins[1].arc_length, 500.0);
        assert_eq!(p[1].barriers(), vec![1, 2]);
        assert!((p[1].point.distance(Point::new(200.0, 150.0)) - 2.0).abs() < 1e-9);
    }

    /// With `r` equal to the safety distance, consecutive positions are
    /// `d` apart in real numbers but often a hair closer in floating point;
    /// an exact `< d` merge dropped them (642 of 940 positions were kept on
    /// a 1000 m square with r = d = 3 m).
    #[test]
    fn range_equal_to_the_safety_distance_keeps_every_position() {
        let p = paper(1000.0, 1000.0, 3.0, 3.0);
        let per_line = points_per_line(1000.0f64.hypot(1000.0), 3.0);
        assert_eq!(per_line, 472);
        assert_eq!(p.len(), 940, "{} positions", p.len());
        for (i, a) in p.iter().enumerate() {
            for b in &p[i + 1..] {
                assert!(a.point.distance(b.point) >= 3.0 * (1.0 - 1e-9));
            }
        }
    }

    /// A range so small against the diagonal that the count does not fit
    /// a machine integer: it saturates instead of wrapping to zero.
    #[test]
    fn absurd_counts_saturate() {
        assert_eq!(points_per_line(1414.2, 1e-17), usize::MAX);
        assert_eq!(position_count(&terrain(1000.0, 1000.0), 1e-300), usize::MAX);
    }

    #[test]
    fn range_larger_than_diagonal_gives_the_corners() {
        let p = paper(30.0, 40.0, 80.0, 3.0);
        assert_eq!(p.len(), 2);
        assert_eq!(p[0].point, Point::new(30.0, 0.0));
        assert_eq!(p[1].point, Point::new(30.0, 40.0));
        // Range exactly the diagonal: still only T.
        assert_eq!(paper(30.0, 40.0, 50.0, 3.0).len(), 2);
    }

    /// On any layout, consecutive positions along an edge are at most `r`
    /// apart, the edge's end is a position and every corner is within `r`.
    #[test]
    fn every_layout_is_sampled_every_r() {
        let region = Region::from_corners(
            "p",
            vec![
                Point::new(0.0, 0.0),
                Point::new(900.0, 100.0),
                Point::new(1000.0, 700.0),
                Point::new(400.0, 1000.0),
                Point::new(-100.0, 600.0),
            ],
        )
        .unwrap();
        for kind in LayoutKind::VARIANTS.iter().copied() {
            let terrain = Terrain::single(region.clone(), kind).unwrap();
            let r = 97.0;
            let p = potential_positions(&terrain, r, 0.0);
            for c in region.corners() {
                assert!(
                    p.iter().any(|q| q.point.distance(*c) <= r * (1.0 + 1e-9)),
                    "{kind}: corner {c:?}"
                );
            }
            for (e, edge) in terrain.sites[0].layout.edges.iter().enumerate() {
                let mut arcs: Vec<f64> = p
                    .iter()
                    .flat_map(|q| &q.origins)
                    .filter(|o| o.edge == e)
                    .map(|o| o.arc_length)
                    .collect();
                arcs.insert(0, 0.0);
                arcs.sort_by(f64::total_cmp);
                assert_eq!(*arcs.last().unwrap(), edge.length());
                assert!(arcs.windows(2).all(|w| w[1] - w[0] <= r * (1.0 + 1e-9)));
            }
        }
    }

    /// The review's case: a spoke 50.0022 m long spaced at 50 m, its end
    /// merged into a position of a 30 m edge. The gap fill took the 30 m
    /// neighbour as seeing 50 m and left the corner 2.2 mm uncovered.
    #[test]
    fn mixed_spacings_cover_every_edge_with_each_positions_need() {
        let corners = vec![
            Point::new(70.0022, 35.0),
            Point::new(-50.0022, 0.0),
            Point::new(-20.0, -35.0),
        ];
        let region = Region::from_corners("tri", corners).unwrap();
        let terrain = Terrain::single(region, LayoutKind::Diagonals).unwrap();
        let spoke = (0..3)
            .find(|&e| (terrain.sites[0].layout.edges[e].length() - 50.0022).abs() < 1e-3)
            .unwrap();
        let spacing = Spacing::uniform(30.0).with_edge(0, spoke, 50.0);
        assert_covered(&terrain, &spacing, 3.0);
    }

    /// Every edge covered by the disks of the kept positions, each of the
    /// radius its UAV is guaranteed to see ([`Spacing::need`]).
    fn assert_covered(terrain: &Terrain, spacing: &Spacing, safety: f64) {
        let p = potential_positions(terrain, spacing.clone(), safety);
        let centres: Vec<Point> = p.iter().map(|q| q.point).collect();
        let needs: Vec<f64> = p.iter().map(|q| spacing.need(q)).collect();
        for (k, site) in terrain.sites.iter().enumerate() {
            for (e, edge) in site.layout.edges.iter().enumerate() {
                let gaps = edge_gaps(edge, &centres, &needs);
                assert!(
                    gaps.is_empty(),
                    "region {k} edge {e}: {gaps:?} ({spacing:?})"
                );
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(200))]
        /// Random triangles and quadrilaterals, each edge spaced at one of
        /// two ranges: the gap fill leaves no stretch uncovered.
        #[test]
        fn random_mixed_spacings_leave_no_gap(
            corners in proptest::collection::vec((-150.0f64..150.0, -150.0f64..150.0), 3..=4),
            base in 20.0f64..60.0,
            factor in 1.2f64..2.5,
            long in proptest::collection::vec(proptest::bool::ANY, 8),
            kind in proptest::sample::select(LayoutKind::VARIANTS.to_vec()),
        ) {
            let corners: Vec<Point> = corners.into_iter().map(|(x, y)| Point::new(x, y)).collect();
            let Ok(region) = Region::from_corners("p", corners) else { return Ok(()) };
            let Ok(terrain) = Terrain::single(region, kind) else { return Ok(()) };
            let mut spacing = Spacing::uniform(base);
            for (e, _) in terrain.sites[0].layout.edges.iter().enumerate() {
                if long[e % long.len()] {
                    spacing = spacing.with_edge(0, e, base * factor);
                }
            }
            assert_covered(&terrain, &spacing, 3.0);
        }
    }
}
