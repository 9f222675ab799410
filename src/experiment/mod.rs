//! The evaluation the paper never had (`cofre experiment`): sweeps over
//! region, range, fleet size, safety distance, solver and timing model, many
//! seeds per cell, every instance generated, solved, verified and timed.
//!
//! - [`config`] holds the sweep ([`Sweep`]), from defaults, a TOML file and
//!   command-line overrides, validated before anything runs;
//! - [`run`] runs instances in parallel, one [`Row`] per instance, solver and
//!   timing model, in a fixed order (same sweep, same numbers, timings aside);
//! - [`csv`] writes `results.csv`;
//! - [`summary`] writes `summary.md` (means and spreads per cell, greedy
//!   against optimal) and builds the charts;
//! - [`plot`] draws SVG line charts.
//!
//! Each instance is exactly what `cofre generate` makes from the row's
//! `width`, `height`, `sensing_range`, `uavs`, `safety_distance`, `speed`
//! and `seed` (with a fleet mix, `fast_fraction > 0`, the first UAVs it
//! draws then fly `fast_factor` times faster: [`Job::scenario`]), and each
//! row's numbers are what `cofre plan --solver S --timing T` reports for it
//! (the tests check both).

pub mod config;
pub mod csv;
pub mod plot;
pub mod summary;

pub use config::{ConfigError, Sweep};

use crate::barrier::layout::LayoutKind;
use crate::plan::Plan;
use crate::plan::generate::{GenerateParams, Shape};
use crate::plan::pipeline::{DeconflictOptions, Deconfliction, PlanError, Planner};
use crate::solvers::Timing;
use crate::solvers::{SolveError, Solver};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// One generated instance of the sweep: a cell and a seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Job {
    /// The regions' shape in the box.
    pub shape: Shape,
    /// Every region's layout.
    pub layout: LayoutKind,
    /// Region width, metres.
    pub width: f64,
    /// Region height, metres.
    pub height: f64,
    /// Sensing range, metres.
    pub sensing_range: f64,
    /// UAVs relative to positions (1 is the paper's `k = n`).
    pub fleet_factor: f64,
    /// Safety distance, metres.
    pub safety_distance: f64,
    /// Speed, m/s.
    pub speed: f64,
    /// Potential positions (Algorithm 1).
    pub positions: usize,
    /// Fleet size: `round(fleet_factor × positions)`.
    pub uavs: usize,
    /// Generator seed.
    pub seed: u64,
    /// The fraction of the fleet flying `fast_factor` times `speed` (the
    /// first UAVs generated: a random subset).
    pub fast_fraction: f64,
    /// How much faster they fly.
    pub fast_factor: f64,
    /// The fraction of the fleet sensing `long_factor` times
    /// `sensing_range` (the last UAVs generated: a random subset).
    pub long_fraction: f64,
    /// How much farther they see.
    pub long_factor: f64,
}

impl Job {
    /// The instance: what `cofre generate` makes from [`Job::params`], with
    /// the first `round(fast_fraction × uavs)` UAVs flying `fast_factor`
    /// times faster and the last `round(long_fraction × uavs)` sensing
    /// `long_factor` times farther.
    ///
    /// # Errors
    /// [`InstanceError`]: what [`crate::plan::generate::generate`] refuses,
    /// or the mixed fleet's first broken rule.
    pub fn scenario(&self) -> Result<crate::plan::scenario::Scenario, InstanceError> {
        let mut s = crate::plan::generate::generate_file(&self.params())
            .map_err(InstanceError::Generate)?;
        let fast = (self.fast_fraction * s.uavs.len() as f64).round() as usize;
        for u in s.uavs.iter_mut().take(fast) {
            u.speed = Some(self.speed * self.fast_factor);
        }
        let long = (self.long_fraction * s.uavs.len() as f64).round() as usize;
        for u in s.uavs.iter_mut().rev().take(long) {
            u.sensing_range = Some(self.sensing_range * self.long_factor);
        }
        crate::plan::scenario::Scenario::new(s).map_err(InstanceError::Invalid)
    }

    /// The generator parameters that make this instance.
    pub fn params(&self) -> GenerateParams {
        GenerateParams {
            width: self.width,
            height: self.height,
            sensing_range: self.sensing_range,
            uavs: Some(self.uavs),
            seed: self.seed,
            safety_distance: self.safety_distance,
            speed: self.speed,
            shape: self.shape,
            layout: self.layout,
        }
    }
}

