//! The sweep: which values of each parameter, from defaults, a TOML file and
//! command-line overrides (each later source replacing whole lists).
//!
//! ```toml
//! sides = [1000.0]              # region width, metres
//! aspect_ratios = [1.0, 0.5]    # height = width × aspect ratio
//! sensing_ranges = [250.0, 180.0, 120.0]
//! fleet_factors = [1.0, 1.5]    # UAVs = round(factor × positions); 1 is k = n
//! safety_distances = [3.0]
//! speed = 10.0
//! solvers = ["optimal", "greedy", "bottleneck", "ilp", "capt"]
//! timings = ["same-speed", "synchronized"]
//! seeds = 20                    # seeds first_seed, first_seed + 1, …
//! first_seed = 0
//! shapes = ["rectangle"]        # rectangle, convex, concave, regions
//! layouts = ["diagonals"]       # diagonals, mst, steiner, perimeter
//! deconflicts = ["auto"]         # delays, layers, reassign, auto
//! ```
//! A cell whose layout cannot be built on its shape (`diagonals` on a
//! concave polygon whose centroid does not see every corner) is left out,
//! and `summary.md` lists it.

use crate::barrier::layout::LayoutKind;
use crate::plan::generate::Shape;
use crate::plan::pipeline::Deconfliction;
use crate::solvers::Solver;
use crate::solvers::Timing;
use serde::Deserialize;
use strum::VariantArray;

/// The most seeds per cell.
pub const MAX_SEEDS: u64 = 100_000;
/// The most instances (cells × seeds) in one sweep.
pub const MAX_INSTANCES: usize = 10_000_000;
/// The most worker threads (`--threads`).
pub const MAX_THREADS: usize = 256;

/// How many cells (instances per seed) a sweep has.
pub fn cell_count(sweep: &Sweep) -> usize {
    [
        sweep.sides.len(),
        sweep.aspect_ratios.len(),
        sweep.shapes.len(),
        sweep.layouts.len(),
        sweep.sensing_ranges.len(),
        sweep.safety_distances.len(),
        sweep.fleet_factors.len(),
        sweep.fast_fractions.len(),
        sweep.long_fractions.len(),
    ]
    .iter()
    .fold(1usize, |a, &b| a.saturating_mul(b))
}

/// A validated sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// Region widths, metres.
    pub sides: Vec<f64>,
    /// Height / width.
    pub aspect_ratios: Vec<f64>,
    /// Sensing ranges, metres.
    pub sensing_ranges: Vec<f64>,
    /// UAVs relative to positions (at least 1).
    pub fleet_factors: Vec<f64>,
    /// Safety distances, metres.
    pub safety_distances: Vec<f64>,
    /// UAV speed, m/s.
    pub speed: f64,
    /// Solvers.
    pub solvers: Vec<Solver>,
    /// Timing models.
    pub timings: Vec<Timing>,
    /// Seeds per cell.
    pub seeds: u64,
    /// The first seed.
    pub first_seed: u64,
    /// Region shapes (in the `side × side·aspect` box).
    pub shapes: Vec<Shape>,
    /// Layouts.
    pub layouts: Vec<LayoutKind>,
    /// How conflicts are resolved (the first is the one the main tables
    /// read; several give a comparison, see [`super::summary`]).
    pub deconflicts: Vec<Deconfliction>,
    /// Fleet mixes: the fraction of UAVs that fly `fast_factor` times the
    /// sweep's speed (0: one speed for all, the paper's fleet).
    pub fast_fractions: Vec<f64>,
    /// How much faster the fast UAVs fly.
    pub fast_factor: f64,
    /// Range mixes: the fraction of UAVs sensing `long_factor` times the
    /// cell's sensing range (0: one range for all, the paper's fleet).
    pub long_fractions: Vec<f64>,
    /// How much farther the long-range UAVs see (at least 1).
    pub long_factor: f64,
}

