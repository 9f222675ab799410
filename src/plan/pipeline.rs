//! From a scenario to a plan that can be flown: solve, build, verify,
//! deconflict, verify again, record. What `cofre plan` (and `experiment`,
//! `demo`, `repair`) run.
//!
//! Each step is a module of its own; this one only orders them and
//! enforces the rules that join them: a solver that fixes its timing model
//! (`capt` flies synchronized) is flown with it, the assignment and the
//! distances never change after the solver, and the verification recorded
//! in the plan is the independent verifier's ([`crate::plan::verify`]).

use crate::barrier::potential_positions::Spacing;
use crate::flight::layers::{LayerParams, Layering, assign_layers};
use crate::flight::motion::Trajectory;
use crate::flight::schedule::delay_departures;
use crate::geometry::Point;
use crate::plan::Plan;
use crate::plan::report::{CheckName, Verification};
use crate::plan::scenario::{Scenario, Uav};
use crate::plan::verify::verify_as_planned;
use crate::solvers::mixed_ranges::{Criterion, place_by_class, refine_by_edge};
use crate::solvers::{Instance, SolveError, Solver, Timing};
use std::collections::HashSet;

/// A verified plan and what it took.
#[derive(Clone, Debug)]
pub struct Planned {
    /// The plan, its timing deconflicted and its verification recorded.
    pub plan: Plan,
    /// The solver's own time, seconds (assignment only).
    pub solve_seconds: f64,
}

/// Why no plan was made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The solver flies one timing model only.
    #[error("timing {asked}: solver `{solver}` flies {fixed} only")]
    Timing {
        /// The solver.
        solver: Solver,
        /// The model asked for.
        asked: Timing,
        /// The model it flies.
        fixed: Timing,
    },
    /// The solver refused the instance.
    #[error(transparent)]
    Solve(#[from] SolveError),
}

/// Plans a scenario: solves it, builds the plan, verifies it and resolves
/// its conflicts ([`deconflict`]), and for `capt` records whether CAPT's
/// guarantee applies — what `cofre plan` runs. Set the solver, the timing
/// model and the deconfliction, then call [`Planner::plan`].
///
/// Defaults: [`Solver::Optimal`], the solver's own timing model (`capt`
/// flies synchronized) or else [`Timing::SameSpeed`], and
/// [`DeconflictOptions::default`].
///
/// # Examples
/// ```
/// use cofre::plan::{pipeline::Planner, generate::{generate, GenerateParams}};
/// use cofre::solvers::{Solver, Timing};
/// let s = generate(&GenerateParams { width: 600.0, height: 600.0, sensing_range: 120.0,
///     uavs: None, seed: 5, safety_distance: 3.0, speed: 10.0, ..Default::default() }).unwrap();
/// let planned = Planner::new(&s).plan().unwrap();
/// assert!(planned.plan.summary.complete && planned.plan.summary.certified);
/// // CAPT flies synchronized; asking it for another model is an error.
/// assert!(Planner::new(&s).solver(Solver::Capt).plan().is_ok());
/// assert!(Planner::new(&s).solver(Solver::Capt).timing(Timing::SameSpeed).plan().is_err());
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Planner<'a> {
    scenario: &'a Scenario,
    solver: Solver,
    timing: Option<Timing>,
    deconflict: DeconflictOptions,
}

impl<'a> Planner<'a> {
    /// A planner for `scenario` with the defaults.
    pub fn new(scenario: &'a Scenario) -> Planner<'a> {
        Planner {
            scenario,
            solver: Solver::DEFAULT,
            timing: None,
            deconflict: DeconflictOptions::default(),
        }
    }

    /// Which solver assigns UAVs to positions.
    pub fn solver(self, solver: Solver) -> Planner<'a> {
        Planner { solver, ..self }
    }

    /// The timing model the plan is flown with.
    pub fn timing(self, timing: Timing) -> Planner<'a> {
        Planner {
            timing: Some(timing),
            ..self
        }
    }

    /// How conflicts the timing model leaves are resolved.
    pub fn deconflict(self, options: DeconflictOptions) -> Planner<'a> {
        Planner {
            deconflict: options,
            ..self
        }
    }

    /// Plans: the plan with its verification recorded (it may be
    /// incomplete or unsafe: its summary and verification say so), and
    /// the solver's time.
    ///
    /// # Errors
    /// [`PlanError::Timing`] when the solver flies another timing model
    /// than the one set; [`PlanError::Solve`] when the solver refuses the
    /// instance.
    pub fn plan(&self) -> Result<Planned, PlanError> {
        let (scenario, solver) = (self.scenario, self.solver);
        let fixed = solver.timing();
        let timing = self.timing.or(fixed).unwrap_or(Timing::SameSpeed);
        if let Some(fixed) = fixed
            && fixed != timing
        {
            return Err(PlanError::Timing {
                solver,
                asked: timing,
                fixed,
            });
        }
        plan(scenario, solver, timing, self.deconflict)
    }
}

