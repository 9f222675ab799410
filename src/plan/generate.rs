//! Random scenarios from a seed, reproducible on every machine and version.
//!
//! The stream is ChaCha8 ([`rand_chacha::ChaCha8Rng`]) keyed with the seed's
//! eight little-endian bytes followed by zeros; each coordinate takes one
//! 64-bit draw, maps its top 53 bits to `[0, 1)`, scales it to the side and
//! rounds to the millimetre. A draw closer than the safety distance to an
//! earlier UAV, or outside where UAVs may start, is rejected and drawn
//! again. Nothing here depends on `rand`'s distribution code, whose output
//! may change between versions.
//!
//! Shapes ([`Shape`]): the `width × height` rectangle (the paper's case,
//! and the stream it always had); a convex polygon (six corners on the
//! ellipse inscribed in the box, at angles drawn from a second stream keyed
//! by the seed and `b"polygon"`); an L-shaped concave polygon (the box
//! without its top-right quarter); or three regions of different sizes in
//! the box (the paper's Fig. 5), with the whole box as the area UAVs start
//! in.

use crate::barrier::layout::LayoutKind;
use crate::barrier::potential_positions::potential_positions;
use crate::geometry::Point;
use crate::geometry::point_grid::PointGrid;
use crate::plan::scenario::Outline;
use crate::plan::scenario::{Invalidity, MAX_UAVS, Scenario, ScenarioFile, Uav};
use crate::validation::Validation;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;

/// The shape of a generated scenario's regions (see the module docs).
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    Hash,
    serde::Serialize,
    serde::Deserialize,
    strum::Display,
    strum::EnumString,
    strum::IntoStaticStr,
    strum::VariantArray,
)]
#[serde(rename_all = "lowercase")]
#[strum(serialize_all = "lowercase")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Shape {
    /// The `width × height` rectangle.
    #[default]
    Rectangle,
    /// A convex hexagon inscribed in the box.
    Convex,
    /// An L-shaped polygon: the box without its top-right quarter.
    Concave,
    /// Three regions of different sizes in the box, starts anywhere in it.
    Regions,
}

impl Shape {
    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// What to generate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GenerateParams {
    /// Region width, metres.
    pub width: f64,
    /// Region height, metres.
    pub height: f64,
    /// Sensing range, metres.
    pub sensing_range: f64,
    /// Fleet size; `None` means one UAV per potential position (`k = n`).
    pub uavs: Option<usize>,
    /// The seed.
    pub seed: u64,
    /// Minimum distance between starts, metres.
    pub safety_distance: f64,
    /// UAV speed, m/s.
    pub speed: f64,
    /// The regions' shape inside the `width × height` box.
    pub shape: Shape,
    /// The layout of every region.
    pub layout: LayoutKind,
}