/// The sweep as written in a file or on the command line: every field
/// optional, names as in the TOML example of the module docs.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Overrides {
    /// `sides`.
    pub sides: Option<Vec<f64>>,
    /// `aspect_ratios`.
    pub aspect_ratios: Option<Vec<f64>>,
    /// `sensing_ranges`.
    pub sensing_ranges: Option<Vec<f64>>,
    /// `fleet_factors`.
    pub fleet_factors: Option<Vec<f64>>,
    /// `safety_distances`.
    pub safety_distances: Option<Vec<f64>>,
    /// `speed`.
    pub speed: Option<f64>,
    /// `solvers`.
    pub solvers: Option<Vec<Solver>>,
    /// `timings`.
    pub timings: Option<Vec<Timing>>,
    /// `seeds`.
    pub seeds: Option<u64>,
    /// `first_seed`.
    pub first_seed: Option<u64>,
    /// `shapes`.
    pub shapes: Option<Vec<Shape>>,
    /// `layouts`.
    pub layouts: Option<Vec<LayoutKind>>,
    /// `deconflicts`.
    pub deconflicts: Option<Vec<Deconfliction>>,
    /// `fast_fractions`.
    pub fast_fractions: Option<Vec<f64>>,
    /// `fast_factor`.
    pub fast_factor: Option<f64>,
    /// `long_fractions`.
    pub long_fractions: Option<Vec<f64>>,
    /// `long_factor`.
    pub long_factor: Option<f64>,
}

/// A sweep that cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// The TOML did not parse or had an unknown or mistyped key.
    #[error("{0}")]
    Parse(String),
    /// A list is empty.
    #[error("`{0}`: the list is empty")]
    Empty(&'static str),
    /// A value is out of its range.
    #[error("`{field}`: {value} {rule}")]
    Value {
        /// The key.
        field: &'static str,
        /// The value, as written.
        value: String,
        /// What it should be.
        rule: &'static str,
    },
    /// A cell whose instances break a scenario rule or a limit.
    #[error(
        "cell width {width} m, height {height} m, range {range} m, safety {safety} m, fleet factor {factor}: {problem}"
    )]
    Cell {
        /// Region width.
        width: f64,
        /// Region height.
        height: f64,
        /// Sensing range.
        range: f64,
        /// Safety distance.
        safety: f64,
        /// Fleet factor.
        factor: f64,
        /// What is wrong.
        problem: String,
    },
    /// The sweep has more instances than [`MAX_INSTANCES`].
    #[error("{count} instances (cells × `seeds`), more than the limit of {limit}")]
    TooManyInstances {
        /// Instances asked for.
        count: u128,
        /// The limit.
        limit: usize,
    },
    /// A sensing range below a safety distance (the scenario rule).
    #[error(
        "`sensing_ranges`: {range} is below the safety distance {safety} (from `safety_distances`)"
    )]
    RangeBelowSafety {
        /// The range.
        range: f64,
        /// The safety distance.
        safety: f64,
    },
}

impl Sweep {
    /// The default sweep (`docs/evaluation.md`): a 1000 m square and a
    /// 1000 × 500 m strip, seven ranges from 250 m down to 7.5 m (about 12
    /// to 380 positions on the square), `k = n` and `k = 1.5 n`, 3 m safety,
    /// every solver, both timing models, 20 seeds. A few minutes on two
    /// cores.
    pub fn default_sweep() -> Sweep {
        Sweep {
            sides: vec![1000.0],
            aspect_ratios: vec![1.0, 0.5],
            sensing_ranges: vec![250.0, 180.0, 120.0, 60.0, 30.0, 15.0, 7.5],
            fleet_factors: vec![1.0, 1.5],
            safety_distances: vec![3.0],
            speed: 10.0,
            solvers: Solver::VARIANTS.to_vec(),
            timings: Timing::VARIANTS.to_vec(),
            seeds: 20,
            first_seed: 0,
            shapes: vec![Shape::Rectangle],
            layouts: vec![LayoutKind::Diagonals],
            deconflicts: vec![Deconfliction::Auto],
            fast_fractions: vec![0.0],
            fast_factor: 2.5,
            long_fractions: vec![0.0],
            long_factor: 1.5,
        }
    }

    /// `--quick`: the square only, two ranges, two seeds — seconds.
    pub fn quick() -> Sweep {
        Sweep {
            aspect_ratios: vec![1.0],
            sensing_ranges: vec![250.0, 120.0],
            seeds: 2,
            ..Sweep::default_sweep()
        }
    }

