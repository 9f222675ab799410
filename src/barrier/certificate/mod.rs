//! The exact penetration certificate: can an intruder cross a region from
//! one side to a different side without entering any closed sensing disk?
//!
//! This is the property the paper's reinforced barrier exists for (§III,
//! Fig. 2: top-down, side-to-side and turning penetrations). Covering the
//! layout implies it; this module decides it for *any* set of disks — a
//! formation with a failed UAV, a fleet still moving in, a hand-made layout
//! — over any simple polygon.
//!
//! # What is decided
//! The region `R` (a simple polygon) is closed, the disks are closed, the
//! free space is `F = R \ ∪ disks`. A *penetration* is a path in `F` from a
//! point of one side to a point of a different side. Sides are closed
//! segments, so a corner belongs to both of its sides:
//! - a free corner is a penetration (an intruder clips the corner);
//! - a corner covered by a disk, even only on the disk's rim, is covered, but
//!   free points of the two sides near it may still be joined around it (a
//!   disk tangent to the corner from outside the region blocks nothing).
//!
//! # Method (exact)
//! The region is cut along diagonals into convex pieces (one piece for a
//! convex region; [`crate::geometry::polygon::Polygon::convex_pieces`]). In
//! a convex piece `P` each disk meets `P` in a convex set, and the covered
//! set's components are the components of the graph joining two disks
//! whose common lens meets `P` (lens midpoint in `P`, or the two disks'
//! contacts with some edge of `P` overlapping). Walking `P`'s boundary
//! counter-clockwise gives a cyclic word of *runs* (maximal covered
//! stretches, each owned by one component) and *free arcs*. Two free
//! boundary points of `P` are in the same component of `P \ ∪ disks`
//! exactly when no component of the union has runs on both boundary arcs
//! between them: a connected closed set touching both arcs cuts `P` in two
//! (a cross-cut), and if none does, Janiszewski's theorem says that their
//! (disjoint) union does not separate the points either; if a component
//! touches only one arc, the other arc itself is a free path. So free arcs
//! are grouped by the arcs of every multiply-touching component they fall
//! in. A path of `F` crosses from piece to piece through free points of
//! their shared diagonals: the free stretches of a diagonal are the same in
//! both pieces (the same disks, the same exact contacts, walked in opposite
//! directions), so the groups they belong to are joined. The formation is
//! certified when no joined group touches two different sides (a group
//! holding a free corner touches both of its sides).
//!
//! Every decision above — disk meets disk, disk meets edge, the order of
//! contact ends along an edge (each `p ± √x` with `p`, `x` exact in the
//! input doubles), a lens midpoint inside a piece — is made in exact
//! arithmetic ([`crate::geometry::exact`]); nothing is sampled. The
//! certificate is exact for the radius it is given; [`crate::barrier::disks::SENSING_TOLERANCE`]
//! is what the CLI adds to the sensing range so that positions computed in
//! floating point (Algorithm 1's first position lies *exactly* `r` from its
//! corner) count as touching.
//!
//! # Witness
//! When some path gets through, [`certify`] also returns one: a polyline
//! found by a breadth-first search on a grid over `F` (refined up to 1024
//! cells a side, plus "gate" points midway between nearly touching disks),
//! every segment of which clears every disk in floating point and stays in
//! the region. The decision never depends on it; a passage narrower than
//! about `10⁻¹²·r` may be reported without a witness.

mod decision;
mod witness;

use crate::barrier::disks::Radii;
use crate::barrier::region::Region;
use crate::geometry::Point;
use decision::Analysis;
use serde::{Deserialize, Serialize};

pub(crate) use witness::DiskIndex;

/// A side of a region: its index (from corner `index` to the next,
/// counter-clockwise) and its name (`bottom`, `right`, `top`, `left` on a
/// rectangle; `s1`, `s2`, … on a polygon). Written as its name.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Side {
    /// The side's index; `None` for a side read back from a report, which
    /// holds only its name.
    pub index: Option<usize>,
    name: String,
}