/// What one solver, flown with one timing model, did on one instance.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The instance.
    pub job: Job,
    /// Solver name.
    pub solver: Solver,
    /// Timing model.
    pub timing: Timing,
    /// How conflicts were resolved.
    pub deconflict: Deconfliction,
    /// The plan's numbers, or why there is none.
    pub outcome: Outcome,
}

/// A solved instance's numbers, or why it was not solved.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Solved and verified.
    Solved(Measures),
    /// The solver refused (the ILP above its size limit).
    TooLarge,
    /// No assignment meets the solver's constraints (the ILP when touching
    /// trajectories cannot be avoided).
    Infeasible,
    /// Generation or solving failed.
    Error(String),
}

/// The numbers of one verified plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Measures {
    /// Sum of move distances, metres.
    pub total_distance: f64,
    /// Longest move, metres.
    pub max_distance: f64,
    /// Latest arrival, seconds.
    pub makespan: f64,
    /// Properly crossing trajectory pairs.
    pub crossings: usize,
    /// UAVs the solver could not place.
    pub unassigned: usize,
    /// Positions left empty.
    pub unfilled: usize,
    /// Least distance between two UAVs at any instant, metres.
    pub min_separation: f64,
    /// UAVs that wait to keep the safety distance.
    pub delayed: usize,
    /// The formation certifies ([`crate::barrier::certificate`]).
    pub certified: bool,
    /// No two UAVs closer than the safety distance.
    pub safe: bool,
    /// Every position filled.
    pub complete: bool,
    /// The solver's own time, seconds (noisy: instances run in parallel).
    pub solve_seconds: f64,
    /// Transit layers used.
    pub layers: usize,
    /// Metres flown beyond the solver's own assignment (reassignment).
    pub extra_distance: f64,
    /// Seconds the last arrival is later than the timing model alone has it
    /// (delays, climbs and descents).
    pub extra_makespan: f64,
    /// How far apart the positions are (the sensing range, or with a range
    /// mix the class the placement chose).
    pub spacing: f64,
    /// UAVs standing on a position.
    pub serving: usize,
}

impl Measures {
    fn of(plan: &Plan, scenario: &crate::plan::scenario::Scenario, solve_seconds: f64) -> Measures {
        let s = &plan.summary;
        Measures {
            total_distance: s.total_distance,
            max_distance: s.max_distance,
            makespan: s.makespan,
            crossings: s.crossings,
            unassigned: plan.unassigned.len(),
            unfilled: plan.unfilled.len(),
            min_separation: s.min_separation.unwrap_or(f64::INFINITY),
            delayed: s.delayed,
            certified: s.certified,
            safe: s.safe,
            complete: s.complete,
            solve_seconds,
            layers: s.layers,
            extra_distance: s.deconflicted.as_ref().map_or(0.0, |d| d.extra_distance),
            extra_makespan: (s.makespan - undelayed_makespan(plan, scenario)).max(0.0),
            spacing: plan.spacing.unwrap_or(plan.sensing_range),
            serving: plan.moves.len(),
        }
    }
}

/// The last arrival under the plan's timing model alone, for its
/// assignment: no delay, no layer.
fn undelayed_makespan(plan: &Plan, scenario: &crate::plan::scenario::Scenario) -> f64 {
    let speed: std::collections::HashMap<&str, f64> = scenario
        .uavs()
        .iter()
        .map(|u| (u.id.as_str(), scenario.speed_of(u)))
        .collect();
    plan.moves
        .iter()
        .map(|m| m.distance / speed.get(m.uav.as_str()).copied().unwrap_or(plan.speed))
        .filter(|t| t.is_finite())
        .fold(0.0, f64::max)
}

/// One cell of a sweep: every parameter but the seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    /// The job of this cell with seed 0 (its `seed` field is unused).
    pub template: Job,
}