    /// Parses TOML overrides.
    ///
    /// # Errors
    /// [`ConfigError::Parse`] with the TOML library's message (which names
    /// the key and line).
    #[cfg(feature = "toml")]
    pub fn parse_overrides(text: &str) -> Result<Overrides, ConfigError> {
        toml::from_str(text).map_err(|e| {
            // Name the line and the key, as every other input error does.
            let at = e.span().map(|r| r.start.min(text.len())).unwrap_or(0);
            let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
            let line_no = text[..at].matches('\n').count() + 1;
            let line = text[line_start..].lines().next().unwrap_or("");
            let key = line.split('=').next().unwrap_or("").trim();
            let place = if key.is_empty() || key.starts_with('[') || key.contains(' ') {
                format!("line {line_no}")
            } else {
                format!("line {line_no}, key `{key}`")
            };
            ConfigError::Parse(format!("{place}: {}", e.message()))
        })
    }

    /// Every value of this sweep as overrides: applied to any sweep, they
    /// give this one back (what `sweep.toml` in an experiment folder holds).
    ///
    /// # Examples
    /// ```
    /// use cofre::experiment::Sweep;
    /// let s = Sweep { seeds: 3, ..Sweep::quick() };
    /// assert_eq!(Sweep::default_sweep().with(&s.overrides()).unwrap(), s);
    /// ```
    pub fn overrides(&self) -> Overrides {
        Overrides {
            sides: Some(self.sides.clone()),
            aspect_ratios: Some(self.aspect_ratios.clone()),
            sensing_ranges: Some(self.sensing_ranges.clone()),
            fleet_factors: Some(self.fleet_factors.clone()),
            safety_distances: Some(self.safety_distances.clone()),
            speed: Some(self.speed),
            solvers: Some(self.solvers.clone()),
            timings: Some(self.timings.clone()),
            seeds: Some(self.seeds),
            first_seed: Some(self.first_seed),
            shapes: Some(self.shapes.clone()),
            layouts: Some(self.layouts.clone()),
            deconflicts: Some(self.deconflicts.clone()),
            fast_fractions: Some(self.fast_fractions.clone()),
            fast_factor: Some(self.fast_factor),
            long_fractions: Some(self.long_fractions.clone()),
            long_factor: Some(self.long_factor),
        }
    }

    /// This sweep as a TOML sweep file (`--config` reads it back).
    ///
    /// # Examples
    /// ```
    /// use cofre::experiment::Sweep;
    /// let s = Sweep::quick();
    /// let back = Sweep::parse_overrides(&s.to_toml()).unwrap();
    /// assert_eq!(Sweep::default_sweep().with(&back).unwrap(), s);
    /// ```
    #[cfg(feature = "toml")]
    pub fn to_toml(&self) -> String {
        toml::to_string(&self.overrides()).expect("plain data serializes")
    }

    /// This sweep with `o`'s values put in, validated.
    ///
    /// # Errors
    /// [`ConfigError`] for the first empty list, unknown name or value out
    /// of range.
    ///
    /// # Examples
    /// ```
    /// use cofre::experiment::{Sweep, config::Overrides};
    /// let o = Sweep::parse_overrides("seeds = 3\nsensing_ranges = [200.0]").unwrap();
    /// let s = Sweep::quick().with(&o).unwrap();
    /// assert_eq!((s.seeds, s.sensing_ranges.clone()), (3, vec![200.0]));
    /// let bad = Sweep::parse_overrides("sides = [-5.0]").unwrap();
    /// assert!(Sweep::quick().with(&bad).is_err());
    /// assert!(Sweep::parse_overrides("colour = 1").is_err());
    /// ```
    pub fn with(&self, o: &Overrides) -> Result<Sweep, ConfigError> {
        let pick = |v: &Option<Vec<f64>>, d: &Vec<f64>| v.clone().unwrap_or_else(|| d.clone());
        fn list<T: Clone>(v: &Option<Vec<T>>, d: &[T]) -> Vec<T> {
            v.clone().unwrap_or_else(|| d.to_vec())
        }
        let (solvers, timings) = (
            list(&o.solvers, &self.solvers),
            list(&o.timings, &self.timings),
        );
        let (shapes, layouts) = (
            list(&o.shapes, &self.shapes),
            list(&o.layouts, &self.layouts),
        );
        let deconflicts = list(&o.deconflicts, &self.deconflicts);
        let sweep = Sweep {
            shapes,
            layouts,
            deconflicts,
            sides: pick(&o.sides, &self.sides),
            aspect_ratios: pick(&o.aspect_ratios, &self.aspect_ratios),
            sensing_ranges: pick(&o.sensing_ranges, &self.sensing_ranges),
            fleet_factors: pick(&o.fleet_factors, &self.fleet_factors),
            safety_distances: pick(&o.safety_distances, &self.safety_distances),
            speed: o.speed.unwrap_or(self.speed),
            solvers,
            timings,
            seeds: o.seeds.unwrap_or(self.seeds),
            first_seed: o.first_seed.unwrap_or(self.first_seed),
            fast_fractions: pick(&o.fast_fractions, &self.fast_fractions),
            fast_factor: o.fast_factor.unwrap_or(self.fast_factor),
            long_fractions: pick(&o.long_fractions, &self.long_fractions),
            long_factor: o.long_factor.unwrap_or(self.long_factor),
        };
        sweep.validate()?;
        Ok(sweep)
    }

