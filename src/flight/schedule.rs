//! Repairing a plan's timing without touching its assignment: departure
//! delays.
//!
//! Starting from the timing model's departures, the earliest remaining
//! conflict (two UAVs closer than the safety distance, decided exactly by
//! [`closest_approach`], in 3-D for moves on transit layers) is resolved by
//! delaying one UAV, until none is left or [`MAX_ROUNDS`] rounds have
//! passed. Who waits depends on what the two are doing at the conflict:
//! - one flies past a spot where the other already hovers: the hovering one
//!   arrives too early, so it departs later, to arrive after the other has
//!   passed;
//! - one flies past a UAV still waiting at its start: the flyer departs
//!   later, until the other has had time to leave;
//! - both fly: the one with the shorter flight waits, by the time it takes
//!   to close the missing distance;
//! - one flies past an idle UAV (which never moves): no delay can help; the
//!   flyer is reported unresolved.
//!
//! Delays only grow. Two UAVs that must each pass where the other waits or
//! hovers cannot both be satisfied; the rounds stop when a delay exceeds ten
//! makespans, and whatever still conflicts is reported unresolved.
//!
//! # Incremental
//! A delay changes a UAV's timing, never its horizontal path, so the pairs
//! that can ever conflict are fixed from the start: those whose paths come
//! within the safety distance ([`near_pairs`]). The conflicts live in an
//! ordered set keyed by (time, first, second); after a delay only the
//! delayed UAV's pairs are decided again. A round costs `O(d log c)` for a
//! UAV with `d` near pairs and `c` live conflicts, not a pass over the
//! fleet, and the rounds give exactly the delays a full re-check each round
//! would.

use crate::flight::motion::{Trajectory, closest_approach};
use crate::flight::separation::near_pairs;
use crate::geometry::{Point, Total};
use std::collections::{BTreeSet, HashMap};

/// The most conflict-resolution rounds before giving up.
pub const MAX_ROUNDS: usize = 5_000;

/// The result of [`delay_departures`].
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    /// The extra wait of each mover, seconds (0 for most).
    pub delays: Vec<f64>,
    /// Movers involved in a conflict that could not be resolved.
    pub unresolved: Vec<usize>,
}

