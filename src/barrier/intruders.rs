//! Intruder simulation (`cofre intrude`): random crossing paths of the
//! paper's penetration types (§III, Fig. 2), and which of them the
//! formation's sensing disks detect.
//!
//! - **I1** top-down: a straight path from a uniform point of the top side
//!   to a uniform point of the bottom side;
//! - **I2** side to side: left side to right side, likewise;
//! - **I3** turning: enters by a uniform point of a side, turns once at a
//!   uniform point of the box spanned by that point, the exit point and
//!   their shared corner, and leaves by an adjacent side;
//! - **random**: from a uniform side to a different one, through one to
//!   three uniform interior waypoints.
//!
//! A path is detected when some segment meets some closed disk (distance
//! to the centre ≤ r, floating point). The [`crate::barrier::certificate`] is the
//! guarantee; this is the experiment that shows it, or shows the holes.
//! Paths come from ChaCha8 keyed by the seed: same seed, same paths.

use crate::barrier::certificate::DiskIndex;
use crate::barrier::disks::Radii;
use crate::barrier::region::Region;
use crate::geometry::Point;
use crate::geometry::random::unit;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use serde::Serialize;
use strum::VariantArray;

/// A penetration type, named `I1`, `I2`, `I3` (the paper's) and `random`;
/// [`strum::VariantArray::VARIANTS`] lists them in report order.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Serialize, strum::IntoStaticStr, strum::VariantArray,
)]
pub enum Kind {
    /// I1: top to bottom.
    #[serde(rename = "I1")]
    #[strum(serialize = "I1")]
    TopDown,
    /// I2: left to right.
    #[serde(rename = "I2")]
    #[strum(serialize = "I2")]
    SideToSide,
    /// I3: enters, turns, leaves by an adjacent side.
    #[serde(rename = "I3")]
    #[strum(serialize = "I3")]
    Turning,
    /// Any side to any other, through random waypoints.
    #[serde(rename = "random")]
    #[strum(serialize = "random")]
    Random,
}

impl Kind {
    /// `I1`, `I2`, `I3`, `random`.
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// A few words on the type in `region` (rectangles and polygons differ:
    /// see [`random_path`]).
    pub fn description_in(self, region: &Region) -> &'static str {
        if region.extent().is_some() {
            return self.description();
        }
        match self {
            Kind::TopDown => "straight across to the side halfway round",
            Kind::SideToSide => "straight to a side not next to the entry",
            Kind::Turning => "enter, turn, leave by an adjacent side",
            Kind::Random => "random polyline, any side to another",
        }
    }

    /// A few words on the type, on the paper's rectangle.
    pub fn description(self) -> &'static str {
        match self {
            Kind::TopDown => "top to bottom",
            Kind::SideToSide => "left to right",
            Kind::Turning => "enter, turn, leave by an adjacent side",
            Kind::Random => "random polyline, any side to another",
        }
    }
}

/// What happened to one type's paths.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KindReport {
    /// The type.
    pub kind: Kind,
    /// Paths tried.
    pub tried: usize,
    /// Paths some disk detected.
    pub detected: usize,
    /// The first undetected paths (at most [`KEPT`]).
    pub undetected: Vec<Vec<[f64; 2]>>,
    /// The first detected paths (at most [`KEPT`]), for pictures.
    #[serde(skip)]
    pub detected_sample: Vec<Vec<[f64; 2]>>,
}

/// How many paths of each outcome a report keeps.
pub const KEPT: usize = 10;

/// The whole simulation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct IntrusionReport {
    /// The seed.
    pub seed: u64,
    /// Paths per type.
    pub paths: usize,
    /// One report per type, in report order ([`Kind`]).
    pub kinds: Vec<KindReport>,
    /// True when every path was detected.
    pub all_detected: bool,
}

