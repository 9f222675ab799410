//! Repairing a plan's timing without touching its assignment: departure
//! delays.
//!
//! Starting from the timing model's departures, the earliest remaining
//! conflict (two UAVs closer than the safety distance, found exactly by
//! [`for_each_conflict`]) is resolved by delaying one UAV, and the fleet is checked
//! again, until none is left or [`MAX_ROUNDS`] rounds have passed. Who waits
//! depends on what the two are doing at the conflict:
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

use crate::flight::motion::Trajectory;
use crate::flight::separation::{Encounter, for_each_conflict};
use crate::geometry::Point;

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

/// Delays departures of `movers` so that no two UAVs (the movers and the
/// `stationary` ones) come closer than `safety`; `speed` sets the waits.
///
/// Returns each mover's delay and the movers left unresolved. Complexity:
/// one [`for_each_conflict`] pass per round.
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
    let flown = |delays: &[f64], stuck: &[bool]| -> Vec<Trajectory> {
        movers
            .iter()
            .zip(delays)
            .zip(stuck)
            .map(|((m, d), &s)| {
                // A mover given up on is taken out of the search (it stays
                // where it is for the others' sake), so that its conflicts
                // do not hide the rest.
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
    // Waiting longer than this cannot be a repair anyone wants: give up.
    let horizon = 10.0 * movers.iter().map(|m| m.arrive).fold(0.0, f64::max) + 10.0 * clear;
    for _ in 0..MAX_ROUNDS {
        if delays.iter().any(|&d| d > horizon) {
            break;
        }
        let fleet = flown(&delays, &stuck);
        // The earliest live conflict (ties: the lowest pair of indices).
        let mut earliest: Option<Encounter> = None;
        for_each_conflict(&fleet, safety, |e| {
            let live = ![e.first, e.second].iter().any(|&k| k < n && stuck[k]);
            let key = |c: &Encounter| (c.time, c.first, c.second);
            if live
                && earliest
                    .is_none_or(|b| key(&e).partial_cmp(&key(&b)) == Some(std::cmp::Ordering::Less))
            {
                earliest = Some(e);
            }
        });
        let Some(e) = earliest else {
            break;
        };
        let (i, j) = (e.first, e.second);
        let state = |k: usize| doing(&fleet[k], e.time, k >= n);
        let (si, sj) = (state(i), state(j));
        use Doing::*;
        let wait = |k: usize, by: f64, delays: &mut Vec<f64>| delays[k] += by.max(step);
        match (si, sj) {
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
                // Both still or both idle: starts or positions too close, which
                // validation rules out; give up on the movers involved.
                for k in [i, j] {
                    if k < n {
                        stuck[k] = true;
                    }
                }
            }
        }
    }
    // Whatever still conflicts at the end is unresolved.
    let fleet = flown(&delays, &vec![false; n]);
    let mut unresolved: Vec<usize> = Vec::new();
    for_each_conflict(&fleet, safety, |e| {
        unresolved.extend([e.first, e.second].into_iter().filter(|&k| k < n));
    });
    unresolved.sort_unstable();
    unresolved.dedup();
    unresolved.extend((0..n).filter(|&k| stuck[k]));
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
        let flown: Vec<Trajectory> = movers
            .iter()
            .zip(&s.delays)
            .map(|(m, d)| Trajectory {
                depart: m.depart + d,
                arrive: m.arrive + d,
                ..*m
            })
            .collect();
        assert!(separation(&flown, 3.0).conflicts.is_empty());
    }

    #[test]
    fn passing_an_idle_uav_cannot_be_repaired() {
        let movers = [tr(0., 0., 100., 0., 10.)];
        let s = delay_departures(&movers, &[Point::new(50.0, 1.0)], 3.0, 10.0);
        assert_eq!(s.unresolved, vec![0]);
    }
}
