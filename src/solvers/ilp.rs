//! The paper's ILP (§IV-D), made linear and exact, solved by a pure-Rust
//! MILP back end (`good_lp` with `microlp`): no C library needed.
//!
//! Binary `X[i,p]` (UAV `i` flies to position `p`); every position gets
//! exactly one UAV; every UAV at most one position; for every pair of moves
//! `(i → p, j → q)` whose closed segments meet (crossing, touching or
//! overlapping — the greedy's criterion), `X[i,p] + X[j,q] ≤ 1`; minimise
//! `Σ δ[i,p]·X[i,p]`. The paper's `Y` and `Z` variables are folded into these
//! constraints. Its role is the independent proof, in tests, that `optimal`
//! reaches the paper's constrained optimum.

#[cfg(feature = "ilp")]
use super::Fate;
use super::{Assignment, Instance, SolveError};
#[cfg(feature = "ilp")]
use crate::geometry::{Segment, segment_relation};
#[cfg(feature = "ilp")]
use good_lp::{
    Expression, ProblemVariables, Solution, SolverModel, Variable, constraint, microlp, variable,
};

/// The largest `positions × UAVs` the ILP accepts.
pub const MAX_PAIRS: usize = 256;

/// Solves the paper's ILP exactly.
///
/// Returns the least-total assignment filling every position in which no two
/// trajectories meet at all. Complexity: exponential in the worst case
/// (branch and bound); `O((n·k)²)` conflict constraints.
///
/// # Errors
/// [`SolveError::TooLarge`] when `positions × UAVs` exceeds [`MAX_PAIRS`];
/// [`SolveError::Infeasible`] when every assignment has two meeting
/// trajectories (for example, two UAVs on a diagonal before its positions).
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::barrier::potential_positions::potential_positions;
/// use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
/// use cofre::solvers::{ilp, Instance};
/// let terrain = Terrain::single(Region::new(100.0, 100.0), LayoutKind::Diagonals).unwrap();
/// let positions = potential_positions(&terrain, 80.0, 3.0);
/// let starts = [Point::new(60.0, 90.0), Point::new(95.0, 40.0), Point::new(40.0, 5.0), Point::new(10.0, 50.0)];
/// let a = ilp(&Instance { terrain: &terrain, starts: &starts, positions: &positions }).unwrap();
/// assert_eq!(a.fates.len(), 4);
/// ```
pub fn ilp(instance: &Instance<'_>) -> Result<Assignment, SolveError> {
    let (k, n) = (instance.starts.len(), instance.positions.len());
    if k.saturating_mul(n) > MAX_PAIRS {
        return Err(SolveError::TooLarge {
            solver: "ilp",
            what: "position × UAV pairs",
            size: k.saturating_mul(n),
            limit: MAX_PAIRS,
        });
    }
    solve(instance, k, n)
}

/// Without the `ilp` feature there is no back end.
#[cfg(not(feature = "ilp"))]
fn solve(_: &Instance<'_>, _: usize, _: usize) -> Result<Assignment, SolveError> {
    Err(SolveError::Backend {
        solver: "ilp",
        message: "cofre was built without the `ilp` feature".into(),
    })
}

#[cfg(feature = "ilp")]
fn solve(instance: &Instance<'_>, k: usize, n: usize) -> Result<Assignment, SolveError> {
    let segment =
        |i: usize, p: usize| Segment::new(instance.starts[i], instance.positions[p].point);
    let mut vars = ProblemVariables::new();
    let x: Vec<Vec<Variable>> = (0..k)
        .map(|_| (0..n).map(|_| vars.add(variable().binary())).collect())
        .collect();
    let objective: Expression = (0..k)
        .flat_map(|i| (0..n).map(move |p| (i, p)))
        .map(|(i, p)| segment(i, p).length() * x[i][p])
        .sum();
    let mut model = vars.minimise(objective).using(microlp);
    for p in 0..n {
        let filled: Expression = x.iter().map(|row| row[p]).sum();
        model = model.with(constraint!(filled == 1));
    }
    for row in &x {
        let used: Expression = row.iter().copied().sum();
        model = model.with(constraint!(used <= 1));
    }
    for i in 0..k {
        for j in i + 1..k {
            for p in 0..n {
                for q in 0..n {
                    if p != q && segment_relation(&segment(i, p), &segment(j, q)).intersects() {
                        model = model.with(constraint!(x[i][p] + x[j][q] <= 1));
                    }
                }
            }
        }
    }
    let solution = model.solve().map_err(|e| match e {
        good_lp::ResolutionError::Infeasible => SolveError::Infeasible { solver: "ilp" },
        other => SolveError::Backend {
            solver: "ilp",
            message: other.to_string(),
        },
    })?;
    let mut fates = vec![Fate::Idle; k];
    for (i, row) in x.iter().enumerate() {
        for (p, &var) in row.iter().enumerate() {
            if solution.value(var) > 0.5 {
                fates[i] = Fate::Serves(p);
            }
        }
    }
    Ok(Assignment { fates })
}