/// The point at arc `t` along side `k` (on a `width`/`height` rectangle,
/// by the coordinates themselves, as the seeded paths always were).
fn side_point(region: &Region, k: usize, t: f64) -> Point {
    if let Some((w, h)) = region.extent() {
        return match k {
            0 => Point::new(t, 0.0),
            1 => Point::new(w, t),
            2 => Point::new(w - t, h),
            _ => Point::new(0.0, h - t),
        };
    }
    let s = region.side(k);
    let length = s.length();
    if length > 0.0 {
        s.a.lerp(s.b, t / length)
    } else {
        s.a
    }
}

fn point_on(region: &Region, side: usize, rng: &mut ChaCha8Rng) -> Point {
    let length = match region.extent() {
        Some((w, h)) => {
            if side.is_multiple_of(2) {
                w
            } else {
                h
            }
        }
        None => region.side(side).length(),
    };
    side_point(region, side, unit(rng) * length)
}

/// A uniform point of the region (rejection from its bounding box).
fn inside(region: &Region, rng: &mut ChaCha8Rng) -> Point {
    let (lo, hi) = region.bounds();
    loop {
        let p = Point::new(
            lo.x + unit(rng) * (hi.x - lo.x),
            lo.y + unit(rng) * (hi.y - lo.y),
        );
        if region.extent().is_some() || region.contains(p) {
            return p;
        }
    }
}

fn pick<T: Copy>(items: &[T], rng: &mut ChaCha8Rng) -> T {
    items[((unit(rng) * items.len() as f64) as usize).min(items.len() - 1)]
}

/// Sides `0..m`, for picking.
fn sides(region: &Region) -> Vec<usize> {
    (0..region.side_count()).collect()
}

/// One random path of `kind` (see the module docs; on a polygon, I1 runs
/// straight to the side halfway round, I2 straight to any side not next to
/// the entry, I3 turns once inside the triangle of its two points and their
/// shared corner). On a concave region a path that leaves the region is
/// drawn again, up to 64 times; `None` when every draw left it.
pub fn random_path(region: &Region, kind: Kind, rng: &mut ChaCha8Rng) -> Option<Vec<Point>> {
    if region.extent().is_some() {
        return Some(rectangle_path(region, kind, rng));
    }
    let m = region.side_count();
    let polygon = region.polygon();
    for _ in 0..64 {
        let path = match kind {
            Kind::TopDown => {
                let k = pick(&sides(region), rng);
                vec![
                    point_on(region, k, rng),
                    point_on(region, (k + m / 2) % m, rng),
                ]
            }
            Kind::SideToSide => {
                let k = pick(&sides(region), rng);
                let far: Vec<usize> = (0..m)
                    .filter(|&j| j != k && j != (k + 1) % m && (j + 1) % m != k)
                    .collect();
                let j = if far.is_empty() {
                    (k + 1) % m
                } else {
                    pick(&far, rng)
                };
                vec![point_on(region, k, rng), point_on(region, j, rng)]
            }
            Kind::Turning => {
                let k = pick(&sides(region), rng);
                let (j, corner) = if unit(rng) < 0.5 {
                    ((k + 1) % m, region.corners()[(k + 1) % m])
                } else {
                    ((k + m - 1) % m, region.corners()[k])
                };
                let (a, b) = (point_on(region, k, rng), point_on(region, j, rng));
                let (mut fx, mut fy) = (unit(rng), unit(rng));
                if fx + fy > 1.0 {
                    (fx, fy) = (1.0 - fx, 1.0 - fy);
                }
                let turn = Point::new(
                    corner.x + fx * (a.x - corner.x) + fy * (b.x - corner.x),
                    corner.y + fx * (a.y - corner.y) + fy * (b.y - corner.y),
                );
                vec![a, turn, b]
            }
            Kind::Random => random_polyline(region, rng),
        };
        if polygon.is_convex()
            || path
                .windows(2)
                .all(|w| polygon.contains_segment(w[0], w[1]))
        {
            return Some(path);
        }
    }
    None
}