/// The pipeline itself (see [`Planner`]).
fn plan(
    scenario: &Scenario,
    solver: Solver,
    timing: Timing,
    options: DeconflictOptions,
) -> Result<Planned, PlanError> {
    let terrain = scenario.terrain();
    let starts = scenario.starts();
    let speeds: Vec<f64> = scenario
        .uavs()
        .iter()
        .map(|u| scenario.speed_of(u))
        .collect();
    let started = std::time::Instant::now();
    let (spacing, positions, assignment) = if scenario.mixed_ranges() {
        // Positions and assignment chosen together, by range class.
        let ranges: Vec<f64> = scenario
            .uavs()
            .iter()
            .map(|u| scenario.range_of(u))
            .collect();
        let criterion = if solver == Solver::Bottleneck {
            Criterion::Makespan
        } else {
            Criterion::Distance
        };
        let placed = place_by_class(
            terrain,
            &starts,
            &ranges,
            &speeds,
            scenario.safety_distance(),
            criterion,
            |instance, speeds| solver.solve_fleet(instance, speeds),
        )?;
        // `optimal` answers MUCofRE: it may also mix spacings edge by edge.
        let placed = if solver == Solver::Optimal {
            refine_by_edge(
                terrain,
                &starts,
                &ranges,
                scenario.safety_distance(),
                placed,
            )
        } else {
            placed
        };
        let spacing = placed.spacing.expect("a class's spacing");
        (spacing, placed.positions, placed.assignment)
    } else {
        let positions = scenario.positions();
        let instance = Instance {
            terrain,
            starts: &starts,
            positions: &positions,
        };
        let assignment = solver.solve_fleet(&instance, &speeds)?;
        (
            Spacing::uniform(scenario.sensing_range()),
            positions,
            assignment,
        )
    };
    let solve_seconds = started.elapsed().as_secs_f64();
    let mut plan = Plan::spaced(
        scenario,
        &positions,
        &spacing,
        scenario.mixed_ranges(),
        solver.into(),
        &assignment,
        timing,
    );
    deconflict(&mut plan, scenario, scenario.uavs(), &[], options);
    if solver == Solver::Capt {
        // CAPT's guarantee covers its own plan only: straight legs flown
        // together, with no delay, layer or reassignment.
        let s = &plan.summary;
        let own = s.deconflicted.is_none() && s.layers == 0 && s.delayed == 0;
        let flying: Vec<Point> = plan.moves.iter().map(|m| m.from).collect();
        let goals: Vec<Point> = positions.iter().map(|p| p.point).collect();
        plan.summary.capt_guarantee = Some(
            own && crate::solvers::capt::capt_condition(
                &flying,
                &goals,
                scenario.safety_distance(),
            ),
        );
    }
    Ok(Planned {
        plan,
        solve_seconds,
    })
}

/// How conflicts the timing model leaves are resolved (`--deconflict`),
/// named in lower case.
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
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
pub enum Deconfliction {
    /// Departure delays only (`flight::schedule`).
    Delays,
    /// Every conflicting move on a transit layer, then delays
    /// (`flight::layers`).
    Layers,
    /// A safety-aware assignment in the plane, then delays
    /// (the penalised re-assignment of `solvers::reassign`).
    Reassign,
    /// Delays; layers for what delays cannot fix; reassignment where no
    /// layer is allowed (`max_layers` 0). The default.
    #[default]
    Auto,
}

impl Deconfliction {
    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// How to deconflict.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeconflictOptions {
    /// The mode.
    pub mode: Deconfliction,
    /// The most transit layers (0: none).
    pub max_layers: usize,
}

/// The default number of transit layers allowed.
pub const DEFAULT_MAX_LAYERS: usize = 8;

impl Default for DeconflictOptions {
    fn default() -> Self {
        DeconflictOptions {
            mode: Deconfliction::Auto,
            max_layers: DEFAULT_MAX_LAYERS,
        }
    }
}