/// The regions (and start area) of `shape` in the `w × h` box.
fn outlines(
    shape: Shape,
    w: f64,
    h: f64,
    seed: u64,
) -> (Option<Outline>, Option<Vec<Outline>>, Option<Outline>) {
    let poly = |pts: &[(f64, f64)]| {
        Outline::polygon(
            &pts.iter()
                .map(|&(x, y)| Point::new(x, y))
                .collect::<Vec<_>>(),
        )
    };
    match shape {
        Shape::Rectangle => (Some(Outline::rectangle(w, h)), None, None),
        Shape::Convex => {
            let mut key = [0u8; 32];
            key[..8].copy_from_slice(&seed.to_le_bytes());
            key[8..15].copy_from_slice(b"polygon");
            let mut rng = ChaCha8Rng::from_seed(key);
            // Six angles, one in each sixth of the turn: convex on the ellipse.
            let exact: Vec<Point> = (0..6)
                .map(|k| {
                    let a = (k as f64 + 0.15 + 0.7 * unit(&mut rng)) / 6.0 * std::f64::consts::TAU;
                    Point::new(w / 2.0 * (1.0 + a.cos()), h / 2.0 * (1.0 + a.sin()))
                })
                .collect();
            // Corners to the millimetre, unless the box is so small that
            // rounding would spoil the hexagon.
            let rounded: Vec<Point> = exact
                .iter()
                .map(|p| Point::new(millimetres(p.x, w), millimetres(p.y, h)))
                .collect();
            let corners = if crate::geometry::polygon::Polygon::new(rounded.clone()).is_ok() {
                rounded
            } else {
                exact
            };
            (Some(Outline::polygon(&corners)), None, None)
        }
        Shape::Concave => (
            Some(poly(&[
                (0.0, 0.0),
                (w, 0.0),
                (w, h / 2.0),
                (w / 2.0, h / 2.0),
                (w / 2.0, h),
                (0.0, h),
            ])),
            None,
            None,
        ),
        Shape::Regions => {
            let named = |id: &str, o: Outline| Outline {
                id: Some(id.to_string()),
                ..o
            };
            (
                None,
                Some(vec![
                    named(
                        "west",
                        poly(&[
                            (0.0, 0.0),
                            (0.4 * w, 0.0),
                            (0.4 * w, 0.5 * h),
                            (0.0, 0.5 * h),
                        ]),
                    ),
                    named(
                        "east",
                        poly(&[(0.5 * w, 0.0), (w, 0.0), (w, 0.35 * h), (0.5 * w, 0.35 * h)]),
                    ),
                    named(
                        "north",
                        poly(&[(0.2 * w, 0.6 * h), (0.9 * w, 0.6 * h), (0.5 * w, h)]),
                    ),
                ]),
                Some(Outline::rectangle(w, h)),
            )
        }
    }
}

/// The scenario `params` describe, without UAVs, validated (but for the
/// empty fleet): its regions, area, layout and parameters.
///
/// # Errors
/// The first [`Invalidity`] of the box or the shaped scenario.
pub fn empty(params: &GenerateParams) -> Result<ScenarioFile, Invalidity> {
    let (region, regions, area) = outlines(params.shape, params.width, params.height, params.seed);
    let scenario = ScenarioFile {
        region,
        regions,
        area,
        layout: (params.layout != LayoutKind::Diagonals).then_some(params.layout),
        sensing_range: Some(params.sensing_range),
        safety_distance: params.safety_distance,
        speed: params.speed,
        uavs: Vec::new(),
        frame: None,
        drawn: None,
        altitude: None,
        layer_spacing: None,
        vertical_speed: None,
        sensor: None,
    };
    // The box itself must be a valid rectangle before shapes are cut in it.
    let boxed = ScenarioFile {
        region: Some(Outline::rectangle(params.width, params.height)),
        regions: None,
        area: None,
        layout: None,
        ..scenario.clone()
    };
    for s in [&boxed, &scenario] {
        if let Some(problem) = s
            .invalidities()
            .into_iter()
            .find(|e| !matches!(e, Invalidity::NoUavs))
        {
            return Err(problem);
        }
    }
    Ok(scenario)
}

/// Generation failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GenerateError {
    /// A parameter breaks a scenario rule.
    #[error("{0}")]
    Invalid(Invalidity),
    /// No packing fits that many UAVs that far apart in the region.
    #[error(
        "at most {most} UAVs fit {safety_distance} m apart in {width} × {height} m (hexagonal packing bound), not {uavs}"
    )]
    CannotFit {
        /// Fleet size asked for.
        uavs: usize,
        /// The packing bound.
        most: usize,
        /// Minimum spacing.
        safety_distance: f64,
        /// Region width.
        width: f64,
        /// Region height.
        height: f64,
    },
    /// The region is too crowded to place the fleet that far apart.
    #[error(
        "could not place {uavs} UAVs at least {safety_distance} m apart in {width} × {height} m after {attempts} draws"
    )]
    Crowded {
        /// Fleet size asked for.
        uavs: usize,
        /// Minimum spacing.
        safety_distance: f64,
        /// Region width.
        width: f64,
        /// Region height.
        height: f64,
        /// Draws made.
        attempts: usize,
    },
}