/// From a uniform side to a uniform different side through one to three
/// uniform interior waypoints.
fn random_polyline(region: &Region, rng: &mut ChaCha8Rng) -> Vec<Point> {
    let m = region.side_count();
    let from = pick(&sides(region), rng);
    let others: Vec<usize> = (0..m).filter(|&s| s != from).collect();
    let to = pick(&others, rng);
    let mut path = vec![point_on(region, from, rng)];
    for _ in 0..1 + (unit(rng) * 3.0) as usize {
        path.push(inside(region, rng));
    }
    path.push(point_on(region, to, rng));
    path
}

/// The paper's paths on a `width`/`height` rectangle (sides 0 bottom, 1
/// right, 2 top, 3 left), with the seeded stream they always had.
fn rectangle_path(region: &Region, kind: Kind, rng: &mut ChaCha8Rng) -> Vec<Point> {
    const ALL: [usize; 4] = [0, 1, 2, 3];
    match kind {
        Kind::TopDown => vec![point_on(region, 2, rng), point_on(region, 0, rng)],
        Kind::SideToSide => vec![point_on(region, 3, rng), point_on(region, 1, rng)],
        Kind::Turning => {
            let k = pick(&ALL, rng);
            let exit_side = if unit(rng) < 0.5 {
                ALL[(k + 1) % 4]
            } else {
                ALL[(k + 3) % 4]
            };
            let (a, b) = (point_on(region, k, rng), point_on(region, exit_side, rng));
            // The corner shared by the two sides has one coordinate of each.
            let corner = if k.is_multiple_of(2) {
                Point::new(b.x, a.y)
            } else {
                Point::new(a.x, b.y)
            };
            let (fx, fy) = (unit(rng), unit(rng));
            let turn = Point::new(
                corner.x
                    + fx * (if corner.x == a.x {
                        b.x - corner.x
                    } else {
                        a.x - corner.x
                    }),
                corner.y
                    + fy * (if corner.y == a.y {
                        b.y - corner.y
                    } else {
                        a.y - corner.y
                    }),
            );
            vec![a, turn, b]
        }
        Kind::Random => random_polyline(region, rng),
    }
}