/// The fleet of a plan as trajectories: its movers (in move order) and
/// the UAVs of `fleet` that stay where they are.
fn fleet_of(plan: &Plan, fleet: &[Uav]) -> (Vec<Trajectory>, Vec<Point>) {
    let movers: Vec<_> = plan.moves.iter().map(|m| m.trajectory()).collect();
    let moved: HashSet<&str> = plan.moves.iter().map(|m| m.uav.as_str()).collect();
    let stationary: Vec<Point> = fleet
        .iter()
        .filter(|u| !moved.contains(u.id.as_str()))
        .map(Uav::start)
        .collect();
    (movers, stationary)
}

/// Layers for `lift`, then delays on the whole fleet in 3-D; the flights
/// when that resolves every conflict, and the movers still unresolved.
fn layered(
    movers: &[Trajectory],
    stationary: &[Point],
    lift: &[usize],
    scenario: &Scenario,
    max_layers: usize,
) -> Result<(Vec<Trajectory>, Layering), Vec<usize>> {
    let params = LayerParams {
        spacing: scenario.layer_spacing(),
        vertical_speed: scenario.vertical_speed(),
        max_layers,
        safety: scenario.safety_distance(),
    };
    let layering = assign_layers(movers, lift, &params);
    let lifted: Vec<Trajectory> = movers
        .iter()
        .enumerate()
        .map(|(k, &m)| params.lifted(m, layering.layer[k]))
        .collect();
    let schedule = delay_departures(
        &lifted,
        stationary,
        scenario.safety_distance(),
        scenario.fastest(),
    );
    if !schedule.unresolved.is_empty() || !layering.unplaced.is_empty() {
        let mut left = schedule.unresolved;
        left.extend(&layering.unplaced);
        left.sort_unstable();
        left.dedup();
        return Err(left);
    }
    let flown = schedule.flown(&lifted);
    Ok((flown, layering))
}

/// Puts `flown` into the plan's moves (delays against `planned`, the
/// timing model's departures).
fn apply(plan: &mut Plan, planned: &[Trajectory], flown: &[Trajectory], altitude: f64) {
    for ((m, before), after) in plan.moves.iter_mut().zip(planned).zip(flown) {
        m.delay = after.depart - before.depart;
        if m.delay.abs() < 1e-12 {
            m.delay = 0.0;
        }
        m.fly(after, altitude);
    }
    plan.summary.makespan = plan.moves.iter().map(|m| m.arrive).fold(0.0, f64::max);
    plan.summary.delayed = plan.moves.iter().filter(|m| m.delay > 0.0).count();
    let mut heights: Vec<f64> = flown
        .iter()
        .map(|t| t.layer)
        .filter(|&h| h != 0.0)
        .collect();
    heights.sort_by(f64::total_cmp);
    heights.dedup();
    plan.summary.layers = heights.len();
}

