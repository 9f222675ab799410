//! Assignment solvers: which UAV flies to which potential position.
//!
//! Every solver is a plain function over an [`Instance`] returning an
//! [`Assignment`]; [`Solver`] names them for the command line and files.

pub mod bottleneck;
pub mod capt;
pub mod greedy_point_movement;
pub mod ilp;
pub mod lap;
pub mod line_auction;
pub mod line_bottleneck;
pub mod mixed_ranges;
pub mod optimal;
pub(crate) mod reassign;

use crate::barrier::Terrain;
use crate::barrier::potential_positions::PotentialPosition;
use crate::geometry::Point;

pub use bottleneck::bottleneck;
pub use capt::capt;
pub use greedy_point_movement::greedy_point_movement;
pub use ilp::ilp;
pub use optimal::optimal;

/// How departures and speeds are chosen; named `same-speed` and
/// `synchronized` in files and on the command line.
///
/// # Examples
/// ```
/// use cofre::solvers::Timing;
/// assert_eq!("synchronized".parse::<Timing>(), Ok(Timing::Synchronized));
/// assert_eq!(Timing::SameSpeed.name(), "same-speed");
/// ```
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    serde::Serialize,
    serde::Deserialize,
    strum::Display,
    strum::EnumString,
    strum::IntoStaticStr,
    strum::VariantArray,
)]
#[serde(rename_all = "kebab-case")]
#[strum(serialize_all = "kebab-case")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Timing {
    /// The paper's model: all depart at 0 and fly at the scenario's speed.
    SameSpeed,
    /// All depart at 0 and arrive together at `T = longest move / speed`,
    /// each at its own speed `distance / T`.
    Synchronized,
}

impl Timing {
    /// The name used in plan files and on the command line.
    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// What a plan minimises (`--objective`), named in lower case: the total
/// distance flown (the paper's MUCofRE; every solver but `bottleneck`), or
/// the makespan, the time until the last UAV arrives at its own speed, then
/// the total (`bottleneck`, exactly).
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
pub enum Objective {
    /// Least total distance.
    #[default]
    Distance,
    /// Least time to form, then least total distance.
    Makespan,
}

/// What a solver works on: the field, where the UAVs start and where the
/// barrier needs them.
#[derive(Clone, Copy, Debug)]
pub struct Instance<'a> {
    /// The regions and their layouts (for zones and the lines the auction
    /// searches along).
    pub terrain: &'a Terrain,
    /// UAV starts, in input order.
    pub starts: &'a [Point],
    /// Potential positions, in numbering order.
    pub positions: &'a [PotentialPosition],
}

/// What became of one UAV.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fate {
    /// Flies to the position with this index.
    Serves(usize),
    /// Free positions remained, but the solver found none it could fly to.
    Unassigned,
    /// Not needed: every position was already taken. Stays at its start.
    Idle,
}

/// A solver's answer: one [`Fate`] per UAV, in input order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Assignment {
    /// Indexed like [`Instance::starts`].
    pub fates: Vec<Fate>,
}

impl Assignment {
    /// The assignment in which UAV `column_of_row[p]` serves position `p`
    /// and the rest of the `uavs` UAVs are [`Fate::Idle`] (the inverse of
    /// [`Assignment::hosts`] for a complete assignment).
    ///
    /// # Examples
    /// ```
    /// use cofre::solvers::{Assignment, Fate};
    /// let a = Assignment::from_hosts(&[2, 0], 3);
    /// assert_eq!(a.fates, [Fate::Serves(1), Fate::Idle, Fate::Serves(0)]);
    /// assert_eq!(a.hosts(2), [Some(2), Some(0)]);
    /// ```
    pub fn from_hosts(column_of_row: &[usize], uavs: usize) -> Assignment {
        let mut fates = vec![Fate::Idle; uavs];
        for (p, &uav) in column_of_row.iter().enumerate() {
            fates[uav] = Fate::Serves(p);
        }
        Assignment { fates }
    }