impl Side {
    /// Side `index` of `region`.
    pub fn of(region: &Region, index: usize) -> Side {
        Side {
            index: Some(index),
            name: region.side_name(index),
        }
    }

    /// The name reports give it.
    pub fn name(&self) -> &str {
        &self.name
    }
}

impl Serialize for Side {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.name)
    }
}

impl<'de> Deserialize<'de> for Side {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Side, D::Error> {
        // A report read back: the name is all a file holds.
        let name = String::deserialize(d)?;
        Ok(Side { index: None, name })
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

/// The answer for one region.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// The region's id.
    #[serde(default)]
    pub region: String,
    /// True when no path from one side to a different side avoids every
    /// closed disk.
    pub certified: bool,
    /// Disks that meet the region.
    pub disks: usize,
    /// Components of the disks' union that touch the boundary (of the
    /// convex pieces, counted per piece).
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
    /// Not one radius per centre.
    #[error("{radii} radii for {centres} disks")]
    Radii {
        /// How many centres.
        centres: usize,
        /// How many radii.
        radii: usize,
    },
}

/// Decides whether disks at `centres` with `radii` (one for all, or one
/// each: [`Radii`]) block every path from one side of `region` to another
/// (see the module docs), and when not, finds a witness path.
///
/// With radii of their own (a mixed fleet, each UAV with its own sensing
/// range) every predicate stays exact: two disks meet when `|pq|² ≤ (rp +
/// rq)²` with the sum taken exactly, and their lens is tested at its
/// chord's midpoint, a rational point (see the private `lens_inside`).
/// Equal radii given one each decide to the bit as one radius for all.
///
/// Complexity: `O(n log n)` expected for the decision with `n` disks per
/// convex piece (a hash grid proposes overlapping pairs; exact arithmetic
/// only near ties), plus `O(m·c)` for `m` free arcs and `c` components
/// touching the boundary twice; the witness search is `O(G)` in grid
/// nodes, at most about 10⁶.
///
/// # Errors
/// [`CertificateError`] for non-finite centres or radii, and
/// [`CertificateError::Radii`] unless there is one radius per centre.
///
/// # Examples
/// ```
/// use cofre::{barrier::certificate::certify, geometry::Point, barrier::region::Region};
/// let region = Region::new(100.0, 100.0);
/// // One disk over the centre leaves room along every side …
/// let c = certify(&region, &[Point::new(50.0, 50.0)], 30.0).unwrap();
/// assert!(!c.certified);
/// assert!(c.witness.is_some());
/// // … one big enough to cover the square blocks everything.
/// let c = certify(&region, &[Point::new(50.0, 50.0)], 71.0).unwrap();
/// assert!(c.certified && c.free_arcs.is_empty());
/// // A wall across a strip: radii 30 and 25 meet at x = 55 …
/// let strip = Region::new(100.0, 20.0);
/// let wall = [Point::new(25.0, 10.0), Point::new(80.0, 10.0)];
/// assert!(certify(&strip, &wall, &[30.0, 25.0]).unwrap().certified);
/// // … and 30 and 24.9 leave a passage from bottom to top.
/// assert!(!certify(&strip, &wall, &[30.0, 24.9]).unwrap().certified);
/// ```
pub fn certify<'a>(
    region: &Region,
    centres: &[Point],
    radii: impl Into<Radii<'a>>,
) -> Result<Certificate, CertificateError> {
    certify_with(region, centres, radii.into())
}

/// [`certify`] over every region of `field`, in order: the formation
/// blocks the field when every certificate is certified.
///
/// # Errors
/// As [`certify`].
///
/// # Examples
/// ```
/// use cofre::barrier::{Terrain, certificate::certify_all, layout::LayoutKind, region::Region};
/// use cofre::geometry::Point;
/// let terrain = Terrain::single(Region::new(100.0, 100.0), LayoutKind::Diagonals).unwrap();
/// let c = certify_all(&terrain, &[Point::new(50.0, 50.0)], 71.0).unwrap();
/// assert!(c.len() == 1 && c[0].certified);
/// ```
pub fn certify_all<'a>(
    terrain: &crate::barrier::Terrain,
    centres: &[Point],
    radii: impl Into<Radii<'a>>,
) -> Result<Vec<Certificate>, CertificateError> {
    let radii = radii.into();
    terrain
        .sites
        .iter()
        .map(|site| certify_with(&site.region, centres, radii))
        .collect()
}