    fn validate(&self) -> Result<(), ConfigError> {
        let positive = "must be a positive finite number";
        type Rule = fn(f64) -> bool;
        let lists: [(&'static str, &Vec<f64>, &'static str, Rule); 7] = [
            ("sides", &self.sides, positive, |v| v.is_finite() && v > 0.0),
            ("aspect_ratios", &self.aspect_ratios, positive, |v| {
                v.is_finite() && v > 0.0
            }),
            ("sensing_ranges", &self.sensing_ranges, positive, |v| {
                v.is_finite() && v > 0.0
            }),
            (
                "fleet_factors",
                &self.fleet_factors,
                "must be a finite number of at least 1 (k ≥ n)",
                |v| v.is_finite() && v >= 1.0,
            ),
            (
                "safety_distances",
                &self.safety_distances,
                "must be a finite number of at least 0",
                |v| v.is_finite() && v >= 0.0,
            ),
            (
                "fast_fractions",
                &self.fast_fractions,
                "must be a fraction from 0 to 1",
                |v| (0.0..=1.0).contains(&v),
            ),
            (
                "long_fractions",
                &self.long_fractions,
                "must be a fraction from 0 to 1",
                |v| (0.0..=1.0).contains(&v),
            ),
        ];
        for (field, values, rule, ok) in lists {
            if values.is_empty() {
                return Err(ConfigError::Empty(field));
            }
            if let Some(v) = values.iter().find(|v| !ok(**v)) {
                return Err(ConfigError::Value {
                    field,
                    value: v.to_string(),
                    rule,
                });
            }
        }
        if self.solvers.is_empty() {
            return Err(ConfigError::Empty("solvers"));
        }
        if self.shapes.is_empty() {
            return Err(ConfigError::Empty("shapes"));
        }
        if self.layouts.is_empty() {
            return Err(ConfigError::Empty("layouts"));
        }
        if self.deconflicts.is_empty() {
            return Err(ConfigError::Empty("deconflicts"));
        }
        if self.timings.is_empty() {
            return Err(ConfigError::Empty("timings"));
        }
        if !(self.speed.is_finite() && self.speed > 0.0) {
            return Err(ConfigError::Value {
                field: "speed",
                value: self.speed.to_string(),
                rule: positive,
            });
        }
        let fast = self.speed * self.fast_factor;
        if !(self.fast_factor.is_finite()
            && self.fast_factor > 0.0
            && (crate::plan::scenario::MIN_SPEED..=crate::plan::scenario::MAX_SPEED)
                .contains(&fast))
        {
            return Err(ConfigError::Value {
                field: "fast_factor",
                value: crate::geometry::Num(self.fast_factor).to_string(),
                rule: "must be positive, and speed × fast_factor within the speeds a scenario accepts",
            });
        }
        let longest = self.sensing_ranges.iter().copied().fold(0.0, f64::max) * self.long_factor;
        if !(self.long_factor.is_finite()
            && self.long_factor >= 1.0
            && longest <= crate::plan::scenario::MAX_EXTENT)
        {
            return Err(ConfigError::Value {
                field: "long_factor",
                value: crate::geometry::Num(self.long_factor).to_string(),
                rule: "must be at least 1, and sensing range × long_factor within the ranges a scenario accepts",
            });
        }
        if self.seeds == 0 || self.seeds > MAX_SEEDS {
            return Err(ConfigError::Value {
                field: "seeds",
                value: self.seeds.to_string(),
                rule: "must be at least 1 and at most 100000",
            });
        }
        if self.first_seed.checked_add(self.seeds).is_none() {
            return Err(ConfigError::Value {
                field: "first_seed",
                value: self.first_seed.to_string(),
                rule: "leaves no room for `seeds` seeds below 2^64",
            });
        }
        let count = cell_count(self) as u128 * self.seeds as u128;
        if count > MAX_INSTANCES as u128 {
            return Err(ConfigError::TooManyInstances {
                count,
                limit: MAX_INSTANCES,
            });
        }
        for &range in &self.sensing_ranges {
            if let Some(&safety) = self.safety_distances.iter().find(|&&s| range < s) {
                return Err(ConfigError::RangeBelowSafety { range, safety });
            }
        }
        self.validate_cells()
    }