impl Schedule {
    /// `movers` (the trajectories it was computed for) flown with these
    /// delays: each departs and arrives its delay later.
    pub fn flown(&self, movers: &[Trajectory]) -> Vec<Trajectory> {
        movers
            .iter()
            .zip(&self.delays)
            .map(|(t, d)| Trajectory {
                depart: t.depart + d,
                arrive: t.arrive + d,
                ..*t
            })
            .collect()
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Doing {
    Waiting,
    Flying,
    Hovering,
    Idle,
}

fn doing(t: &Trajectory, at: f64, idle: bool) -> Doing {
    if idle {
        Doing::Idle
    } else if t.arrive == t.depart {
        Doing::Hovering // a zero-length move: on its position throughout
    } else if at < t.depart {
        Doing::Waiting
    } else if at < t.arrive {
        Doing::Flying
    } else {
        Doing::Hovering
    }
}

/// The live conflicts: by (time, first, second), and each pair's entry.
struct Conflicts {
    ordered: BTreeSet<(Total, u32, u32)>,
    of_pair: HashMap<(u32, u32), (Total, f64)>,
}

impl Conflicts {
    /// Forgets the pair's conflict, if any.
    fn drop(&mut self, i: usize, j: usize) {
        let (a, b) = (i.min(j) as u32, i.max(j) as u32);
        if let Some((t, _)) = self.of_pair.remove(&(a, b)) {
            self.ordered.remove(&(t, a, b));
        }
    }

    /// Decides the pair again and records its conflict, if any.
    fn set(&mut self, i: usize, j: usize, fleet: &[Trajectory], safety: f64) {
        self.drop(i, j);
        let (a, b) = (i.min(j) as u32, i.max(j) as u32);
        let c = closest_approach(&fleet[a as usize], &fleet[b as usize]);
        if c.distance < safety {
            let t = Total(c.time);
            self.ordered.insert((t, a, b));
            self.of_pair.insert((a, b), (t, c.distance));
        }
    }
}

/// Delays departures of `movers` so that no two UAVs (the movers and the
/// `stationary` ones) come closer than `safety`; `speed` sets the waits.
///
/// Returns each mover's delay and the movers left unresolved. Complexity:
/// one broad phase ([`near_pairs`]), then per round the delayed UAV's near
/// pairs (see the module docs).
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::flight::motion::Trajectory;
/// use cofre::flight::schedule::delay_departures;
/// // Two UAVs crossing the same point at the same time: one must wait.
/// let a = Trajectory::planar(Point::new(0.0, 50.0), Point::new(100.0, 50.0), 0.0, 10.0);
/// let b = Trajectory::planar(Point::new(50.0, 0.0), Point::new(50.0, 100.0), 0.0, 10.0);
/// let s = delay_departures(&[a, b], &[], 3.0, 10.0);
/// assert!(s.unresolved.is_empty());
/// assert_eq!(s.delays.iter().filter(|d| **d > 0.0).count(), 1);
/// ```
pub fn delay_departures(
    movers: &[Trajectory],
    stationary: &[Point],
    safety: f64,
    speed: f64,
) -> Schedule {
    let n = movers.len();
    let step = (safety / (2.0 * speed)).max(1e-3);
    let clear = safety / speed;
    let mut delays = vec![0.0; n];
    let mut stuck = vec![false; n];
    let delayed = |k: usize, d: f64| Trajectory {
        depart: movers[k].depart + d,
        arrive: movers[k].arrive + d,
        ..movers[k]
    };
    let mut fleet: Vec<Trajectory> = movers
        .iter()
        .copied()
        .chain(stationary.iter().map(|&p| Trajectory::stationary(p)))
        .collect();
    let near = near_pairs(&fleet, safety, true);
    let mut conflicts = Conflicts {
        ordered: BTreeSet::new(),
        of_pair: HashMap::new(),
    };
    for (i, list) in near.iter().enumerate() {
        for &j in list {
            if (j as usize) > i {
                conflicts.set(i, j as usize, &fleet, safety);
            }
        }
    }
    // Waiting longer than this cannot be a repair anyone wants: give up.
    let horizon = 10.0 * movers.iter().map(|m| m.arrive).fold(0.0, f64::max) + 10.0 * clear;
    for _ in 0..MAX_ROUNDS {
        if delays.iter().any(|&d| d > horizon) {
            break;
        }
        // The earliest live conflict (ties: the lowest pair of indices); a
        // stuck mover's pairs are kept out of the set.
        let Some(&(Total(time), i, j)) = conflicts.ordered.iter().next() else {
            break;
        };
        let (i, j) = (i as usize, j as usize);
        let distance = conflicts.of_pair[&(i as u32, j as u32)].1;
        let state = |k: usize| doing(&fleet[k], time, k >= n);
        use Doing::*;
        // (who waits, by how much), or who is given up on.
        let action: Result<(usize, f64), Vec<usize>> = match (state(i), state(j)) {
            (Flying, Hovering) | (Waiting, Hovering) => Ok((j, time + clear - fleet[j].arrive)),
            (Hovering, Flying) | (Hovering, Waiting) => Ok((i, time + clear - fleet[i].arrive)),
            (Flying, Waiting) => Ok((i, fleet[j].depart + clear - time)),
            (Waiting, Flying) => Ok((j, fleet[i].depart + clear - time)),
            (Flying, Flying) => {
                let shorter =
                    if fleet[i].arrive - fleet[i].depart <= fleet[j].arrive - fleet[j].depart {
                        i
                    } else {
                        j
                    };
                Ok((shorter, (safety - distance) / speed))
            }
            (Idle, _) if j < n => Err(vec![j]),
            (_, Idle) if i < n => Err(vec![i]),
            // Both still or both idle: starts or positions too close, which
            // validation rules out; give up on the movers involved.
            _ => Err([i, j].into_iter().filter(|&k| k < n).collect()),
        };
        match action {
            Ok((k, by)) => {
                delays[k] += by.max(step);
                fleet[k] = delayed(k, delays[k]);
                for &o in &near[k] {
                    conflicts.drop(k, o as usize);
                    if o as usize >= n || !stuck[o as usize] {
                        conflicts.set(k, o as usize, &fleet, safety);
                    }
                }
            }
            Err(give_up) => {
                // A mover given up on is taken out of the search (it stays
                // where it is for the others' sake), so that its conflicts
                // do not hide the rest.
                for &k in &give_up {
                    stuck[k] = true;
                    fleet[k] = Trajectory::stationary(movers[k].from);
                    for &o in &near[k] {
                        conflicts.drop(k, o as usize);
                    }
                }
                if give_up.is_empty() {
                    conflicts.drop(i, j); // two stationary UAVs: nothing to move
                }
            }
        }
    }
    // Whatever still conflicts with the delays (stuck movers back on their
    // delayed flights) is unresolved.
    for k in (0..n).filter(|&k| stuck[k]) {
        fleet[k] = delayed(k, delays[k]);
    }
    for k in (0..n).filter(|&k| stuck[k]) {
        for &o in &near[k] {
            conflicts.set(k, o as usize, &fleet, safety);
        }
    }
    let mut unresolved: Vec<usize> = conflicts
        .of_pair
        .keys()
        .flat_map(|&(a, b)| [a as usize, b as usize])
        .filter(|&k| k < n)
        .chain((0..n).filter(|&k| stuck[k]))
        .collect();
    unresolved.sort_unstable();
    unresolved.dedup();
    Schedule { delays, unresolved }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flight::separation::separation;

    fn tr(ax: f64, ay: f64, bx: f64, by: f64, speed: f64) -> Trajectory {
        let (from, to) = (Point::new(ax, ay), Point::new(bx, by));
        Trajectory::planar(from, to, 0.0, from.distance(to) / speed)
    }

    #[test]
    fn a_crossing_at_the_same_time_is_delayed_and_safe() {
        let movers = [tr(0., 50., 100., 50., 10.), tr(50., 0., 50., 100., 10.)];
        let s = delay_departures(&movers, &[], 3.0, 10.0);
        assert!(s.unresolved.is_empty());
        assert!(separation(&s.flown(&movers), 3.0).conflicts.is_empty());
    }

    #[test]
    fn passing_an_idle_uav_cannot_be_repaired() {
        let movers = [tr(0., 0., 100., 0., 10.)];
        let s = delay_departures(&movers, &[Point::new(50.0, 1.0)], 3.0, 10.0);
        assert_eq!(s.unresolved, vec![0]);
    }

    /// The repair as it was first written: every round re-checks the whole
    /// fleet with `for_each_conflict`. The incremental one must agree.
    fn reference(movers: &[Trajectory], stationary: &[Point], safety: f64, speed: f64) -> Schedule {
        use crate::flight::separation::{Encounter, for_each_conflict};
        let n = movers.len();
        let step = (safety / (2.0 * speed)).max(1e-3);
        let clear = safety / speed;
        let mut delays = vec![0.0; n];
        let mut stuck = vec![false; n];
        let flown = |delays: &[f64], stuck: &[bool]| -> Vec<Trajectory> {
            movers
                .iter()
                .zip(delays)
                .zip(stuck)
                .map(|((m, d), &s)| {
                    if s {
                        Trajectory::stationary(m.from)
                    } else {
                        Trajectory {
                            depart: m.depart + d,
                            arrive: m.arrive + d,
                            ..*m
                        }
                    }
                })
                .chain(stationary.iter().map(|&p| Trajectory::stationary(p)))
                .collect()
        };
        let horizon = 10.0 * movers.iter().map(|m| m.arrive).fold(0.0, f64::max) + 10.0 * clear;
        for _ in 0..MAX_ROUNDS {
            if delays.iter().any(|&d| d > horizon) {
                break;
            }
            let fleet = flown(&delays, &stuck);
            let mut earliest: Option<Encounter> = None;
            for_each_conflict(&fleet, safety, |e| {
                let live = ![e.first, e.second].iter().any(|&k| k < n && stuck[k]);
                let key = |c: &Encounter| (c.time, c.first, c.second);
                if live
                    && earliest.is_none_or(|b| {
                        key(&e).partial_cmp(&key(&b)) == Some(std::cmp::Ordering::Less)
                    })
                {
                    earliest = Some(e);
                }
            });
            let Some(e) = earliest else { break };
            let (i, j) = (e.first, e.second);
            let state = |k: usize| doing(&fleet[k], e.time, k >= n);
            use Doing::*;
            let wait = |k: usize, by: f64, delays: &mut Vec<f64>| delays[k] += by.max(step);
            match (state(i), state(j)) {
                (Flying, Hovering) | (Waiting, Hovering) => {
                    wait(j, e.time + clear - fleet[j].arrive, &mut delays)
                }
                (Hovering, Flying) | (Hovering, Waiting) => {
                    wait(i, e.time + clear - fleet[i].arrive, &mut delays)
                }
                (Flying, Waiting) => wait(i, fleet[j].depart + clear - e.time, &mut delays),
                (Waiting, Flying) => wait(j, fleet[i].depart + clear - e.time, &mut delays),
                (Flying, Flying) => {
                    let shorter =
                        if fleet[i].arrive - fleet[i].depart <= fleet[j].arrive - fleet[j].depart {
                            i
                        } else {
                            j
                        };
                    wait(shorter, (safety - e.distance) / speed, &mut delays);
                }
                (Idle, _) if j < n => stuck[j] = true,
                (_, Idle) if i < n => stuck[i] = true,
                _ => {
                    for k in [i, j] {
                        if k < n {
                            stuck[k] = true;
                        }
                    }
                }
            }
        }
        let fleet = flown(&delays, &vec![false; n]);
        let mut unresolved: Vec<usize> = Vec::new();
        for_each_conflict(&fleet, safety, |e| {
            unresolved.extend([e.first, e.second].into_iter().filter(|&k| k < n));
        });
        unresolved.extend((0..n).filter(|&k| stuck[k]));
        unresolved.sort_unstable();
        unresolved.dedup();
        Schedule { delays, unresolved }
    }

    #[test]
    fn incremental_repair_agrees_with_full_rechecks() {
        use crate::test_rng::splitmix;
        let mut state = 77;
        let mut r = || splitmix(&mut state);
        let mut repaired = 0;
        for case in 0..36 {
            // Dense fleets flying in to a cluster of goals, some idle UAVs
            // in the way, a few layered moves.
            let n = 5 + case % 16;
            let movers: Vec<Trajectory> = (0..n)
                .map(|k| {
                    let from = Point::new(r() * 60.0, r() * 60.0);
                    let to = Point::new(20.0 + r() * 20.0, 20.0 + r() * 20.0);
                    let mut t = Trajectory::planar(from, to, 0.0, from.distance(to) / 10.0);
                    if k % 7 == 3 {
                        t.layer = 3.0;
                        t.climb = 1.5;
                        t.arrive += 3.0;
                    }
                    t
                })
                .collect();
            let stationary: Vec<Point> = (0..case % 4)
                .map(|_| Point::new(r() * 60.0, r() * 60.0))
                .collect();
            let a = delay_departures(&movers, &stationary, 3.0, 10.0);
            let b = reference(&movers, &stationary, 3.0, 10.0);
            assert_eq!(a, b, "case {case}");
            repaired += a.delays.iter().filter(|d| **d > 0.0).count();
        }
        assert!(repaired > 10, "the fixture should need delays: {repaired}");
    }
}