/// The cells of a sweep, in their fixed order (in the order of the sweep's
/// lists). Small: the product of the list lengths, without seeds. Cells
/// whose layout cannot be built on their shape are left out.
pub fn cells(sweep: &Sweep) -> Vec<Cell> {
    let mut cells = Vec::new();
    for &width in &sweep.sides {
        for &aspect in &sweep.aspect_ratios {
            let height = width * aspect;
            for &shape in &sweep.shapes {
                for &layout in &sweep.layouts {
                    for &sensing_range in &sweep.sensing_ranges {
                        for &safety_distance in &sweep.safety_distances {
                            let params = GenerateParams {
                                width,
                                height,
                                sensing_range,
                                uavs: None,
                                seed: 0,
                                safety_distance,
                                speed: sweep.speed,
                                shape,
                                layout,
                            };
                            let Ok(positions) = crate::plan::generate::positions_needed(&params)
                            else {
                                continue;
                            };
                            for &fleet_factor in &sweep.fleet_factors {
                                let uavs = ((fleet_factor * positions as f64).round() as usize)
                                    .max(positions);
                                for (&fast_fraction, &long_fraction) in sweep
                                    .fast_fractions
                                    .iter()
                                    .flat_map(|f| sweep.long_fractions.iter().map(move |l| (f, l)))
                                {
                                    cells.push(Cell {
                                        template: Job {
                                            shape,
                                            layout,
                                            width,
                                            height,
                                            sensing_range,
                                            fleet_factor,
                                            safety_distance,
                                            speed: sweep.speed,
                                            positions,
                                            uavs,
                                            seed: 0,
                                            fast_fraction,
                                            fast_factor: sweep.fast_factor,
                                            long_fraction,
                                            long_factor: sweep.long_factor,
                                        },
                                    });
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    cells
}

/// The (shape, layout) pairs a sweep asks for that cannot be built, for
/// the record.
pub fn skipped(sweep: &Sweep) -> Vec<(Shape, LayoutKind)> {
    let mut out = Vec::new();
    for &shape in &sweep.shapes {
        for &layout in &sweep.layouts {
            let params = GenerateParams {
                width: sweep.sides[0],
                height: sweep.sides[0] * sweep.aspect_ratios[0],
                sensing_range: sweep.sensing_ranges[0],
                uavs: None,
                seed: 0,
                safety_distance: sweep.safety_distances[0],
                speed: sweep.speed,
                shape,
                layout,
            };
            if matches!(
                crate::plan::generate::empty(&params),
                Err(crate::plan::scenario::Invalidity::Layout { .. })
            ) {
                out.push((shape, layout));
            }
        }
    }
    out
}

/// How many instances a sweep has: cells × seeds.
pub fn job_count(sweep: &Sweep) -> usize {
    cells(sweep).len().saturating_mul(sweep.seeds as usize)
}

/// The instances of a sweep, in their fixed order (cells in the order of
/// the sweep's lists, seeds innermost), made one at a time: a sweep never
/// holds its whole instance list.
pub fn jobs(sweep: &Sweep) -> impl Iterator<Item = Job> + '_ {
    let cells = cells(sweep);
    let seeds = sweep.seeds;
    let first = sweep.first_seed;
    (0..cells.len()).flat_map(move |c| {
        let template = cells[c].template;
        (0..seeds).map(move |k| Job {
            seed: first + k,
            ..template
        })
    })
}

/// The (solver, timing) pairs run on every instance: each solver with each
/// timing model it can fly (`capt` flies synchronized only).
pub fn runs(sweep: &Sweep) -> Vec<(Solver, Timing)> {
    let mut out = Vec::new();
    for &solver in &sweep.solvers {
        for &timing in &sweep.timings {
            match solver.timing() {
                Some(fixed) if fixed != timing => {}
                _ => out.push((solver, timing)),
            }
        }
        if let Some(fixed) = solver.timing()
            && !sweep.timings.contains(&fixed)
        {
            out.push((solver, fixed));
        }
    }
    out
}

/// Why an instance could not be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InstanceError {
    /// The generator refused its parameters.
    #[error("generate: {0}")]
    Generate(crate::plan::generate::GenerateError),
    /// The generated fleet, mixed, breaks a scenario rule.
    #[error("the scenario: {0}")]
    Invalid(crate::plan::scenario::Invalidity),
}

/// Solves one instance with every (solver, timing) pair and every
/// deconfliction mode (modes innermost).
pub fn run_job(job: &Job, runs: &[(Solver, Timing)], modes: &[Deconfliction]) -> Vec<Row> {
    let row = |(solver, timing): (Solver, Timing), deconflict, outcome| Row {
        job: *job,
        solver,
        timing,
        deconflict,
        outcome,
    };
    let scenario = match job.scenario() {
        Ok(s) => s,
        Err(e) => {
            return runs
                .iter()
                .flat_map(|&r| modes.iter().map(move |&d| (r, d)))
                .map(|(r, d)| row(r, d, Outcome::Error(e.to_string())))
                .collect();
        }
    };
    runs.iter()
        .flat_map(|&r| modes.iter().map(move |&d| (r, d)))
        .map(|((solver, timing), mode)| {
            let options = DeconflictOptions {
                mode,
                ..DeconflictOptions::default()
            };
            let outcome = match Planner::new(&scenario)
                .solver(solver)
                .timing(timing)
                .deconflict(options)
                .plan()
            {
                Ok(p) => Outcome::Solved(Measures::of(&p.plan, &scenario, p.solve_seconds)),
                Err(PlanError::Solve(SolveError::TooLarge { .. })) => Outcome::TooLarge,
                Err(PlanError::Solve(SolveError::Infeasible { .. })) => Outcome::Infeasible,
                Err(e) => Outcome::Error(e.to_string()),
            };
            row((solver, timing), mode, outcome)
        })
        .collect()
}

/// Runs the whole sweep, instances in parallel; `progress(done, total)` is
/// called after each instance (from worker threads). Rows come back in the
/// order of [`jobs`] × [`runs`].
///
/// # Examples
/// ```
/// use cofre::experiment::{Sweep, run};
/// let sweep = Sweep { seeds: 2, sensing_ranges: vec![300.0], ..Sweep::quick() };
/// let rows = run(&sweep, &|_, _| {});
/// let per_instance = cofre::experiment::runs(&sweep).len() * sweep.deconflicts.len();
/// assert_eq!(rows.len(), cofre::experiment::job_count(&sweep) * per_instance);
/// ```
pub fn run(sweep: &Sweep, progress: &(dyn Fn(usize, usize) + Sync)) -> Vec<Row> {
    run_shard(sweep, Shard::WHOLE, progress)
}

/// One of `count` disjoint slices of a sweep (`--shard INDEX/COUNT`,
/// `INDEX` from 1): instance `i` of [`jobs`] belongs to slice
/// `i mod count + 1`, so slices of a sweep are about equally long and
/// every cell is spread over all of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which slice, from 1.
    pub index: usize,
    /// How many slices.
    pub count: usize,
}

impl Shard {
    /// The whole sweep: slice 1 of 1.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };
    /// The most slices a sweep is cut into.
    pub const MAX_COUNT: usize = 1_000_000;

    /// Whether instance `i` (in the order of [`jobs`]) is in this slice.
    pub fn holds(self, i: usize) -> bool {
        i % self.count == self.index - 1
    }
}

/// Text that is not a slice `I/N` of a sweep.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{text:?} is not I/N with 1 <= I <= N <= {}", Shard::MAX_COUNT)]
pub struct ShardError {
    /// The text.
    pub text: String,
}

impl std::str::FromStr for Shard {
    type Err = ShardError;

    /// Reads `I/N` with 1 ≤ I ≤ N ≤ [`Shard::MAX_COUNT`].
    ///
    /// # Examples
    /// ```
    /// use cofre::experiment::Shard;
    /// assert_eq!("2/4".parse::<Shard>(), Ok(Shard { index: 2, count: 4 }));
    /// assert!("0/4".parse::<Shard>().is_err() && "5/4".parse::<Shard>().is_err());
    /// ```
    fn from_str(text: &str) -> Result<Shard, ShardError> {
        let bad = || ShardError {
            text: text.to_string(),
        };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if index == 0 || index > count || count > Shard::MAX_COUNT {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// Runs the instances of one slice of the sweep, as [`run`] runs them all;
/// rows come back in the order of [`jobs`] × [`runs`], restricted to the
/// slice. [`merge`] puts slices back together.
pub fn run_shard(
    sweep: &Sweep,
    shard: Shard,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Vec<Row> {
    let cells = cells(sweep);
    let runs = runs(sweep);
    let done = AtomicUsize::new(0);
    let seeds = sweep.seeds as usize;
    let mine: Vec<usize> = (0..cells.len() * seeds)
        .filter(|&i| shard.holds(i))
        .collect();
    let total = mine.len();
    let per_job: Vec<Vec<Row>> = mine
        .into_par_iter()
        .map(|i| {
            let job = Job {
                seed: sweep.first_seed + (i % seeds) as u64,
                ..cells[i / seeds].template
            };
            let rows = run_job(&job, &runs, &sweep.deconflicts);
            progress(done.fetch_add(1, Ordering::SeqCst) + 1, total);
            rows
        })
        .collect();
    per_job.into_iter().flatten().collect()
}

/// Why slices of a sweep do not make the whole sweep.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MergeError {
    /// A row of no instance of the sweep.
    #[error("row {row} of part {part}: instance (seed {seed}) is not in the sweep")]
    Foreign {
        /// Which part (from 1).
        part: usize,
        /// Which row of it (from 1).
        row: usize,
        /// The row's seed.
        seed: u64,
    },
    /// An instance's rows in another order or of other runs than the
    /// sweep's (solver, timing model, deconfliction mode).
    #[error("instance {instance} (seed {seed}): a row of {found} where the sweep has {expected}")]
    Runs {
        /// The instance's place in [`jobs`] (from 1).
        instance: usize,
        /// Its seed.
        seed: u64,
        /// The row's run.
        found: String,
        /// The sweep's run there.
        expected: String,
    },
    /// An instance whose rows are not exactly the sweep's runs × modes.
    #[error(
        "instance {instance} (seed {seed}): {found} rows in the parts, the sweep has {expected}"
    )]
    Count {
        /// The instance's place in [`jobs`] (from 1).
        instance: usize,
        /// Its seed.
        seed: u64,
        /// Rows found over all parts.
        found: usize,
        /// Rows one instance has.
        expected: usize,
    },
}

/// The bits of a job, for finding it again (every field, exactly).
fn job_key(j: &Job) -> (Shape, LayoutKind, [u64; 10], usize, usize, u64) {
    (
        j.shape,
        j.layout,
        [
            j.width,
            j.height,
            j.sensing_range,
            j.fleet_factor,
            j.safety_distance,
            j.speed,
            j.fast_fraction,
            j.fast_factor,
            j.long_fraction,
            j.long_factor,
        ]
        .map(|v| (v + 0.0).to_bits()),
        j.positions,
        j.uavs,
        j.seed,
    )
}

/// Puts the rows of slices of `sweep` (each in its own order, as
/// [`run_shard`] or [`csv::from_csv`] gives them) back into the order of one
/// [`run`] of the whole sweep.
///
/// # Errors
/// [`MergeError`] when a row belongs to no instance of the sweep, or an
/// instance has missing or repeated rows (a slice left out or given twice).
///
/// # Examples
/// ```
/// use cofre::experiment::{Sweep, Shard, run, run_shard, merge};
/// let sweep = Sweep { seeds: 1, sensing_ranges: vec![250.0, 180.0], ..Sweep::quick() };
/// let parts: Vec<_> = (1..=2).map(|index| run_shard(&sweep, Shard { index, count: 2 }, &|_, _| {})).collect();
/// let merged = merge(&sweep, &parts).unwrap();
/// let whole = run(&sweep, &|_, _| {});
/// let numbers = |rows: &[cofre::experiment::Row]| rows.iter().map(|r| (r.job, r.solver, r.timing)).collect::<Vec<_>>();
/// assert_eq!(numbers(&merged), numbers(&whole));
/// assert!(merge(&sweep, &parts[..1]).is_err());
/// ```
pub fn merge(sweep: &Sweep, parts: &[Vec<Row>]) -> Result<Vec<Row>, MergeError> {
    let runs = runs(sweep);
    // The (solver, timing, mode) of each row of one instance, in order.
    let expected: Vec<(Solver, Timing, Deconfliction)> = runs
        .iter()
        .flat_map(|&(s, t)| sweep.deconflicts.iter().map(move |&d| (s, t, d)))
        .collect();
    let per_job = expected.len();
    let all: Vec<Job> = jobs(sweep).collect();
    // A sweep whose lists repeat a value has identical instances: a row
    // goes to the first of them with room.
    let mut index: std::collections::HashMap<_, Vec<usize>> = std::collections::HashMap::new();
    for (i, j) in all.iter().enumerate() {
        index.entry(job_key(j)).or_default().push(i);
    }
    let mut slots: Vec<Vec<Row>> = vec![Vec::new(); all.len()];
    for (p, rows) in parts.iter().enumerate() {
        for (r, row) in rows.iter().enumerate() {
            let foreign = || MergeError::Foreign {
                part: p + 1,
                row: r + 1,
                seed: row.job.seed,
            };
            let candidates = index.get(&job_key(&row.job)).ok_or_else(foreign)?;
            let i = candidates
                .iter()
                .copied()
                .find(|&i| slots[i].len() < per_job)
                .unwrap_or(candidates[0]);
            slots[i].push(row.clone());
        }
    }
    for (i, (slot, job)) in slots.iter().zip(&all).enumerate() {
        if slot.len() != per_job {
            return Err(MergeError::Count {
                instance: i + 1,
                seed: job.seed,
                found: slot.len(),
                expected: per_job,
            });
        }
        for (row, &(solver, timing, mode)) in slot.iter().zip(&expected) {
            if (row.solver, row.timing, row.deconflict) != (solver, timing, mode) {
                return Err(MergeError::Runs {
                    instance: i + 1,
                    seed: job.seed,
                    found: format!(
                        "{} {} {}",
                        row.solver,
                        row.timing.name(),
                        row.deconflict.name()
                    ),
                    expected: format!("{solver} {} {}", timing.name(), mode.name()),
                });
            }
        }
    }
    Ok(slots.into_iter().flatten().collect())
}