/// Verifies `plan` (whose moves start from `fleet`, the state its `bases`
/// leave; the scenario's own fleet and no bases for an ordinary plan) and,
/// when UAVs come too close, resolves what it can as `options` say
/// ([`Deconfliction`]); keeps a repair only if it resolves
/// every conflict (otherwise the plan keeps its timing model's flights and
/// is reported unsafe), verifies again, and records the verdicts in the
/// plan ([`Plan::record_verification`]).
///
/// Delays and layers never change the assignment or the distances;
/// reassignment changes the assignment (never the positions). Returns the
/// final report.
pub fn deconflict(
    plan: &mut Plan,
    scenario: &Scenario,
    fleet: &[Uav],
    bases: &[Plan],
    options: DeconflictOptions,
) -> Verification {
    let mut v = verify_as_planned(scenario, plan, bases);
    if v.conflict_count > 0 {
        let (movers, stationary) = fleet_of(plan, fleet);
        let altitude = scenario.altitude().unwrap_or(0.0);
        let safety = scenario.safety_distance();
        let delays = || delay_departures(&movers, &stationary, safety, scenario.fastest());
        // Every mover in a conflict of the timing model's flights.
        let conflicting = || {
            let all: Vec<Trajectory> = movers
                .iter()
                .copied()
                .chain(stationary.iter().map(|&p| Trajectory::stationary(p)))
                .collect();
            let mut lift = Vec::new();
            crate::flight::separation::for_each_conflict(&all, safety, |e| {
                lift.extend(
                    [e.first, e.second]
                        .into_iter()
                        .filter(|&k| k < movers.len()),
                );
            });
            lift.sort_unstable();
            lift.dedup();
            lift
        };
        let mut outcome: Option<(Vec<Trajectory>, Option<Layering>)> = None;
        match options.mode {
            Deconfliction::Delays => {
                let s = delays();
                if s.unresolved.is_empty() {
                    outcome = Some((s.flown(&movers), None));
                }
            }
            Deconfliction::Layers if options.max_layers > 0 => {
                if let Ok((flown, l)) = layered(
                    &movers,
                    &stationary,
                    &conflicting(),
                    scenario,
                    options.max_layers,
                ) {
                    outcome = Some((flown, Some(l)));
                }
            }
            Deconfliction::Layers => {}
            Deconfliction::Reassign => {
                return reassign(plan, scenario, fleet, bases, 0).unwrap_or_else(|| {
                    plan.record_verification(&v);
                    v
                });
            }
            Deconfliction::Auto => {
                let s = delays();
                if s.unresolved.is_empty() {
                    outcome = Some((s.flown(&movers), None));
                } else if options.max_layers == 0 {
                    if let Some(v) = reassign(plan, scenario, fleet, bases, 0) {
                        return v;
                    }
                } else {
                    // Layers for what the delays could not fix, widened to
                    // whatever is still unresolved, a few times.
                    let mut lift = s.unresolved.clone();
                    for _ in 0..4 {
                        match layered(&movers, &stationary, &lift, scenario, options.max_layers) {
                            Ok((flown, l)) => {
                                outcome = Some((flown, Some(l)));
                                break;
                            }
                            Err(left) => {
                                let before = lift.len();
                                lift.extend(left);
                                lift.sort_unstable();
                                lift.dedup();
                                if lift.len() == before {
                                    break;
                                }
                            }
                        }
                    }
                    if outcome.is_none()
                        && let Ok((flown, l)) = layered(
                            &movers,
                            &stationary,
                            &conflicting(),
                            scenario,
                            options.max_layers,
                        )
                    {
                        outcome = Some((flown, Some(l)));
                    }
                    // Last, another assignment, flown with layers where
                    // delays do not do.
                    if outcome.is_none()
                        && let Some(v) = reassign(plan, scenario, fleet, bases, options.max_layers)
                    {
                        return v;
                    }
                }
            }
        }
        if let Some((flown, layering)) = outcome {
            apply(plan, &movers, &flown, altitude);
            // Delays alone show in `delayed`; layers are recorded.
            plan.summary.deconflicted = layering.map(|l| crate::plan::Deconflicted {
                by: Deconfliction::Layers,
                layers: l.used,
                layer_lower_bound: l.lower_bound,
                extra_distance: 0.0,
            });
            v = verify_as_planned(scenario, plan, bases);
        }
    }
    plan.record_verification(&v);
    v
}

