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
//! and `seed`, and each row's numbers are what `cofre plan --solver S
//! --timing T` reports for it (the tests check both).

pub mod config;
pub mod csv;
pub mod plot;
pub mod summary;

pub use config::{ConfigError, Sweep};

use crate::barrier::layout::LayoutKind;
use crate::plan::Plan;
use crate::plan::generate::{GenerateParams, Shape, generate};
use crate::plan::pipeline::{DeconflictOptions, Deconfliction, PlanError, plan_with};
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
}

impl Job {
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
}

impl Measures {
    fn of(plan: &Plan, solve_seconds: f64) -> Measures {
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
            extra_makespan: (s.makespan - undelayed_makespan(plan)).max(0.0),
        }
    }
}

/// The last arrival under the plan's timing model alone, for its
/// assignment: no delay, no layer.
fn undelayed_makespan(plan: &Plan) -> f64 {
    let longest = plan.moves.iter().map(|m| m.distance).fold(0.0, f64::max);
    if plan.speed > 0.0 {
        longest / plan.speed
    } else {
        0.0
    }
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
                            let Ok(empty) = crate::plan::generate::empty(&params) else {
                                continue;
                            };
                            let positions = empty.positions().len();
                            for &fleet_factor in &sweep.fleet_factors {
                                let uavs = ((fleet_factor * positions as f64).round() as usize)
                                    .max(positions);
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
                                    },
                                });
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
    let scenario = match generate(&job.params()) {
        Ok(s) => s,
        Err(e) => {
            return runs
                .iter()
                .flat_map(|&r| modes.iter().map(move |&d| (r, d)))
                .map(|(r, d)| row(r, d, Outcome::Error(format!("generate: {e}"))))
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
            let outcome = match plan_with(&scenario, solver, timing, options) {
                Ok(p) => Outcome::Solved(Measures::of(&p.plan, p.solve_seconds)),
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
    let cells = cells(sweep);
    let runs = runs(sweep);
    let done = AtomicUsize::new(0);
    let seeds = sweep.seeds as usize;
    let total = cells.len() * seeds;
    let per_job: Vec<Vec<Row>> = (0..total)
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