use crate::geometry::random::unit;

fn millimetres(v: f64, side: f64) -> f64 {
    ((v * 1000.0).round() / 1000.0).min(side)
}

/// The most points that can lie pairwise at least `d` apart in a `w × h`
/// rectangle: disks of radius `d/2` about them are disjoint and lie in the
/// rectangle grown by `d/2` (area `wh + (w + h)d + πd²/4`), and no packing
/// of equal disks in a convex domain is denser than the hexagonal one
/// (`π/√12`, Fejes Tóth). Infinite for `d = 0`.
///
/// # Examples
/// ```
/// use cofre::plan::generate::packing_bound;
/// // A 10 m square holds at most 21 points 3 m apart by this bound.
/// assert_eq!(packing_bound(10.0, 10.0, 3.0).floor(), 21.0);
/// ```
pub fn packing_bound(w: f64, h: f64, d: f64) -> f64 {
    if d.is_nan() || d <= 0.0 {
        return f64::INFINITY;
    }
    let grown = w * h + (w + h) * d + std::f64::consts::PI * d * d / 4.0;
    grown * 2.0 / (3f64.sqrt() * d * d)
}

/// Generates a scenario: UAV starts uniform over the region, pairwise at
/// least the safety distance apart, ids `u1, u2, …`.
///
/// # Errors
/// [`GenerateError::Invalid`] for parameters a scenario may not have (and for
/// fewer UAVs than positions, or more than [`MAX_UAVS`]);
/// [`GenerateError::CannotFit`] at once when no packing holds the fleet
/// ([`packing_bound`]); [`GenerateError::Crowded`] when rejection sampling
/// gives up after `100·N + 10 000` draws (so memory and time stay
/// proportional to `N`).
///
/// # Examples
/// ```
/// use cofre::plan::generate::{generate, GenerateParams};
/// let params = GenerateParams { width: 1000.0, height: 1000.0, sensing_range: 180.0,
///     uavs: None, seed: 7, safety_distance: 3.0, speed: 10.0, ..Default::default() };
/// let a = generate(&params).unwrap();
/// assert_eq!(a.uavs().len(), 16);
/// assert_eq!(a, generate(&params).unwrap()); // same seed, same scenario
/// ```
pub fn generate(params: &GenerateParams) -> Result<Scenario, GenerateError> {
    Scenario::new(generate_file(params)?).map_err(GenerateError::Invalid)
}

/// The positions a scenario of `params` needs filled: how many UAVs it
/// takes (the default `uavs`).
///
/// # Errors
/// As [`empty`].
pub fn positions_needed(params: &GenerateParams) -> Result<usize, Invalidity> {
    let terrain = empty(params)?.build_terrain()?;
    Ok(potential_positions(&terrain, params.sensing_range, params.safety_distance).len())
}