/// Re-solves the assignment with penalties on the legs that stay in
/// conflict ([`crate::solvers::reassign`]), then delays, for a few rounds;
/// replaces the plan's moves with the first that leaves no conflict and
/// returns its verification. `None` when no round succeeds, for a repair
/// plan (its fleet is not the scenario's), or beyond
/// [`crate::solvers::reassign::MAX_PAIRS`].
fn reassign(
    plan: &mut Plan,
    scenario: &Scenario,
    fleet: &[Uav],
    bases: &[Plan],
    max_layers: usize,
) -> Option<Verification> {
    if !bases.is_empty() || plan.repair.is_some() {
        return None;
    }
    let spacing = scenario.spacing_of(plan);
    let positions = scenario.positions_at(&spacing);
    let index_of = |id: &str| -> Option<usize> {
        id.strip_prefix('p')?
            .parse::<usize>()
            .ok()?
            .checked_sub(1)
            .filter(|&i| i < positions.len())
    };
    // Which positions are filled stays the solver's, and who flies (but
    // for the spares below); who goes where changes. Rows: the filled
    // positions; columns: the UAVs that fly.
    let uav_index: std::collections::HashMap<&str, usize> = scenario
        .uavs()
        .iter()
        .enumerate()
        .map(|(i, u)| (u.id.as_str(), i))
        .collect();
    let mut filled = Vec::with_capacity(plan.moves.len());
    let mut flyers = Vec::with_capacity(plan.moves.len());
    for m in &plan.moves {
        filled.push(index_of(&m.position)?);
        flyers.push(*uav_index.get(m.uav.as_str())?);
    }
    if filled.len().saturating_mul(flyers.len()) > crate::solvers::reassign::MAX_PAIRS {
        return None;
    }
    let all_starts = scenario.starts();
    // A UAV that does not fly but stands within the safety distance of a
    // filled position (the paper's greedy leaves such spares) can never be
    // kept apart from whoever flies there, by any wait or layer: it takes
    // that position instead, and the UAV that was to fly there stays put.
    // The one it displaces may stand near another filled position in
    // turn: passes repeat until none changes. Each swap gives one more row
    // a UAV within the safety distance of its position, and no swap takes
    // that away, so there are at most as many as rows.
    let safety = scenario.safety_distance();
    if safety > 0.0 {
        let grid = crate::geometry::point_grid::PointGrid::from_points(&all_starts, safety);
        let mut flying = vec![false; all_starts.len()];
        for &f in &flyers {
            flying[f] = true;
        }
        let mut changed = true;
        while changed {
            changed = false;
            for (row, &p) in filled.iter().enumerate() {
                let goal = positions[p].point;
                if all_starts[flyers[row]].distance(goal) < safety {
                    continue;
                }
                let nearest = grid
                    .near(goal, safety)
                    .filter(|&u| {
                        !flying[u]
                            && all_starts[u].distance(goal) < safety
                            // A mixed fleet's spare must see as far as the
                            // position needs.
                            && scenario.range_of(&scenario.uavs()[u]) >= spacing.need(&positions[p])
                    })
                    .min_by(|&a, &b| {
                        all_starts[a]
                            .distance(goal)
                            .total_cmp(&all_starts[b].distance(goal))
                            .then(a.cmp(&b))
                    });
                if let Some(u) = nearest {
                    flying[flyers[row]] = false;
                    flying[u] = true;
                    flyers[row] = u;
                    changed = true;
                }
            }
        }
    }
    let targets: Vec<Point> = filled.iter().map(|&p| positions[p].point).collect();
    let starts: Vec<Point> = flyers.iter().map(|&u| all_starts[u]).collect();
    let mut base_fates = vec![crate::solvers::Fate::Idle; all_starts.len()];
    for id in &plan.unassigned {
        if let Some(&u) = uav_index.get(id.as_str()) {
            base_fates[u] = crate::solvers::Fate::Unassigned;
        }
    }
    let timing = plan.timing;
    let optimum = plan.summary.total_distance;
    let scale = (optimum / plan.moves.len().max(1) as f64).max(scenario.safety_distance());
    let mut penalty: std::collections::HashMap<(usize, usize), f64> = Default::default();
    // A mixed fleet: no UAV on a position it cannot hold.
    if scenario.mixed_ranges() {
        for (row, &p) in filled.iter().enumerate() {
            let need = spacing.need(&positions[p]);
            for (col, &u) in flyers.iter().enumerate() {
                if scenario.range_of(&scenario.uavs()[u]) < need {
                    penalty.insert((row, col), f64::INFINITY);
                }
            }
        }
    }
    for round in 1..=12 {
        let column_of = crate::solvers::reassign::penalised(&targets, &starts, &penalty).ok()?;
        let mut fates = base_fates.clone();
        for (row, &col) in column_of.iter().enumerate() {
            fates[flyers[col]] = crate::solvers::Fate::Serves(filled[row]);
        }
        let assignment = crate::solvers::Assignment { fates };
        let mut candidate = Plan::spaced(
            scenario,
            &positions,
            &spacing,
            scenario.mixed_ranges(),
            plan.solver,
            &assignment,
            timing,
        );
        let (movers, stationary) = fleet_of(&candidate, fleet);
        let s = delay_departures(
            &movers,
            &stationary,
            scenario.safety_distance(),
            scenario.fastest(),
        );
        let flown: Option<Vec<Trajectory>> = if s.unresolved.is_empty() {
            Some(s.flown(&movers))
        } else if max_layers > 0 {
            layered(&movers, &stationary, &s.unresolved, scenario, max_layers)
                .ok()
                .map(|(f, _)| f)
        } else {
            None
        };
        if let Some(flown) = flown {
            apply(
                &mut candidate,
                &movers,
                &flown,
                scenario.altitude().unwrap_or(0.0),
            );
            candidate.summary.capt_guarantee = plan.summary.capt_guarantee;
            candidate.summary.deconflicted = Some(crate::plan::Deconflicted {
                by: Deconfliction::Reassign,
                layers: candidate.summary.layers,
                layer_lower_bound: 0,
                extra_distance: candidate.summary.total_distance - optimum,
            });
            let v = verify_as_planned(scenario, &candidate, bases);
            if v.conflict_count == 0 && !v.fails(CheckName::Ranges) {
                candidate.record_verification(&v);
                *plan = candidate;
                return Some(v);
            }
        }
        // Make the legs still in conflict dearer, more each round.
        for k in s.unresolved {
            let m = &candidate.moves[k];
            let row = filled
                .iter()
                .position(|&p| Some(p) == index_of(&m.position))?;
            let u = *uav_index.get(m.uav.as_str())?;
            let col = flyers.iter().position(|&f| f == u)?;
            *penalty.entry((row, col)).or_default() += scale * round as f64;
        }
    }
    None
}
