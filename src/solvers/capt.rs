//! CAPT (Turpin, Michael and Kumar, "Concurrent assignment and planning of
//! trajectories for multiple robots", IJRR 2014): the assignment of least
//! total **squared** distance, flown with synchronized timing (all depart
//! together and arrive together). For robots of radius `R` it is proven
//! collision-free when all starts and all goals are pairwise more than
//! `2√2·R` apart; with safety distance `d = 2R` that is `√2·d`
//! ([`capt_condition`]).

use super::lap::{LapError, assign_by};
use super::{Assignment, Instance};
use crate::geometry::Point;
use crate::geometry::point_grid::close_pairs;
use std::ops::ControlFlow;

/// Solves CAPT's assignment: least total squared distance, every position
/// filled (with more UAVs than positions, the rest idle).
///
/// Complexity: that of [`super::lap::assign`] (dense).
///
/// # Errors
/// [`LapError::TooFewColumns`] for fewer UAVs than positions.
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::barrier::potential_positions::potential_positions;
/// use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
/// use cofre::solvers::{capt, Instance};
/// let terrain = Terrain::single(Region::new(100.0, 100.0), LayoutKind::Diagonals).unwrap();
/// let positions = potential_positions(&terrain, 80.0, 3.0);
/// let starts = [Point::new(60.0, 90.0), Point::new(95.0, 40.0), Point::new(40.0, 5.0), Point::new(10.0, 50.0)];
/// let a = capt(&Instance { terrain: &terrain, starts: &starts, positions: &positions }).unwrap();
/// assert_eq!(a.fates.len(), 4);
/// ```
pub fn capt(instance: &Instance<'_>) -> Result<Assignment, LapError> {
    let targets: Vec<Point> = instance.positions.iter().map(|p| p.point).collect();
    let solution = assign_by(&targets, instance.starts, f64::INFINITY, |a, b| {
        a.distance_squared(b)
    })?;
    Ok(Assignment::from_hosts(
        &solution.column_of_row,
        instance.starts.len(),
    ))
}

/// True when CAPT's guarantee applies: the starts of the UAVs that fly, and
/// all the positions, are pairwise more than `√2 · safety` apart.
pub fn capt_condition(starts: &[Point], goals: &[Point], safety: f64) -> bool {
    let spacing = std::f64::consts::SQRT_2 * safety;
    let mut ok = true;
    for set in [starts, goals] {
        close_pairs(set, spacing * (1.0 + 1e-12), &mut |_, _, _| {
            ok = false;
            ControlFlow::Break(())
        });
    }
    ok
}