/// [`generate`], before validation: the file, for a caller that edits it
/// (the sweeps' mixed fleets) and validates it after.
///
/// # Errors
/// As [`generate`], but for the final validation.
pub fn generate_file(params: &GenerateParams) -> Result<ScenarioFile, GenerateError> {
    let mut scenario = empty(params).map_err(GenerateError::Invalid)?;
    let terrain = scenario.build_terrain().map_err(GenerateError::Invalid)?;
    let need = potential_positions(&terrain, params.sensing_range, params.safety_distance).len();
    let count = params.uavs.unwrap_or(need);
    if count < need {
        return Err(GenerateError::Invalid(Invalidity::TooFewUavs {
            have: count,
            need,
            fits: Vec::new(),
        }));
    }
    if count > MAX_UAVS {
        return Err(GenerateError::Invalid(Invalidity::TooManyUavs {
            count,
            limit: MAX_UAVS,
        }));
    }
    let most = packing_bound(params.width, params.height, params.safety_distance);
    if count as f64 > most {
        return Err(GenerateError::CannotFit {
            uavs: count,
            most: most.floor() as usize,
            safety_distance: params.safety_distance,
            width: params.width,
            height: params.height,
        });
    }
    let mut seed = [0u8; 32];
    seed[..8].copy_from_slice(&params.seed.to_le_bytes());
    let mut rng = ChaCha8Rng::from_seed(seed);
    let d = params.safety_distance;
    let mut grid = PointGrid::new(d);
    let mut placed: Vec<Point> = Vec::with_capacity(count);
    let limit = 100 * count + 10_000;
    let mut attempts = 0;
    while scenario.uavs.len() < count {
        if attempts == limit {
            return Err(GenerateError::Crowded {
                uavs: count,
                safety_distance: d,
                width: params.width,
                height: params.height,
                attempts,
            });
        }
        attempts += 1;
        let x = millimetres(unit(&mut rng) * params.width, params.width);
        let y = millimetres(unit(&mut rng) * params.height, params.height);
        let p = Point::new(x, y);
        let crowded = grid.near(p, d).any(|i| placed[i].distance(p) < d);
        if !crowded && (params.shape == Shape::Rectangle || terrain.may_start_at(p)) {
            grid.insert(placed.len(), p);
            placed.push(p);
            let id = format!("u{}", scenario.uavs.len() + 1);
            scenario.uavs.push(Uav::new(id, x, y));
        }
    }
    Ok(scenario)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(seed: u64) -> GenerateParams {
        GenerateParams {
            width: 1000.0,
            height: 600.0,
            sensing_range: 100.0,
            uavs: Some(40),
            seed,
            safety_distance: 3.0,
            speed: 10.0,
            ..Default::default()
        }
    }

    #[test]
    fn output_is_valid_and_seeded() {
        let a = generate(&params(1)).unwrap();
        assert_eq!(a.file().check(), Ok(()));
        assert_eq!(a.uavs().len(), 40);
        assert_ne!(a, generate(&params(2)).unwrap());
    }

    /// The stream is frozen: these are the first two starts for seed 42. If
    /// this test fails, experiments published with cofre no longer reproduce.
    #[test]
    fn stream_is_frozen() {
        let a = generate(&params(42)).unwrap();
        let first: Vec<(f64, f64)> = a.uavs()[..2].iter().map(|u| (u.x, u.y)).collect();
        assert_eq!(first, FROZEN_SEED_42);
    }
    const FROZEN_SEED_42: [(f64, f64); 2] = [(348.254, 171.419), (493.472, 220.735)];

    #[test]
    fn crowded_region_fails_cleanly() {
        let p = GenerateParams {
            width: 10.0,
            height: 10.0,
            sensing_range: 5.0,
            uavs: Some(20), // under the packing bound (21), beyond random draws
            seed: 1,
            safety_distance: 3.0,
            speed: 10.0,
            ..Default::default()
        };
        assert!(matches!(generate(&p), Err(GenerateError::Crowded { .. })));
    }

    /// Asking for more UAVs than can fit used to draw `100·N` times before
    /// giving up (hours for a billion); now it is refused before any draw.
    #[test]
    fn impossible_fleets_are_refused_at_once() {
        let mut p = params(1);
        p.uavs = Some(1_000_000_000);
        assert!(matches!(
            generate(&p),
            Err(GenerateError::Invalid(Invalidity::TooManyUavs { .. }))
        ));
        p.uavs = Some(200_000); // 1000 × 600 m holds about 77,000 at 3 m
        let started = std::time::Instant::now();
        assert!(matches!(generate(&p), Err(GenerateError::CannotFit { .. })));
        assert!(started.elapsed().as_secs_f64() < 1.0);
    }

    #[test]
    fn too_few_uavs_is_refused() {
        let mut p = params(1);
        p.uavs = Some(3);
        assert!(matches!(
            generate(&p),
            Err(GenerateError::Invalid(Invalidity::TooFewUavs {
                have: 3,
                ..
            }))
        ));
    }
}
