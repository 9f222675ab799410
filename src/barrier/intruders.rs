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

use crate::barrier::certificate::{DiskIndex, Side};
use crate::barrier::region::Region;
use crate::geometry::Point;
use crate::plan::generate::unit;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use serde::Serialize;

/// A penetration type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Kind {
    /// I1: top to bottom.
    #[serde(rename = "I1")]
    TopDown,
    /// I2: left to right.
    #[serde(rename = "I2")]
    SideToSide,
    /// I3: enters, turns, leaves by an adjacent side.
    #[serde(rename = "I3")]
    Turning,
    /// Any side to any other, through random waypoints.
    #[serde(rename = "random")]
    Random,
}

impl Kind {
    /// All four, in report order.
    pub const ALL: [Kind; 4] = [Kind::TopDown, Kind::SideToSide, Kind::Turning, Kind::Random];

    /// `I1`, `I2`, `I3`, `random`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::TopDown => "I1",
            Kind::SideToSide => "I2",
            Kind::Turning => "I3",
            Kind::Random => "random",
        }
    }

    /// A few words on the type.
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
    /// One report per type, in [`Kind::ALL`] order.
    pub kinds: Vec<KindReport>,
    /// True when every path was detected.
    pub all_detected: bool,
}

fn point_on(region: &Region, side: Side, rng: &mut ChaCha8Rng) -> Point {
    let length = match side {
        Side::Bottom | Side::Top => region.width,
        Side::Left | Side::Right => region.height,
    };
    side.point(region, unit(rng) * length)
}

fn inside(region: &Region, rng: &mut ChaCha8Rng) -> Point {
    Point::new(unit(rng) * region.width, unit(rng) * region.height)
}

fn pick<T: Copy>(items: &[T], rng: &mut ChaCha8Rng) -> T {
    items[((unit(rng) * items.len() as f64) as usize).min(items.len() - 1)]
}

/// One random path of `kind`.
pub fn random_path(region: &Region, kind: Kind, rng: &mut ChaCha8Rng) -> Vec<Point> {
    match kind {
        Kind::TopDown => vec![
            point_on(region, Side::Top, rng),
            point_on(region, Side::Bottom, rng),
        ],
        Kind::SideToSide => vec![
            point_on(region, Side::Left, rng),
            point_on(region, Side::Right, rng),
        ],
        Kind::Turning => {
            let entry_side = pick(&Side::ALL, rng);
            let k = entry_side as usize;
            let exit_side = if unit(rng) < 0.5 {
                Side::ALL[(k + 1) % 4]
            } else {
                Side::ALL[(k + 3) % 4]
            };
            let (a, b) = (
                point_on(region, entry_side, rng),
                point_on(region, exit_side, rng),
            );
            // The corner shared by the two sides has one coordinate of each.
            let corner = if matches!(entry_side, Side::Bottom | Side::Top) {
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
        Kind::Random => {
            let from = pick(&Side::ALL, rng);
            let others: Vec<Side> = Side::ALL.into_iter().filter(|&s| s != from).collect();
            let to = pick(&others, rng);
            let mut path = vec![point_on(region, from, rng)];
            for _ in 0..1 + (unit(rng) * 3.0) as usize {
                path.push(inside(region, rng));
            }
            path.push(point_on(region, to, rng));
            path
        }
    }
}

/// Flies `paths` random intruders of each type past disks of radius `r`
/// at `formation`.
///
/// Complexity: `O(paths · s)` with `s` the grid cells a segment spans.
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
/// ```
pub fn simulate(
    region: &Region,
    formation: &[Point],
    r: f64,
    paths: usize,
    seed: u64,
) -> IntrusionReport {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let cell = (2.0 * r).max(region.width.max(region.height) / 64.0);
    let index = DiskIndex::new(formation, r, cell);
    let kinds: Vec<KindReport> = Kind::ALL
        .into_iter()
        .map(|kind| {
            let mut report = KindReport {
                kind,
                tried: paths,
                detected: 0,
                undetected: Vec::new(),
                detected_sample: Vec::new(),
            };
            for _ in 0..paths {
                let path = random_path(region, kind, &mut rng);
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
        for kind in Kind::ALL {
            for _ in 0..200 {
                let path = random_path(&region, kind, &mut rng);
                assert!(
                    path.iter().all(|p| region.contains(*p)),
                    "{kind:?} {path:?}"
                );
                let (a, b) = (path[0], *path.last().unwrap());
                let side = |p: Point| {
                    Side::ALL
                        .into_iter()
                        .filter(|s| match s {
                            Side::Bottom => p.y == 0.0,
                            Side::Right => p.x == 300.0,
                            Side::Top => p.y == 200.0,
                            Side::Left => p.x == 0.0,
                        })
                        .collect::<Vec<_>>()
                };
                let (sa, sb) = (side(a), side(b));
                assert!(!sa.is_empty() && !sb.is_empty());
                match kind {
                    Kind::TopDown => assert!(sa.contains(&Side::Top) && sb.contains(&Side::Bottom)),
                    Kind::SideToSide => {
                        assert!(sa.contains(&Side::Left) && sb.contains(&Side::Right))
                    }
                    Kind::Turning => assert_eq!(path.len(), 3),
                    Kind::Random => assert!((3..=5).contains(&path.len())),
                }
            }
        }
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
