//! From a scenario to a plan that can be flown: solve, build, verify,
//! deconflict, verify again, record. What `cofre plan` (and `experiment`,
//! `demo`, `repair`) run.
//!
//! Each step is a module of its own; this one only orders them and
//! enforces the rules that join them: a solver that fixes its timing model
//! (`capt` flies synchronized) is flown with it, the assignment and the
//! distances never change after the solver, and the verification recorded
//! in the plan is the independent verifier's ([`crate::plan::verify`]).

use crate::flight::schedule::delay_departures;
use crate::geometry::Point;
use crate::plan::Plan;
use crate::plan::report::Verification;
use crate::plan::scenario::{Scenario, Uav};
use crate::plan::verify::verify;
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
    #[error("--timing {asked}: solver `{solver}` flies {fixed} only")]
    Timing {
        /// The solver.
        solver: &'static str,
        /// The model asked for.
        asked: &'static str,
        /// The model it flies.
        fixed: &'static str,
    },
    /// The solver refused the instance.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// The scenario is not valid (validate it first for the file's name).
    #[error("the scenario: {0}")]
    Invalid(#[from] crate::plan::scenario::Invalidity),
}

/// Plans `scenario` with `solver`, flown with `timing`: solves, builds the
/// plan, verifies it and deconflicts its timing ([`deconflict`]), and for
/// `capt` records whether CAPT's guarantee applies.
///
/// Returns the plan with its verification recorded (the plan may be
/// incomplete or unsafe: its summary and verification say so).
///
/// # Errors
/// [`PlanError::Invalid`] for a scenario that does not validate (its
/// first problem); [`PlanError::Timing`] when `solver` flies another
/// timing model; [`PlanError::Solve`] when the solver refuses the
/// instance.
///
/// # Examples
/// ```
/// use cofre::plan::{pipeline::plan, generate::{generate, GenerateParams}};
/// use cofre::solvers::{Solver, Timing};
/// let s = generate(&GenerateParams { width: 600.0, height: 600.0, sensing_range: 120.0,
///     uavs: None, seed: 5, safety_distance: 3.0, speed: 10.0, ..Default::default() }).unwrap();
/// let planned = plan(&s, Solver::Optimal, Timing::SameSpeed).unwrap();
/// assert!(planned.plan.summary.complete && planned.plan.summary.certified);
/// assert!(plan(&s, Solver::Capt, Timing::SameSpeed).is_err());
/// // An invalid scenario is an error, not a panic.
/// let mut bad = s.clone();
/// bad.sensing_range = f64::NAN;
/// assert!(matches!(plan(&bad, Solver::Optimal, Timing::SameSpeed),
///     Err(cofre::plan::pipeline::PlanError::Invalid(_))));
/// ```
pub fn plan(scenario: &Scenario, solver: Solver, timing: Timing) -> Result<Planned, PlanError> {
    if let Some(fixed) = solver.timing()
        && fixed != timing
    {
        return Err(PlanError::Timing {
            solver: solver.name(),
            asked: timing.name(),
            fixed: fixed.name(),
        });
    }
    crate::validation::Validation::check(scenario)?;
    let field = scenario.field();
    let positions = crate::barrier::potential_positions::potential_positions(
        &field,
        scenario.sensing_range,
        scenario.safety_distance,
    );
    let starts = scenario.starts();
    let instance = Instance {
        field: &field,
        starts: &starts,
        positions: &positions,
    };
    let started = std::time::Instant::now();
    let assignment = solver.solve(&instance)?;
    let solve_seconds = started.elapsed().as_secs_f64();
    let mut plan = Plan::new(scenario, &positions, solver.name(), &assignment, timing);
    deconflict(&mut plan, scenario, &scenario.uavs, &[]);
    if solver == Solver::Capt {
        let flying: Vec<Point> = plan.moves.iter().map(|m| m.from).collect();
        let goals: Vec<Point> = positions.iter().map(|p| p.point).collect();
        plan.summary.capt_guarantee = Some(crate::solvers::capt::capt_condition(
            &flying,
            &goals,
            scenario.safety_distance,
        ));
    }
    Ok(Planned {
        plan,
        solve_seconds,
    })
}

/// Verifies `plan` (whose moves start from `fleet`, the state its `bases`
/// leave; the scenario's own fleet and no bases for an ordinary plan); when
/// UAVs come too close, delays departures
/// ([`crate::flight::schedule::delay_departures`]) and, if that resolves
/// every conflict, keeps the delays and verifies again; then records the
/// verdicts in the plan ([`Plan::record_verification`]).
///
/// The assignment and distances never change. Returns the final report.
pub fn deconflict(
    plan: &mut Plan,
    scenario: &Scenario,
    fleet: &[Uav],
    bases: &[Plan],
) -> Verification {
    let mut v = verify(scenario, plan, bases);
    if v.conflict_count > 0 {
        let movers: Vec<_> = plan.moves.iter().map(|m| m.trajectory()).collect();
        let moved: HashSet<&str> = plan.moves.iter().map(|m| m.uav.as_str()).collect();
        let stationary: Vec<Point> = fleet
            .iter()
            .filter(|u| !moved.contains(u.id.as_str()))
            .map(Uav::start)
            .collect();
        let schedule = delay_departures(
            &movers,
            &stationary,
            scenario.safety_distance,
            scenario.speed,
        );
        // A repair that leaves conflicts is not applied: the plan keeps
        // its timing model's departures and is reported unsafe.
        if schedule.unresolved.is_empty() {
            for (m, d) in plan.moves.iter_mut().zip(&schedule.delays) {
                m.depart += d;
                m.arrive += d;
                m.delay = *d;
            }
            plan.summary.makespan = plan.moves.iter().map(|m| m.arrive).fold(0.0, f64::max);
            plan.summary.delayed = plan.moves.iter().filter(|m| m.delay > 0.0).count();
            v = verify(scenario, plan, bases);
        }
    }
    plan.record_verification(&v);
    v
}
