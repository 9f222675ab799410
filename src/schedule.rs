//! Repairing a plan's timing without touching its assignment: prioritised
//! scheduling of departures.
//!
//! UAVs are taken longest flight first; each gets the earliest departure,
//! on a grid of `Δ = safety / (2 · speed)` seconds, at which it keeps the
//! safety distance from every UAV already scheduled (flying or hovering),
//! from every idle UAV, and from every UAV not yet scheduled, still waiting
//! at its start. A UAV whose straight path passes within the safety
//! distance of a spot another UAV will occupy for ever (an idle UAV, or a
//! scheduled one's final position) cannot be helped by waiting; it and any
//! UAV not placed within [`MAX_STEPS`] steps keep departure 0 and are
//! reported. Every pair is checked exactly ([`closest_approach`]).

use crate::geometry::{Point, Segment};
use crate::motion::{Trajectory, closest_approach};

/// The most departure steps tried per UAV.
pub const MAX_STEPS: usize = 20_000;

/// The result of [`delay_departures`].
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    /// The extra wait of each mover, seconds (0 for most).
    pub delays: Vec<f64>,
    /// Movers no delay within the bound could make safe.
    pub unresolved: Vec<usize>,
}

fn distance_to_segment(p: Point, s: &Segment) -> f64 {
    let (dx, dy) = (s.b.x - s.a.x, s.b.y - s.a.y);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p.x - s.a.x) * dx + (p.y - s.a.y) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(Point::new(s.a.x + dx * t, s.a.y + dy * t))
}

fn boxes_near(a: &Trajectory, b: &Trajectory, gap: f64) -> bool {
    let ((alo, ahi), (blo, bhi)) = (a.bounds(), b.bounds());
    alo.x <= bhi.x + gap && blo.x <= ahi.x + gap && alo.y <= bhi.y + gap && blo.y <= ahi.y + gap
}

/// Delays departures of `movers` so that no two UAVs (the movers and the
/// `stationary` ones) come closer than `safety`; `speed` sets the step.
///
/// Returns each mover's delay and the movers left unresolved. Complexity:
/// `O(n)` box tests per tried departure, `O(n²)` for a fleet that needs no
/// delay, times the steps tried for those that do.
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::motion::Trajectory;
/// use cofre::schedule::delay_departures;
/// // Two UAVs crossing the same point at the same time: one must wait.
/// let a = Trajectory { from: Point::new(0.0, 50.0), to: Point::new(100.0, 50.0), depart: 0.0, arrive: 10.0 };
/// let b = Trajectory { from: Point::new(50.0, 0.0), to: Point::new(50.0, 100.0), depart: 0.0, arrive: 10.0 };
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
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| {
        let (fa, fb) = (
            movers[a].arrive - movers[a].depart,
            movers[b].arrive - movers[b].depart,
        );
        fb.total_cmp(&fa).then(a.cmp(&b))
    });
    let statics: Vec<Trajectory> = stationary
        .iter()
        .map(|&p| Trajectory::stationary(p))
        .collect();
    let mut scheduled: Vec<Option<Trajectory>> = vec![None; n];
    let mut delays = vec![0.0; n];
    let mut unresolved = Vec::new();
    for &i in &order {
        let base = movers[i];
        let path = Segment::new(base.from, base.to);
        // Others as they are now: scheduled ones as scheduled, the rest at
        // their starts.
        let others: Vec<Trajectory> = (0..n)
            .filter(|&j| j != i)
            .map(|j| scheduled[j].unwrap_or(Trajectory::stationary(movers[j].from)))
            .chain(statics.iter().copied())
            .filter(|t| boxes_near(&base, t, safety))
            .collect();
        // A spot held for ever (an idle UAV, a waiting one, a scheduled
        // one's end) too near the path: waiting cannot help.
        let blocked_for_ever = others
            .iter()
            .any(|t| distance_to_segment(t.to, &path) < safety);
        let safe_at = |delay: f64| {
            let t = Trajectory {
                depart: base.depart + delay,
                arrive: base.arrive + delay,
                ..base
            };
            others
                .iter()
                .all(|o| closest_approach(&t, o).distance >= safety)
        };
        let mut placed = None;
        if safe_at(0.0) {
            placed = Some(0.0);
        } else if !blocked_for_ever {
            placed = (1..=MAX_STEPS)
                .map(|k| k as f64 * step)
                .find(|&d| safe_at(d));
        }
        match placed {
            Some(d) => delays[i] = d,
            None => unresolved.push(i),
        }
        scheduled[i] = Some(Trajectory {
            depart: base.depart + delays[i],
            arrive: base.arrive + delays[i],
            ..base
        });
    }
    unresolved.sort_unstable();
    Schedule { delays, unresolved }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::separation::separation;

    fn tr(ax: f64, ay: f64, bx: f64, by: f64, speed: f64) -> Trajectory {
        let (from, to) = (Point::new(ax, ay), Point::new(bx, by));
        Trajectory {
            from,
            to,
            depart: 0.0,
            arrive: from.distance(to) / speed,
        }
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
