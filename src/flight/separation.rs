//! The least distance between any two UAVs of a fleet at any instant, exact,
//! and every pair that comes closer than the safety distance.
//!
//! Pairs are decided exactly by [`closest_approach`]. A UAV is always on its
//! straight path (waiting at its start, flying, or hovering at its end), so
//! two UAVs whose paths never come within a radius `R` never do either; a
//! segment grid with reach `R` proposes only the pairs whose paths do.
//! `R` starts at twice the safety distance and doubles until some pair is
//! found within it, so the reported minimum is the global one.

use crate::flight::motion::{Trajectory, closest_approach};
use crate::geometry::segment_grid::{Marks, SegmentGrid};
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

/// The most conflicting pairs a [`SeparationReport`] lists; the rest are
/// counted. (A plan of 10,000 identical moves has 50 million conflicting
/// pairs: listing them all would take gigabytes.)
pub const MAX_LISTED: usize = 1000;

/// What [`separation`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct SeparationReport {
    /// The closest pair over all time (`None` with fewer than two UAVs).
    pub closest: Option<Encounter>,
    /// Pairs closer than the safety distance, by (first, second) index: the
    /// first [`MAX_LISTED`] in that order.
    pub conflicts: Vec<Encounter>,
    /// How many pairs are closer than the safety distance in all.
    pub conflict_count: usize,
}

/// Checks every pair of `trajectories` against `safety`.
///
/// Returns the global closest approach, the number of pairs below `safety`
/// and the first [`MAX_LISTED`] of them. Identical trajectories are decided
/// once per group (their pairs are counted, not enumerated), so memory is
/// `O(n + MAX_LISTED)` and a fleet of copies costs no more than one UAV.
/// Complexity otherwise as [`for_each_conflict`].
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::flight::motion::Trajectory;
/// use cofre::flight::separation::separation;
/// let a = Trajectory::planar(Point::new(0.0, 0.0), Point::new(10.0, 0.0), 0.0, 1.0);
/// let b = Trajectory::stationary(Point::new(5.0, 1.0));
/// let r = separation(&[a, b], 3.0);
/// assert_eq!(r.closest.unwrap().distance, 1.0);
/// assert_eq!(r.conflicts.len(), 1);
/// // A thousand copies of one flight: half a million conflicting pairs, counted.
/// let r = separation(&vec![a; 1000], 3.0);
/// assert_eq!((r.conflict_count, r.conflicts.len()), (499_500, 1000));
/// ```
pub fn separation(trajectories: &[Trajectory], safety: f64) -> SeparationReport {
    let mut conflicts: Vec<Encounter> = Vec::new();
    let mut conflict_count = 0usize;
    let keep = |list: &mut Vec<Encounter>, e: Encounter| {
        list.push(e);
        if list.len() >= 2 * MAX_LISTED {
            list.sort_by_key(|c| (c.first, c.second));
            list.truncate(MAX_LISTED);
        }
    };
    let closest = group_conflicts(trajectories, safety, |a, b, c| {
        let pairs = if std::ptr::eq(a, b) {
            a.len() * (a.len() - 1) / 2
        } else {
            a.len() * b.len()
        };
        conflict_count = conflict_count.saturating_add(pairs);
        // List the pairs with the lowest indices of the two groups; a group
        // larger than the list gives its first members only.
        let take = |g: &[usize]| g.iter().copied().take(2 * MAX_LISTED).collect::<Vec<_>>();
        let (xs, ys) = (take(a), take(b));
        for (k, &x) in xs.iter().enumerate() {
            let others: &[usize] = if std::ptr::eq(a, b) {
                &xs[k + 1..]
            } else {
                &ys
            };
            for &y in others {
                let (first, second) = (x.min(y), x.max(y));
                keep(
                    &mut conflicts,
                    Encounter {
                        first,
                        second,
                        distance: c.distance,
                        time: c.time,
                    },
                );
            }
        }
    });
    conflicts.sort_by_key(|c| (c.first, c.second));
    conflicts.truncate(MAX_LISTED);
    SeparationReport {
        closest,
        conflicts,
        conflict_count,
    }
}

