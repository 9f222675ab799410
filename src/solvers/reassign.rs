//! A safety-aware assignment in the plane: the least total distance plus
//! penalties on the (position, UAV) pairs whose flights were found to
//! conflict, for an iterated penalised assignment (the pipeline adds the
//! penalties round by round; see [`crate::plan::pipeline`]).
//!
//! With no penalty it is the exact MUCofRE optimum of the dense solver
//! ([`super::lap`]); each penalty makes one pair dearer, so the next
//! solution moves away from the legs that conflicted, at the least extra
//! distance the penalties allow. It is a heuristic for safety (nothing
//! bounds the rounds a fleet needs) and exact for what it optimises.
//! Dense: `O(n·k)` costs per round, so instances are limited to
//! [`MAX_PAIRS`].

use super::lap::{LapError, assign_costs};
use crate::geometry::Point;
use std::collections::HashMap;

/// The most position × UAV pairs reassignment takes (1,000 × 1,000).
pub const MAX_PAIRS: usize = 1_000_000;

/// The UAV of each target: least total `distance + penalty`.
///
/// # Errors
/// As [`assign_costs`]: fewer UAVs than targets.
///
/// (The unit test `example_penalised` shows it at work.)
pub fn penalised(
    targets: &[Point],
    starts: &[Point],
    penalty: &HashMap<(usize, usize), f64>,
) -> Result<Vec<usize>, LapError> {
    assign_costs(targets.len(), starts.len(), |t, u| {
        targets[t].distance(starts[u]) + penalty.get(&(t, u)).copied().unwrap_or(0.0)
    })
}

#[cfg(test)]
mod examples {
    #[allow(unused_imports)]
    use super::*;

    #[test]
    fn example_penalised() {
        use crate::geometry::Point;
        use crate::solvers::reassign::penalised;
        use std::collections::HashMap;
        let targets = [Point::new(0.0, 0.0), Point::new(10.0, 0.0)];
        let starts = [Point::new(1.0, 0.0), Point::new(9.0, 0.0)];
        assert_eq!(
            penalised(&targets, &starts, &HashMap::new()).unwrap(),
            vec![0, 1]
        );
        // A heavy penalty on (target 0, UAV 0) swaps them.
        let p = HashMap::from([((0, 0), 100.0)]);
        assert_eq!(penalised(&targets, &starts, &p).unwrap(), vec![1, 0]);
    }
}