fn certify_with(
    region: &Region,
    centres: &[Point],
    radii: Radii<'_>,
) -> Result<Certificate, CertificateError> {
    let analysis = Analysis::new(region, centres, radii)?;
    let penetrations = analysis
        .penetrations(region)
        .into_iter()
        .map(|[a, b]| [Side::of(region, a), Side::of(region, b)])
        .collect::<Vec<_>>();
    let witness = analysis
        .widest_penetration(region)
        .and_then(|(g, a, b)| witness::find(region, &analysis, g, a, b));
    Ok(Certificate {
        region: region.id.clone(),
        certified: penetrations.is_empty(),
        disks: analysis.disks.len(),
        boundary_components: analysis.components,
        free_arcs: analysis.free_arcs(region),
        penetrations,
        witness,
    })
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
pub fn is_certified<'a>(
    region: &Region,
    centres: &[Point],
    radii: impl Into<Radii<'a>>,
) -> Result<bool, CertificateError> {
    Ok(Analysis::new(region, centres, radii.into())?
        .first_penetration(region)
        .is_none())
}

/// The graph whose components are those of the union of disks within the
/// region: what [`certify`] joins, for callers that reason about it
/// ([`crate::barrier::failures`]).
#[derive(Clone, Debug, PartialEq)]
pub struct OverlapGraph {
    /// Per input centre: its vertex, or `None` when its disk misses the
    /// region (such a disk changes nothing). Coincident centres share one.
    pub vertex: Vec<Option<usize>>,
    /// Per vertex: whether its disk meets the region's boundary.
    pub touches_boundary: Vec<bool>,
    /// Vertex pairs whose disks' common lens meets the region.
    pub edges: Vec<(usize, usize)>,
}

/// The overlap graph of the disks at `centres` with `radii` within
/// `region`, with the same exact predicates as [`certify`].
///
/// # Errors
/// As [`certify`].
pub fn overlap_graph<'a>(
    region: &Region,
    centres: &[Point],
    radii: impl Into<Radii<'a>>,
) -> Result<OverlapGraph, CertificateError> {
    graph_with(region, centres, radii.into())
}

