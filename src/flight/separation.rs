//! The least distance between any two UAVs of a fleet at any instant, exact,
//! and every pair that comes closer than the safety distance.
//!
//! Pairs are decided exactly by [`closest_approach`]. A UAV is always on its
//! straight path (waiting at its start, flying, or hovering at its end), so
//! two UAVs whose paths never come within a radius `R` never do either; a
//! [`SegmentGrid`] with reach `R` proposes only the pairs whose paths do.
//! `R` starts at twice the safety distance and doubles until some pair is
//! found within it, so the reported minimum is the global one.

use crate::flight::motion::{Trajectory, closest_approach};
use crate::geometry::segment_grid::SegmentGrid;
use crate::geometry::{Point, Segment};

/// Two UAVs at their closest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Encounter {
    /// The first UAV (index into the trajectories).
    pub first: usize,
    /// The second UAV.
    pub second: usize,
    /// Their least distance, metres.
    pub distance: f64,
    /// When it occurs, seconds.
    pub time: f64,
}

/// What [`separation`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct SeparationReport {
    /// The closest pair over all time (`None` with fewer than two UAVs).
    pub closest: Option<Encounter>,
    /// Every pair closer than the safety distance, by first index.
    pub conflicts: Vec<Encounter>,
}

/// Checks every pair of `trajectories` against `safety`.
///
/// Returns the global closest approach and all pairs below `safety`.
/// Complexity: the grid cells each path crosses, plus one exact test per
/// pair of paths within `R` of each other (near-linear for a fleet moving in).
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::flight::motion::Trajectory;
/// use cofre::flight::separation::separation;
/// let a = Trajectory { from: Point::new(0.0, 0.0), to: Point::new(10.0, 0.0), depart: 0.0, arrive: 1.0 };
/// let b = Trajectory::stationary(Point::new(5.0, 1.0));
/// let r = separation(&[a, b], 3.0);
/// assert_eq!(r.closest.unwrap().distance, 1.0);
/// assert_eq!(r.conflicts.len(), 1);
/// ```
pub fn separation(trajectories: &[Trajectory], safety: f64) -> SeparationReport {
    let n = trajectories.len();
    let (mut lo, mut hi) = (
        Point::new(f64::INFINITY, f64::INFINITY),
        Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for t in trajectories {
        let (a, b) = t.bounds();
        lo = Point::new(lo.x.min(a.x), lo.y.min(a.y));
        hi = Point::new(hi.x.max(b.x), hi.y.max(b.y));
    }
    let mut radius = if safety > 0.0 { 2.0 * safety } else { 1.0 };
    loop {
        let mut closest: Option<Encounter> = None;
        let mut conflicts = Vec::new();
        if n >= 2 {
            let mut grid = SegmentGrid::with_reach(lo.x, lo.y, hi.x, hi.y, n, radius);
            for (i, t) in trajectories.iter().enumerate() {
                let path = Segment::new(t.from, t.to);
                grid.any_candidate(&path, |j, _| {
                    let c = closest_approach(t, &trajectories[j]);
                    let e = Encounter {
                        first: j,
                        second: i,
                        distance: c.distance,
                        time: c.time,
                    };
                    if c.distance < safety {
                        conflicts.push(e);
                    }
                    if closest.is_none_or(|b| {
                        (e.distance, e.first, e.second) < (b.distance, b.first, b.second)
                    }) {
                        closest = Some(e);
                    }
                    false
                });
                grid.insert(path);
            }
        }
        let settled = closest.is_some_and(|c| c.distance < radius);
        if settled || n < 2 || !radius.is_finite() {
            conflicts.sort_by_key(|c| (c.first, c.second));
            return SeparationReport { closest, conflicts };
        }
        radius *= 2.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point;
    use crate::test_rng::splitmix;

    #[test]
    fn agrees_with_all_pairs() {
        let mut state = 23;
        let mut r = || splitmix(&mut state);
        let fleet: Vec<Trajectory> = (0..300)
            .map(|i| {
                let from = Point::new(r() * 500.0, r() * 500.0);
                if i % 7 == 0 {
                    return Trajectory::stationary(from);
                }
                let to = Point::new(r() * 500.0, r() * 500.0);
                let depart = r() * 4.0;
                Trajectory {
                    from,
                    to,
                    depart,
                    arrive: depart + from.distance(to) / 10.0,
                }
            })
            .collect();
        let report = separation(&fleet, 3.0);
        let mut best = f64::INFINITY;
        let mut below = 0;
        for i in 0..fleet.len() {
            for j in i + 1..fleet.len() {
                let d = closest_approach(&fleet[i], &fleet[j]).distance;
                best = best.min(d);
                below += (d < 3.0) as usize;
            }
        }
        assert_eq!(report.closest.unwrap().distance, best);
        assert_eq!(report.conflicts.len(), below);
        assert!(below > 0, "the fixture should have conflicts");
    }

    #[test]
    fn far_apart_fleets_still_report_the_global_minimum() {
        let fleet = [
            Trajectory::stationary(Point::new(0.0, 0.0)),
            Trajectory::stationary(Point::new(400.0, 0.0)),
            Trajectory::stationary(Point::new(0.0, 250.0)),
        ];
        let r = separation(&fleet, 3.0);
        let c = r.closest.unwrap();
        assert_eq!((c.first, c.second, c.distance), (0, 2, 250.0));
        assert!(r.conflicts.is_empty());
    }
}