/// Calls `visit` with every pair of `trajectories` closer than `safety` at
/// some instant (each pair once, `first < second`, in no particular order),
/// and returns the global closest approach (`None` with fewer than two
/// UAVs).
///
/// Complexity: the grid cells each path crosses, plus one exact test per
/// pair of paths within `R` of each other (near-linear for a fleet moving
/// in), plus one call per conflicting pair; memory `O(n)`.
pub fn for_each_conflict(
    trajectories: &[Trajectory],
    safety: f64,
    mut visit: impl FnMut(Encounter),
) -> Option<Encounter> {
    group_conflicts(trajectories, safety, |a, b, c| {
        for (k, &x) in a.iter().enumerate() {
            let others = if std::ptr::eq(a, b) { &a[k + 1..] } else { b };
            for &y in others {
                visit(Encounter {
                    first: x.min(y),
                    second: x.max(y),
                    distance: c.distance,
                    time: c.time,
                });
            }
        }
    })
}

/// For each trajectory, the others whose horizontal paths may come within
/// `reach` of its own (a superset: every pair that does is listed, both
/// ways). Pairs between two stationary trajectories are left out when
/// `skip_still` is set. Because a UAV's horizontal path never changes when
/// its timing does (delays) or when it leaves the plane (layers), these
/// lists bound every conflict a repair can create: it need only look at
/// them again. Complexity as [`for_each_conflict`]'s broad phase.
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::flight::motion::Trajectory;
/// use cofre::flight::separation::near_pairs;
/// let a = Trajectory::planar(Point::new(0.0, 0.0), Point::new(100.0, 0.0), 0.0, 10.0);
/// let b = Trajectory::stationary(Point::new(50.0, 2.0));
/// let c = Trajectory::stationary(Point::new(50.0, 500.0));
/// let near = near_pairs(&[a, b, c], 3.0, true);
/// assert_eq!((near[0].as_slice(), near[1].as_slice()), (&[1u32][..], &[0u32][..]));
/// assert!(near[2].is_empty());
/// ```
pub fn near_pairs(trajectories: &[Trajectory], reach: f64, skip_still: bool) -> Vec<Vec<u32>> {
    let n = trajectories.len();
    let mut near: Vec<Vec<u32>> = vec![Vec::new(); n];
    if n < 2 {
        return near;
    }
    let (mut lo, mut hi) = (
        Point::new(f64::INFINITY, f64::INFINITY),
        Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for t in trajectories {
        let (a, b) = t.bounds();
        lo = Point::new(lo.x.min(a.x), lo.y.min(a.y));
        hi = Point::new(hi.x.max(b.x), hi.y.max(b.y));
    }
    let still = |t: &Trajectory| t.from == t.to;
    let mut grid = SegmentGrid::with_reach(lo.x, lo.y, hi.x, hi.y, n, reach.max(0.0));
    for t in trajectories {
        grid.insert(Segment::new(t.from, t.to));
    }
    let earlier = grid.map_earlier(|i, earlier| {
        let t = &trajectories[i];
        let kept = earlier.iter().copied();
        kept.filter(|&j| !(skip_still && still(t) && still(&trajectories[j])))
            .map(|j| j as u32)
            .collect::<Vec<u32>>()
    });
    for (i, list) in earlier.into_iter().enumerate() {
        for j in list {
            near[i].push(j);
            near[j as usize].push(i as u32);
        }
    }
    for list in &mut near {
        list.sort_unstable();
    }
    near
}

/// The bits of a trajectory, for grouping exact copies.
fn bits(t: &Trajectory) -> [u64; 10] {
    [
        t.from.x,
        t.from.y,
        t.to.x,
        t.to.y,
        t.depart,
        t.arrive,
        t.layer,
        t.climb,
        t.accel,
        t.vertical_accel,
    ]
    .map(|v| (v + 0.0).to_bits())
}

/// The engine: trajectories grouped into exact copies (members ascending);
/// `visit(a, b, closest)` for every pair of groups closer than `safety`
/// (`a` and `b` the same slice for the pairs within one group). Returns the
/// global closest pair.
fn group_conflicts(
    trajectories: &[Trajectory],
    safety: f64,
    mut visit: impl FnMut(&[usize], &[usize], crate::flight::motion::Closest),
) -> Option<Encounter> {
    let n = trajectories.len();
    let mut index: std::collections::HashMap<[u64; 10], usize> = std::collections::HashMap::new();
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (i, t) in trajectories.iter().enumerate() {
        let g = *index.entry(bits(t)).or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[g].push(i);
    }
    let reps: Vec<Trajectory> = groups.iter().map(|g| trajectories[g[0]]).collect();
    let mut closest: Option<Encounter> = None;
    let offer = |e: Encounter, closest: &mut Option<Encounter>| {
        if closest.is_none_or(|b| (e.distance, e.first, e.second) < (b.distance, b.first, b.second))
        {
            *closest = Some(e);
        }
    };
    // Copies are together all the time: distance 0 from the start.
    let zero = crate::flight::motion::Closest {
        distance: 0.0,
        time: 0.0,
    };
    for g in &groups {
        if g.len() >= 2 {
            offer(
                Encounter {
                    first: g[0],
                    second: g[1],
                    distance: 0.0,
                    time: 0.0,
                },
                &mut closest,
            );
            if safety > 0.0 {
                visit(g, g, zero);
            }
        }
    }
    if reps.len() < 2 {
        return if n >= 2 { closest } else { None };
    }
    let (mut lo, mut hi) = (
        Point::new(f64::INFINITY, f64::INFINITY),
        Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for t in &reps {
        let (a, b) = t.bounds();
        lo = Point::new(lo.x.min(a.x), lo.y.min(a.y));
        hi = Point::new(hi.x.max(b.x), hi.y.max(b.y));
    }
    let mut radius = if safety > 0.0 { 2.0 * safety } else { 1.0 };
    let mut first_pass = true;
    loop {
        let mut best: Option<Encounter> = None;
        let mut grid = SegmentGrid::with_reach(lo.x, lo.y, hi.x, hi.y, reps.len(), radius);
        for t in &reps {
            grid.insert(Segment::new(t.from, t.to));
        }
        // Each representative against the earlier ones, in parallel: the
        // closest of its pairs, and (first pass) whether it has conflicts;
        // those are visited below, in the order of one pass, by going over
        // its pairs again (so that memory stays O(n) however many there are).
        let met = grid.map_earlier(|i, earlier| {
            let mut mine: Option<Encounter> = None;
            let mut conflicts = false;
            for &j in earlier {
                let c = closest_approach(&reps[i], &reps[j]);
                conflicts |= first_pass && c.distance < safety;
                let (x, y) = (groups[j][0], groups[i][0]);
                offer(
                    Encounter {
                        first: x.min(y),
                        second: x.max(y),
                        distance: c.distance,
                        time: c.time,
                    },
                    &mut mine,
                );
            }
            (mine, conflicts)
        });
        let mut marks = Marks::new(reps.len());
        for (i, (mine, conflicts)) in met.into_iter().enumerate() {
            if conflicts {
                grid.each_earlier(i, &mut marks, |j| {
                    let c = closest_approach(&reps[i], &reps[j]);
                    if c.distance < safety {
                        visit(&groups[j], &groups[i], c);
                    }
                });
            }
            if let Some(e) = mine {
                offer(e, &mut best);
            }
        }
        // Conflicts are all found on the first pass (its reach is twice the
        // safety distance); later passes only look farther for the closest.
        let settled = best.is_some_and(|c| c.distance < radius);
        if settled || !radius.is_finite() {
            if let Some(b) = best {
                offer(b, &mut closest);
            }
            return closest;
        }
        radius *= 2.0;
        first_pass = false;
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
                Trajectory::planar(from, to, depart, depart + from.distance(to) / 10.0)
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