    /// For each position, the UAV serving it, if any.
    pub fn hosts(&self, positions: usize) -> Vec<Option<usize>> {
        let mut hosts = vec![None; positions];
        for (uav, fate) in self.fates.iter().enumerate() {
            if let Fate::Serves(p) = *fate {
                hosts[p] = Some(uav);
            }
        }
        hosts
    }
}

/// A solver, named in lower case as `--solver` and the plan's `solver`
/// field spell it; [`strum::VariantArray::VARIANTS`] lists every solver
/// built, in the order the demo runs them.
///
/// # Examples
/// ```
/// use cofre::solvers::Solver;
/// use strum::VariantArray;
/// assert_eq!("capt".parse::<Solver>(), Ok(Solver::Capt));
/// assert_eq!(Solver::VARIANTS[0], Solver::Optimal);
/// ```
#[derive(
    Clone,
    Copy,
    Debug,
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
pub enum Solver {
    /// The exact MUCofRE optimum: least total distance, never crossing.
    Optimal,
    /// The paper's zone-based Greedy-Point-Movement (Algorithm 2).
    Greedy,
    /// Least longest move, then least total among those.
    Bottleneck,
    /// The paper's ILP, exact, for small instances.
    Ilp,
    /// Least total squared distance, flown synchronized (Turpin et al.).
    Capt,
}

impl Solver {
    /// The default for `cofre plan`.
    pub const DEFAULT: Solver = Solver::Optimal;

    /// The name used on the command line and in plan files.
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// The timing model the solver's plans are flown with, when it fixes one
    /// (`capt` flies synchronized).
    pub fn timing(self) -> Option<Timing> {
        match self {
            Solver::Capt => Some(Timing::Synchronized),
            _ => None,
        }
    }

    /// The solver `cofre plan` runs for an objective and a solver, either
    /// or both asked for: the solver asked for when no objective is (any,
    /// `bottleneck` included) or when it serves the objective; otherwise the
    /// default (`optimal`) for distance and `bottleneck` for makespan.
    ///
    /// # Errors
    /// The solver asked for, when it minimises the other objective asked
    /// for (`bottleneck` for distance, any other for makespan).
    ///
    /// # Examples
    /// ```
    /// use cofre::solvers::{Objective, Solver};
    /// assert_eq!(Solver::for_objective(None, None), Ok(Solver::Optimal));
    /// assert_eq!(Solver::for_objective(Some(Objective::Makespan), None), Ok(Solver::Bottleneck));
    /// assert_eq!(Solver::for_objective(None, Some(Solver::Bottleneck)), Ok(Solver::Bottleneck));
    /// assert_eq!(Solver::for_objective(Some(Objective::Makespan), Some(Solver::Greedy)), Err(Solver::Greedy));
    /// ```
    pub fn for_objective(
        objective: Option<Objective>,
        solver: Option<Solver>,
    ) -> Result<Solver, Solver> {
        match (objective, solver) {
            (None | Some(Objective::Distance), None) => Ok(Solver::DEFAULT),
            (Some(Objective::Distance), Some(Solver::Bottleneck)) => Err(Solver::Bottleneck),
            (None | Some(Objective::Distance), Some(s)) => Ok(s),
            (Some(Objective::Makespan), None | Some(Solver::Bottleneck)) => Ok(Solver::Bottleneck),
            (Some(Objective::Makespan), Some(s)) => Err(s),
        }
    }