/// Flies `paths` random intruders of each type past the disks at
/// `formation` with `radii` (one for all, or one each: [`Radii`]).
///
/// Complexity: `O(paths · s)` with `s` the grid cells a segment spans.
///
/// # Panics
/// Unless there is one radius per UAV, when there is one each.
///
/// # Examples
/// ```
/// use cofre::{geometry::Point, barrier::intruders::simulate, barrier::region::Region};
/// let region = Region::new(100.0, 100.0);
/// // A disk covering the whole square detects everything.
/// let report = simulate(&region, &[Point::new(50.0, 50.0)], 71.0, 200, 7);
/// assert!(report.all_detected);
/// // Nothing detects nothing.
/// let report = simulate(&region, &[], 10.0, 50, 7);
/// assert_eq!(report.kinds[0].detected, 0);
/// // UAVs of their own ranges (the same seed draws the same paths).
/// let report = simulate(&region, &[Point::new(50.0, 50.0), Point::new(0.0, 0.0)], &[71.0, 5.0], 100, 7);
/// assert!(report.all_detected);
/// ```
pub fn simulate<'a>(
    region: &Region,
    formation: &[Point],
    radii: impl Into<Radii<'a>>,
    paths: usize,
    seed: u64,
) -> IntrusionReport {
    let radii = &radii.into().to_vec(formation.len())[..];
    assert_eq!(formation.len(), radii.len(), "one radius per UAV");
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (lo, hi) = region.bounds();
    let r = radii.iter().copied().fold(0.0, f64::max);
    let cell = (2.0 * r)
        .max((hi.x - lo.x).max(hi.y - lo.y) / 64.0)
        .max(f64::MIN_POSITIVE);
    let index = DiskIndex::new(formation, radii, cell);
    let kinds: Vec<KindReport> = Kind::VARIANTS
        .iter()
        .copied()
        .map(|kind| {
            let mut report = KindReport {
                kind,
                tried: 0,
                detected: 0,
                undetected: Vec::new(),
                detected_sample: Vec::new(),
            };
            for _ in 0..paths {
                let Some(path) = random_path(region, kind, &mut rng) else {
                    continue;
                };
                report.tried += 1;
                let seen = path.windows(2).any(|w| index.clearance(w[0], w[1]) <= 0.0);
                let kept = if seen {
                    &mut report.detected_sample
                } else {
                    &mut report.undetected
                };
                if kept.len() < KEPT {
                    kept.push(path.iter().map(|p| [p.x, p.y]).collect());
                }
                report.detected += usize::from(seen);
            }
            report
        })
        .collect();
    IntrusionReport {
        seed,
        paths,
        all_detected: kinds.iter().all(|k| k.detected == k.tried),
        kinds,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_start_and_end_on_the_sides_they_claim() {
        let region = Region::new(300.0, 200.0);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for kind in Kind::VARIANTS.iter().copied() {
            for _ in 0..200 {
                let path = random_path(&region, kind, &mut rng).unwrap();
                assert!(
                    path.iter().all(|p| region.contains(*p)),
                    "{kind:?} {path:?}"
                );
                let (a, b) = (path[0], *path.last().unwrap());
                // Sides: 0 bottom, 1 right, 2 top, 3 left.
                let side = |p: Point| {
                    [p.y == 0.0, p.x == 300.0, p.y == 200.0, p.x == 0.0]
                        .iter()
                        .enumerate()
                        .filter(|(_, on)| **on)
                        .map(|(k, _)| k)
                        .collect::<Vec<_>>()
                };
                let (sa, sb) = (side(a), side(b));
                assert!(!sa.is_empty() && !sb.is_empty());
                match kind {
                    Kind::TopDown => assert!(sa.contains(&2) && sb.contains(&0)),
                    Kind::SideToSide => assert!(sa.contains(&3) && sb.contains(&1)),
                    Kind::Turning => assert_eq!(path.len(), 3),
                    Kind::Random => assert!((3..=5).contains(&path.len())),
                }
            }
        }
    }

    /// On a concave polygon every path stays inside and joins two sides.
    #[test]
    fn polygon_paths_stay_inside() {
        let l = Region::from_corners(
            "l",
            vec![
                Point::new(0.0, 0.0),
                Point::new(100.0, 0.0),
                Point::new(100.0, 40.0),
                Point::new(40.0, 40.0),
                Point::new(40.0, 100.0),
                Point::new(0.0, 100.0),
            ],
        )
        .unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let mut flown = 0;
        for kind in Kind::VARIANTS.iter().copied() {
            for _ in 0..100 {
                let Some(path) = random_path(&l, kind, &mut rng) else {
                    continue;
                };
                flown += 1;
                for w in path.windows(2) {
                    assert!(
                        l.polygon().contains_segment(w[0], w[1]),
                        "{kind:?} {path:?}"
                    );
                }
                let on_boundary = |p: Point| {
                    (0..6).any(|k| {
                        crate::geometry::point_on_segment(p, &l.side(k)) || {
                            let s = l.side(k);
                            crate::geometry::Segment::new(s.a, s.b).distance_to(p) < 1e-9
                        }
                    })
                };
                assert!(on_boundary(path[0]) && on_boundary(*path.last().unwrap()));
            }
        }
        assert!(flown > 300, "{flown}");
    }

    #[test]
    fn same_seed_same_paths() {
        let region = Region::new(100.0, 100.0);
        let a = simulate(&region, &[Point::new(50.0, 50.0)], 20.0, 100, 9);
        let b = simulate(&region, &[Point::new(50.0, 50.0)], 20.0, 100, 9);
        assert_eq!(a, b);
        assert!(!a.all_detected);
    }
}