    /// Every cell as the generator will see it: the scenario rules and
    /// limits (position count, fleet size, packing) hold for it, checked
    /// before anything is allocated for the sweep. Cells whose layout cannot
    /// be built on their shape are skipped here (and left out of the run).
    fn validate_cells(&self) -> Result<(), ConfigError> {
        use crate::plan::scenario::{Invalidity, MAX_UAVS};
        for &width in &self.sides {
            for &aspect in &self.aspect_ratios {
                let height = width * aspect;
                for &shape in &self.shapes {
                    for &layout in &self.layouts {
                        for &range in &self.sensing_ranges {
                            for &safety in &self.safety_distances {
                                let cell = |factor: f64, problem: String| ConfigError::Cell {
                                    width,
                                    height,
                                    range,
                                    safety,
                                    factor,
                                    problem,
                                };
                                let params = crate::plan::generate::GenerateParams {
                                    width,
                                    height,
                                    sensing_range: range,
                                    uavs: None,
                                    seed: 0,
                                    safety_distance: safety,
                                    speed: self.speed,
                                    shape,
                                    layout,
                                };
                                let positions =
                                    match crate::plan::generate::positions_needed(&params) {
                                        Ok(n) => n,
                                        Err(Invalidity::Layout { .. }) => continue,
                                        Err(problem) => {
                                            return Err(cell(
                                                self.fleet_factors[0],
                                                problem.to_string(),
                                            ));
                                        }
                                    };
                                for &factor in &self.fleet_factors {
                                    let uavs = (factor * positions as f64).round();
                                    if uavs > MAX_UAVS as f64 {
                                        return Err(cell(
                                            factor,
                                            format!(
                                                "{uavs} UAVs, more than the limit of {MAX_UAVS}"
                                            ),
                                        ));
                                    }
                                    let most =
                                        crate::plan::generate::packing_bound(width, height, safety);
                                    if uavs > most {
                                        return Err(cell(
                                            factor,
                                            format!(
                                                "{uavs} UAVs cannot fit {safety} m apart (at most {})",
                                                most.floor()
                                            ),
                                        ));
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_and_flags_override_whole_lists() {
        let o =
            Sweep::parse_overrides("fleet_factors = [1.0, 2.0]\nsolvers = [\"greedy\"]").unwrap();
        let s = Sweep::default_sweep().with(&o).unwrap();
        assert_eq!(s.fleet_factors, vec![1.0, 2.0]);
        assert_eq!(s.solvers, vec![Solver::Greedy]);
        assert_eq!(s.sensing_ranges, Sweep::default_sweep().sensing_ranges);
    }

    #[test]
    fn bad_sweeps_name_the_key() {
        let cases = [
            ("sensing_ranges = []", "`sensing_ranges`: the list is empty"),
            ("sides = [-1.0]", "`sides`: -1"),
            ("fleet_factors = [0.5]", "`fleet_factors`: 0.5"),
            (
                "solvers = [\"fast\"]",
                "key `solvers`: unknown variant `fast`",
            ),
            ("seeds = 0", "`seeds`: 0"),
            ("sensing_ranges = [2.0]", "2 is below the safety distance 3"),
        ];
        for (text, needle) in cases {
            let e = Sweep::parse_overrides(text)
                .and_then(|o| Sweep::default_sweep().with(&o))
                .unwrap_err()
                .to_string();
            assert!(e.contains(needle), "{text}: {e}");
        }
        let e = Sweep::parse_overrides("colour = 1")
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown field `colour`"), "{e}");
        let e = Sweep::parse_overrides("seeds = \"many\"")
            .unwrap_err()
            .to_string();
        assert!(e.contains("invalid type"), "{e}");
    }
}