fn graph_with(
    region: &Region,
    centres: &[Point],
    radii: Radii<'_>,
) -> Result<OverlapGraph, CertificateError> {
    let analysis = Analysis::new(region, centres, radii)?;
    let (edges, touches_boundary) = analysis.overlap_graph();
    Ok(OverlapGraph {
        vertex: analysis.index.clone(),
        touches_boundary,
        edges,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::barrier::disks::sensing_radius;
    use crate::test_rng::splitmix;
    use strum::VariantArray;

    fn pts(list: &[(f64, f64)]) -> Vec<Point> {
        list.iter().map(|&(x, y)| Point::new(x, y)).collect()
    }

    /// Side-index pairs of a certificate's penetrations.
    fn pairs(c: &Certificate) -> Vec<[usize; 2]> {
        c.penetrations
            .iter()
            .map(|[a, b]| [a.index.unwrap(), b.index.unwrap()])
            .collect()
    }

    /// The side pairs joined by free space on a raster of pixel centres
    /// (4-connected flood fill): the independent check. A free pixel next
    /// to a pixel outside the region (or the grid's edge) touches the side
    /// nearest to it.
    fn raster(region: &Region, centres: &[Point], r: f64, nx: usize, ny: usize) -> Vec<[usize; 2]> {
        raster_mixed(region, centres, &vec![r; centres.len()], nx, ny)
    }

    /// [`raster`] with a radius per disk.
    fn raster_mixed(
        region: &Region,
        centres: &[Point],
        radii: &[f64],
        nx: usize,
        ny: usize,
    ) -> Vec<[usize; 2]> {
        let (lo, hi) = region.bounds();
        let (px, py) = ((hi.x - lo.x) / nx as f64, (hi.y - lo.y) / ny as f64);
        let centre = |k: usize| {
            Point::new(
                lo.x + ((k % nx) as f64 + 0.5) * px,
                lo.y + ((k / nx) as f64 + 0.5) * py,
            )
        };
        let inside: Vec<bool> = (0..nx * ny).map(|k| region.contains(centre(k))).collect();
        let free: Vec<bool> = (0..nx * ny)
            .map(|k| {
                inside[k]
                    && centres
                        .iter()
                        .zip(radii)
                        .all(|(c, &r)| c.distance(centre(k)) > r)
            })
            .collect();
        let nearest_side = |p: Point| {
            (0..region.side_count())
                .min_by(|&a, &b| {
                    let d = |k: usize| {
                        let s = region.side(k);
                        crate::geometry::Segment::new(s.a, s.b).distance_to(p)
                    };
                    d(a).total_cmp(&d(b))
                })
                .unwrap()
        };
        let mut label = vec![usize::MAX; nx * ny];
        let mut out = Vec::new();
        for seed in 0..nx * ny {
            if !free[seed] || label[seed] != usize::MAX {
                continue;
            }
            let mut touched = Vec::new();
            let mut stack = vec![seed];
            label[seed] = seed;
            while let Some(k) = stack.pop() {
                let (i, j) = (k % nx, k / nx);
                let neighbours = [
                    (i > 0).then(|| k - 1),
                    (i + 1 < nx).then(|| k + 1),
                    (j > 0).then(|| k - nx),
                    (j + 1 < ny).then(|| k + nx),
                ];
                for n in neighbours {
                    match n {
                        Some(n) if inside[n] => {
                            if free[n] && label[n] == usize::MAX {
                                label[n] = seed;
                                stack.push(n);
                            }
                        }
                        _ => touched.push(nearest_side(centre(k))),
                    }
                }
            }
            touched.sort_unstable();
            touched.dedup();
            for (x, &a) in touched.iter().enumerate() {
                for &b in &touched[x + 1..] {
                    out.push([a, b]);
                }
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Every witness segment clears every disk, stays in the region, and
    /// starts and ends on its sides.
    fn check_witness(region: &Region, centres: &[Point], r: f64, w: &Witness) {
        check_witness_mixed(region, centres, &vec![r; centres.len()], w)
    }

    /// [`check_witness`] with a radius per disk.
    fn check_witness_mixed(region: &Region, centres: &[Point], radii: &[f64], w: &Witness) {
        let on = |s: &Side, p: [f64; 2]| {
            let side = region.side(s.index.expect("a side of this region"));
            crate::geometry::Segment::new(side.a, side.b).distance_to(Point::new(p[0], p[1]))
                < 1e-9 * (1.0 + side.length())
        };
        assert!(
            on(&w.from, w.path[0]),
            "{:?} starts off {:?}",
            w.path[0],
            w.from
        );
        assert!(on(&w.to, *w.path.last().unwrap()), "ends off {:?}", w.to);
        for s in w.path.windows(2) {
            let (a, b) = (Point::new(s[0][0], s[0][1]), Point::new(s[1][0], s[1][1]));
            assert!(
                region.polygon().contains_segment(a, b),
                "segment {a:?}–{b:?} leaves the region"
            );
            for (c, &r) in centres.iter().zip(radii) {
                assert!(
                    crate::geometry::Segment::new(a, b).distance_to(*c) > r,
                    "segment {a:?}–{b:?} enters {c:?}"
                );
            }
        }
    }

    /// Random disk sets against the raster, on `region`; skips instances
    /// whose answer hinges on gaps thinner than a pixel.
    fn against_raster(region: &Region, seed: u64, count: usize, nx: usize, ny: usize) {
        raster_trials(region, seed, count, nx, ny, false)
    }

    /// Where the rims of two disks cross (none, or two points).
    fn rim_crossings(p: Point, rp: f64, q: Point, rq: f64) -> Vec<Point> {
        let d = p.distance(q);
        if d == 0.0 || d > rp + rq || d < (rp - rq).abs() {
            return Vec::new();
        }
        let a = (d * d + rp * rp - rq * rq) / (2.0 * d);
        let h = (rp * rp - a * a).max(0.0).sqrt();
        let m = p.lerp(q, a / d);
        let (ux, uy) = (-(q.y - p.y) / d, (q.x - p.x) / d);
        vec![
            Point::new(m.x + h * ux, m.y + h * uy),
            Point::new(m.x - h * ux, m.y - h * uy),
        ]
    }

    /// [`against_raster`]; with `mixed`, each disk's radius is drawn
    /// between half and one and a half times the instance's.
    fn raster_trials(region: &Region, seed: u64, count: usize, nx: usize, ny: usize, mixed: bool) {
        let (lo, hi) = region.bounds();
        let (w, h) = (hi.x - lo.x, hi.y - lo.y);
        let margin = 3.0 * (w / nx as f64).max(h / ny as f64);
        let mut state = seed;
        let mut draw = |a: f64, b: f64| a + (b - a) * splitmix(&mut state);
        let (mut compared, mut blocked) = (0, 0);
        while compared < count {
            let r = draw(0.08, 0.3) * w;
            let centres: Vec<Point> = if compared % 2 == 0 {
                let n = 1 + (draw(0.0, 14.0) as usize);
                (0..n)
                    .map(|_| {
                        Point::new(
                            draw(lo.x - 0.15 * w, hi.x + 0.15 * w),
                            draw(lo.y - 0.15 * h, hi.y + 0.15 * h),
                        )
                    })
                    .collect()
            } else {
                let spacing = 1.4 * r;
                let mut list = Vec::new();
                for i in 0..=(w / spacing) as usize + 1 {
                    for j in 0..=(h / spacing) as usize + 1 {
                        let jx = draw(-0.3, 0.3) * r;
                        let jy = draw(-0.3, 0.3) * r;
                        if draw(0.0, 1.0) > 0.12 {
                            list.push(Point::new(
                                lo.x + i as f64 * spacing + jx,
                                lo.y + j as f64 * spacing + jy,
                            ));
                        }
                    }
                }
                list
            };
            let radii: Vec<f64> = centres
                .iter()
                .map(|_| if mixed { r * draw(0.5, 1.5) } else { r })
                .collect();
            let near = centres.iter().enumerate().any(|(i, c)| {
                let r = radii[i];
                centres[i + 1..]
                    .iter()
                    .zip(&radii[i + 1..])
                    .any(|(d, &rd)| (c.distance(*d) - r - rd).abs() < margin)
                    || (0..region.side_count()).any(|k| {
                        let s = region.side(k);
                        (crate::geometry::Segment::new(s.a, s.b).distance_to(*c) - r).abs() < margin
                    })
                    || region
                        .corners()
                        .iter()
                        .any(|q| (c.distance(*q) - r).abs() < margin)
                    // Two rims crossing near a side: a lens the raster
                    // may not resolve.
                    || centres[i + 1..].iter().zip(&radii[i + 1..]).any(|(d, &rd)| {
                        rim_crossings(*c, r, *d, rd).into_iter().any(|x| {
                            (0..region.side_count()).any(|k| {
                                let s = region.side(k);
                                crate::geometry::Segment::new(s.a, s.b).distance_to(x) < margin
                            })
                        })
                    })
            });
            if near {
                continue;
            }
            compared += 1;
            let cert = certify(region, &centres, &radii).unwrap();
            if !mixed {
                assert_eq!(cert, certify(region, &centres, r).unwrap());
            }
            assert_eq!(
                pairs(&cert),
                raster_mixed(region, &centres, &radii, nx, ny),
                "{centres:?} radii={radii:?}"
            );
            assert_eq!(cert.certified, cert.penetrations.is_empty());
            assert_eq!(
                is_certified(region, &centres, &radii).unwrap(),
                cert.certified
            );
            match &cert.witness {
                Some(w) => check_witness_mixed(region, &centres, &radii, w),
                None => assert!(cert.certified, "no witness for {centres:?} r={r}"),
            }
            blocked += usize::from(cert.certified);
        }
        assert!(
            blocked > 2 && blocked < count - 2,
            "{blocked} of {count} certified"
        );
    }

    #[test]
    fn random_disk_sets_agree_with_a_raster() {
        against_raster(&Region::new(100.0, 80.0), 5, 120, 200, 160);
    }

    /// Disks of different radii, on a rectangle, a convex and a concave
    /// polygon, against the raster.
    #[test]
    fn random_mixed_radii_agree_with_a_raster() {
        raster_trials(&Region::new(100.0, 80.0), 21, 120, 200, 160, true);
        let pentagon = Region::from_corners(
            "p",
            pts(&[
                (0.0, 0.0),
                (90.0, 10.0),
                (100.0, 70.0),
                (40.0, 100.0),
                (-10.0, 60.0),
            ]),
        )
        .unwrap();
        raster_trials(&pentagon, 22, 60, 220, 200, true);
        let l = Region::from_corners(
            "l",
            pts(&[
                (0.0, 0.0),
                (100.0, 0.0),
                (100.0, 45.0),
                (45.0, 45.0),
                (45.0, 100.0),
                (0.0, 100.0),
            ]),
        )
        .unwrap();
        raster_trials(&l, 23, 60, 220, 220, true);
    }

    /// A small disk inside a big one, and disks exactly touching with
    /// radii whose sum rounds in floating point.
    #[test]
    fn mixed_radii_nesting_and_exact_touch() {
        let region = Region::new(100.0, 20.0);
        // 0.1 + 0.2 > 0.3 in exact arithmetic of the doubles' values? The
        // doubles 0.1 and 0.2 sum exactly to more than the double 0.3.
        let tiny = Region::new(1.0, 0.05);
        let wall = [Point::new(0.0, 0.025), Point::new(0.3, 0.025)];
        let exact = certify(&tiny, &wall, &[0.1, 0.2]).unwrap();
        // They meet (0.1 + 0.2 ≥ 0.3 exactly), yet the strip runs past x = 0.5.
        assert!(!exact.certified);
        let graph = overlap_graph(&tiny, &wall, &[0.1, 0.2]).unwrap();
        assert_eq!(graph.edges, vec![(0, 1)]);
        // A disk nested in another joins it.
        let nested = [Point::new(50.0, 10.0), Point::new(52.0, 10.0)];
        let g = overlap_graph(&region, &nested, &[60.0, 3.0]).unwrap();
        assert_eq!(g.edges, vec![(0, 1)]);
        assert!(certify(&region, &nested, &[60.0, 3.0]).unwrap().certified);
        assert!(matches!(
            certify(&region, &nested, &[1.0]),
            Err(CertificateError::Radii { .. })
        ));
    }

    /// Two disks of different radii exactly tangent inside the square
    /// (after the CLI's enlargement): the sum of the radii rounded in
    /// floating point put the partner just past the grid query's reach,
    /// and the verdict depended on the order of the disks.
    #[test]
    fn tangent_mixed_disks_meet_in_either_order() {
        let region = Region::new(10.0, 10.0);
        let enlarge = sensing_radius;
        let (a, b) = (
            Point::new(2.1971392356581285, 5.0),
            Point::new(15.995086429648245, 5.0),
        );
        let (ra, rb) = (enlarge(5.800403973365589), enlarge(7.997543206826578));
        let ab = certify(&region, &[a, b], &[ra, rb]).unwrap();
        let ba = certify(&region, &[b, a], &[rb, ra]).unwrap();
        assert_eq!(ab.certified, ba.certified);
        assert!(ab.certified);
    }

    #[test]
    fn random_disks_on_a_convex_polygon_agree_with_a_raster() {
        let pentagon = Region::from_corners(
            "p",
            pts(&[
                (0.0, 0.0),
                (90.0, 10.0),
                (100.0, 70.0),
                (40.0, 100.0),
                (-10.0, 60.0),
            ]),
        )
        .unwrap();
        against_raster(&pentagon, 8, 60, 220, 200);
    }

    #[test]
    fn random_disks_on_concave_polygons_agree_with_a_raster() {
        let l = Region::from_corners(
            "l",
            pts(&[
                (0.0, 0.0),
                (100.0, 0.0),
                (100.0, 45.0),
                (45.0, 45.0),
                (45.0, 100.0),
                (0.0, 100.0),
            ]),
        )
        .unwrap();
        against_raster(&l, 13, 60, 220, 220);
        let u = Region::from_corners(
            "u",
            pts(&[
                (0.0, 0.0),
                (100.0, 0.0),
                (100.0, 90.0),
                (70.0, 90.0),
                (70.0, 35.0),
                (30.0, 35.0),
                (30.0, 90.0),
                (0.0, 90.0),
            ]),
        )
        .unwrap();
        against_raster(&u, 17, 60, 220, 200);
    }

    /// Every layout's formation certifies on convex and concave regions
    /// (the tree argument of [`crate::barrier::layout`]), the raster agrees,
    /// and dropping the positions near a corner opens a hole there.
    #[test]
    fn layout_formations_certify_and_agree_with_a_raster() {
        use crate::barrier::layout::LayoutKind;
        use crate::barrier::potential_positions::potential_positions;
        let shapes = [
            Region::new(1000.0, 600.0),
            Region::from_corners(
                "pentagon",
                pts(&[
                    (0.0, 0.0),
                    (900.0, 100.0),
                    (1000.0, 700.0),
                    (400.0, 1000.0),
                    (-100.0, 600.0),
                ]),
            )
            .unwrap(),
            Region::from_corners(
                "l",
                pts(&[
                    (0.0, 0.0),
                    (1000.0, 0.0),
                    (1000.0, 450.0),
                    (450.0, 450.0),
                    (450.0, 1000.0),
                    (0.0, 1000.0),
                ]),
            )
            .unwrap(),
        ];
        for region in shapes {
            for kind in LayoutKind::VARIANTS.iter().copied() {
                let Ok(terrain) = crate::barrier::Terrain::single(region.clone(), kind) else {
                    continue; // diagonals on the L: refused, and rightly
                };
                let r = 120.0;
                let disks: Vec<Point> = potential_positions(&terrain, r, 3.0)
                    .iter()
                    .map(|p| p.point)
                    .collect();
                let radius = sensing_radius(r);
                let c = certify(&region, &disks, radius).unwrap();
                assert!(c.certified, "{} {kind}: {:?}", region.id, c.penetrations);
                assert!(
                    raster(&region, &disks, r * 1.001, 300, 300).is_empty(),
                    "{} {kind}",
                    region.id
                );
                // Without the disks near corner 0, corner 0 is free.
                let c0 = region.corners()[0];
                let holed: Vec<Point> = disks
                    .iter()
                    .copied()
                    .filter(|d| d.distance(c0) > 1.2 * r)
                    .collect();
                let c = certify(&region, &holed, radius).unwrap();
                let sides = region.side_count();
                assert!(
                    pairs(&c).contains(&[0, sides - 1]),
                    "{} {kind}: {:?}",
                    region.id,
                    c.penetrations
                );
                check_witness(&region, &holed, radius, c.witness.as_ref().unwrap());
            }
        }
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
        // Sides: 0 bottom, 1 right, 2 top, 3 left.
        assert!(!pairs(&c).contains(&[0, 2]));
        assert!(pairs(&c).contains(&[1, 3]));
        assert_eq!(c.penetrations.len(), 5);
        assert_eq!(c.penetrations[0][0].name(), "bottom");
        // Parted by the least amount a double can: now top meets bottom.
        let mut parted = wall.clone();
        parted[2].x = 50.0f64.next_up();
        let c = certify(&region, &parted, 10.0).unwrap();
        assert!(pairs(&c).contains(&[0, 2]));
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
        assert!(!pairs(&certify(&region, &wall, 10.0).unwrap()).contains(&[0, 2]));
        // The last disk touches x = 100 at one point; move it off by an ulp.
        for (k, x) in [90.0f64, 70.0, 50.0, 30.0, 10.0].iter().enumerate() {
            wall[4 - k].x = x.next_down();
        }
        let c = certify(&region, &wall, 10.0).unwrap();
        assert!(pairs(&c).contains(&[0, 2]), "{:?}", c.penetrations);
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
        assert_eq!(pairs(&c), vec![[0, 1], [0, 3], [1, 2], [2, 3]]);
        assert_eq!(c.free_arcs.len(), 4);
        assert!(c.free_arcs.iter().all(|a| a.sides.len() == 2));
    }

    #[test]
    fn a_disk_tangent_to_a_corner_from_outside_blocks_nothing() {
        let region = Region::new(50.0, 50.0);
        let c = certify(&region, &pts(&[(-3.0, -4.0)]), 5.0).unwrap();
        assert!(!c.certified);
        assert_eq!(c.boundary_components, 1);
        assert!(pairs(&c).contains(&[0, 3]));
    }

    #[test]
    fn disks_joined_only_outside_the_region_do_not_block() {
        // Two disks poke into the left and right sides; a third, above the
        // region, joins them outside it. Top to bottom stays open.
        let region = Region::new(100.0, 100.0);
        let disks = pts(&[(-5.0, 110.0), (50.0, 135.0), (105.0, 110.0)]);
        let c = certify(&region, &disks, 30.0).unwrap();
        assert!(pairs(&c).contains(&[0, 2]));
        assert_eq!(pairs(&c), raster(&region, &disks, 30.0, 200, 200));
    }

    /// In an L-shape, disks that overlap only across the notch (outside the
    /// region) do not join; the same disks in the square do.
    #[test]
    fn a_notch_separates_disks_that_overlap_outside() {
        let l = Region::from_corners(
            "l",
            pts(&[
                (0.0, 0.0),
                (100.0, 0.0),
                (100.0, 40.0),
                (40.0, 40.0),
                (40.0, 100.0),
                (0.0, 100.0),
            ]),
        )
        .unwrap();
        // Two disks hugging the notch's two inner sides, overlapping only
        // in the notch: one covers the arm to the right, one the arm above.
        let disks = pts(&[(75.0, 25.0), (25.0, 75.0)]);
        let c = certify(&l, &disks, 27.0).unwrap();
        assert_eq!(pairs(&c), raster(&l, &disks, 27.0, 300, 300));
        assert!(!c.certified);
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
    }

    /// 10,000 disks at one point used to take the overlap search through
    /// 50 million pairs; coincident centres are now one disk.
    #[test]
    fn coincident_centres_are_one_disk() {
        let region = Region::new(100.0, 100.0);
        let many = vec![Point::new(50.0, 50.0); 10_000];
        let c = certify(&region, &many, 80.0).unwrap();
        assert!(c.certified);
        assert_eq!(c.disks, 1);
        let c = certify(&region, &many, 30.0).unwrap();
        assert!(!c.certified && c.witness.is_some());
    }

    #[test]
    fn no_disks_no_barrier() {
        let c = certify(&Region::new(10.0, 20.0), &[], 1.0).unwrap();
        assert_eq!(c.penetrations.len(), 6);
        assert_eq!(c.free_arcs.len(), 1);
        assert!(c.witness.is_some());
    }
}