    /// The timing model a plan by this solver flies: the one it fixes, else
    /// the one asked for, else `same-speed`.
    ///
    /// # Errors
    /// The timing model the solver fixes, when another was asked for.
    ///
    /// # Examples
    /// ```
    /// use cofre::solvers::{Solver, Timing};
    /// assert_eq!(Solver::Optimal.timing_for(None), Ok(Timing::SameSpeed));
    /// assert_eq!(Solver::Capt.timing_for(Some(Timing::SameSpeed)), Err(Timing::Synchronized));
    /// ```
    pub fn timing_for(self, asked: Option<Timing>) -> Result<Timing, Timing> {
        match (self.timing(), asked) {
            (Some(fixed), Some(t)) if fixed != t => Err(fixed),
            (Some(fixed), _) => Ok(fixed),
            (None, t) => Ok(t.unwrap_or(Timing::SameSpeed)),
        }
    }

    /// Runs the solver.
    ///
    /// # Errors
    /// [`SolveError`] when the solver refuses the instance.
    pub fn solve(self, instance: &Instance<'_>) -> Result<Assignment, SolveError> {
        match self {
            Solver::Optimal => Ok(optimal(instance)?),
            Solver::Greedy => Ok(greedy_point_movement(instance)),
            Solver::Bottleneck => self.solve_fleet(instance, &vec![1.0; instance.starts.len()]),
            Solver::Ilp => ilp(instance),
            Solver::Capt => {
                dense_guard("capt", instance)?;
                Ok(capt(instance)?)
            }
        }
    }
}

impl Solver {
    /// [`Solver::solve`] for a fleet whose UAV `j` flies at `speeds[j]`:
    /// `bottleneck` then minimises the time to form
    /// ([`bottleneck::makespan`]: the longest flight *time*, then the total
    /// distance), which with one speed is its longest-move criterion; the
    /// other solvers minimise distance and ignore speeds.
    ///
    /// # Errors
    /// As [`Solver::solve`].
    ///
    /// # Panics
    /// When `speeds` does not have one positive speed per UAV.
    pub fn solve_fleet(
        self,
        instance: &Instance<'_>,
        speeds: &[f64],
    ) -> Result<Assignment, SolveError> {
        match self {
            // The dense solver wherever it fits (the plans of old files stay
            // the same to the bit); beyond, the line solver.
            Solver::Bottleneck if dense_guard("bottleneck", instance).is_ok() => {
                Ok(bottleneck::makespan(instance, speeds)?)
            }
            Solver::Bottleneck => Ok(line_bottleneck::line_makespan(instance, speeds)?),
            other => other.solve(instance),
        }
    }
}

/// The most position × UAV pairs the dense solvers (`bottleneck`, `capt`)
/// take: 9,000,000 (3,000 × 3,000), beyond which their `O(n·k)` memory and
/// superquadratic time stop being practical; `optimal` has no such limit.
pub const DENSE_MAX_PAIRS: usize = 9_000_000;

fn dense_guard(solver: &'static str, instance: &Instance<'_>) -> Result<(), SolveError> {
    let size = instance
        .positions
        .len()
        .saturating_mul(instance.starts.len());
    if size > DENSE_MAX_PAIRS {
        return Err(SolveError::TooLarge {
            solver,
            what: "position × UAV pairs",
            size,
            limit: DENSE_MAX_PAIRS,
        });
    }
    Ok(())
}

/// A solver refused an instance.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// The instance is larger than the solver handles.
    #[error("solver `{solver}` handles at most {limit} {what}; this instance has {size}")]
    TooLarge {
        /// The solver.
        solver: &'static str,
        /// What is counted.
        what: &'static str,
        /// The instance's size.
        size: usize,
        /// The limit.
        limit: usize,
    },
    /// No assignment satisfies the solver's constraints.
    #[error("solver `{solver}`: no assignment satisfies its constraints")]
    Infeasible {
        /// The solver.
        solver: &'static str,
    },
    /// The assignment back end failed.
    #[error("solver `{solver}`: {message}")]
    Backend {
        /// The solver.
        solver: &'static str,
        /// What it said.
        message: String,
    },
    /// The assignment core refused the instance.
    #[error(transparent)]
    Assignment(#[from] lap::LapError),
}
