//! Repairing a standing formation after UAVs drop out (`cofre repair`).
//!
//! The formation stands where a plan left it: every UAV at its final
//! location. Some UAVs fail and leave. The repair is a new plan whose moves
//! start from the survivors' locations:
//! - **spares** — when the survivors still outnumber or match the positions,
//!   the least-total-distance assignment of survivors to *every* position
//!   ([`Solver::Optimal`]): UAVs already on positions stay (their cost is 0)
//!   and, by the triangle inequality, an idle UAV flies straight into each
//!   gap rather than a chain of formation UAVs shifting;
//! - **shift** — with no spare, positions must stay empty. If the barrier
//!   still certifies ([`crate::barrier::certificate`]) nothing moves; otherwise
//!   survivors shift to empty positions one at a time, each time the
//!   cheapest move (of a UAV not yet moved, keeping the safety distance from
//!   the others along its path) that certifies or shrinks the diagonals'
//!   uncovered length, until the barrier certifies. (With the paper's
//!   spacing `r`, the UAV next to a failed corner UAV moves onto the corner
//!   position.) This is greedy, not proven least; if no move helps, the
//!   repair says so.
//!
//! Either way the new plan is verified like any other (timing repaired by
//! delays when needed) and records where it started
//! ([`crate::plan::RepairOrigin`]), so `cofre verify` can check it.

use crate::barrier::potential_positions::position_id;
use crate::geometry::Point;
use crate::plan::scenario::{Scenario, Uav};
use crate::plan::{Plan, RepairOrigin, Station, Timing};
use crate::solvers::{Assignment, Fate, Instance, SolveError, Solver};
use std::collections::{HashMap, HashSet};

/// Why a repair cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum RepairError {
    /// A failed UAV is not in the formation.
    #[error("--failed: UAV \"{0}\" is not in the formation")]
    UnknownUav(String),
    /// No UAV failed.
    #[error("--failed: name at least one UAV")]
    NothingFailed,
    /// A repair plan's recorded formation does not fit the scenario.
    #[error("field `repair.formation`: {0}")]
    Formation(String),
    /// The solver failed.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// No shift of the survivors restores the barrier.
    #[error(
        "no shift of the {survivors} surviving UAVs to empty positions restores the barrier; more UAVs are needed"
    )]
    Unrepairable {
        /// How many UAVs are left.
        survivors: usize,
    },
}

/// How the barrier was brought back.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Strategy {
    /// Survivors (spares first, by cost) fill every position.
    Spares,
    /// Survivors shifted to empty positions.
    Shift,
    /// The barrier still certified; nobody moves.
    Unneeded,
}

/// A repair plan and how it was made.
#[derive(Clone, Debug)]
pub struct Repaired {
    /// The new plan, verified.
    pub plan: Plan,
    /// What the repair did.
    pub strategy: Strategy,
}

/// The scenario a plan's moves start from: `scenario` itself, or for a
/// repair plan the survivors at their recorded places.
///
/// # Errors
/// [`RepairError::Formation`] when the recorded formation names UAVs the
/// scenario lacks, lists one twice, lists a failed one, or holds a
/// non-finite coordinate.
pub fn starting_scenario(scenario: &Scenario, plan: &Plan) -> Result<Scenario, RepairError> {
    let Some(origin) = &plan.repair else {
        return Ok(scenario.clone());
    };
    let known: HashSet<&str> = scenario.uavs.iter().map(|u| u.id.as_str()).collect();
    let failed: HashSet<&str> = origin.failed.iter().map(String::as_str).collect();
    let mut seen = HashSet::new();
    for id in &origin.failed {
        if !known.contains(id.as_str()) {
            return Err(RepairError::Formation(format!(
                "failed UAV \"{id}\" is not in the scenario"
            )));
        }
    }
    let mut uavs = Vec::new();
    for s in &origin.formation {
        let problem = if !known.contains(s.uav.as_str()) {
            Some("is not in the scenario")
        } else if failed.contains(s.uav.as_str()) {
            Some("is listed as failed")
        } else if !seen.insert(s.uav.as_str()) {
            Some("is listed twice")
        } else if !(s.at[0].is_finite() && s.at[1].is_finite()) {
            Some("has a non-finite place")
        } else {
            None
        };
        if let Some(p) = problem {
            return Err(RepairError::Formation(format!("UAV \"{}\" {p}", s.uav)));
        }
        uavs.push(Uav {
            id: s.uav.clone(),
            x: s.at[0],
            y: s.at[1],
        });
    }
    Ok(Scenario {
        uavs,
        ..scenario.clone()
    })
}

/// Every UAV where `plan` leaves it (moved ones at their positions, the
/// rest where they started), in the starting scenario's order.
///
/// # Errors
/// As [`starting_scenario`].
pub fn final_fleet(scenario: &Scenario, plan: &Plan) -> Result<Vec<Uav>, RepairError> {
    let start = starting_scenario(scenario, plan)?;
    let to: HashMap<&str, [f64; 2]> = plan.moves.iter().map(|m| (m.uav.as_str(), m.to)).collect();
    Ok(start
        .uavs
        .iter()
        .map(|u| match to.get(u.id.as_str()) {
            Some(p) => Uav {
                id: u.id.clone(),
                x: p[0],
                y: p[1],
            },
            None => u.clone(),
        })
        .collect())
}

/// Repairs the formation `base` leaves after the UAVs `failed` drop out
/// (see the module docs for the strategy). The plan flies with the base
/// plan's timing model (same-speed if unknown).
///
/// Complexity: one optimal assignment with spares; without, up to
/// `empty × survivors` certificates.
///
/// # Errors
/// [`RepairError`] for unknown or no failed UAVs, a bad recorded formation,
/// or when no shift restores the barrier.
///
/// # Examples
/// ```
/// use cofre::{plan::{Plan, Timing}, plan::repair::{repair, Strategy}, solvers::{Instance, Solver}};
/// # use cofre::plan::generate::*;
/// let s = generate(&GenerateParams { width: 800.0, height: 800.0, sensing_range: 150.0,
///     uavs: Some(24), seed: 2, safety_distance: 3.0, speed: 10.0 }).unwrap();
/// let (positions, starts) = (s.positions(), s.starts());
/// let instance = Instance { region: s.region, starts: &starts, positions: &positions };
/// let mut plan = Plan::new(&s, &positions, "optimal", &Solver::Optimal.solve(&instance).unwrap(), Timing::SameSpeed);
/// plan.verify_and_repair(&s);
/// let lost = plan.moves[0].uav.clone();
/// let fixed = repair(&s, &plan, &[lost]).unwrap();
/// assert_eq!(fixed.strategy, Strategy::Spares);
/// assert!(fixed.plan.summary.complete && fixed.plan.summary.certified);
/// ```
pub fn repair(
    scenario: &Scenario,
    base: &Plan,
    failed: &[String],
) -> Result<Repaired, RepairError> {
    if failed.is_empty() {
        return Err(RepairError::NothingFailed);
    }
    let fleet = final_fleet(scenario, base)?;
    for id in failed {
        if !fleet.iter().any(|u| &u.id == id) {
            return Err(RepairError::UnknownUav(id.clone()));
        }
    }
    let gone: HashSet<&str> = failed.iter().map(String::as_str).collect();
    let survivors = Scenario {
        uavs: fleet
            .into_iter()
            .filter(|u| !gone.contains(u.id.as_str()))
            .collect(),
        ..scenario.clone()
    };
    let timing: Timing = base.timing.parse().unwrap_or(Timing::SameSpeed);
    let positions = survivors.positions();
    let starts = survivors.starts();
    let (assignment, strategy) = if survivors.uavs.len() >= positions.len() {
        let instance = Instance {
            region: survivors.region,
            starts: &starts,
            positions: &positions,
        };
        (Solver::Optimal.solve(&instance)?, Strategy::Spares)
    } else {
        shift(&survivors, base, &positions)?
    };
    let mut plan = Plan::new(&survivors, &positions, "repair", &assignment, timing);
    plan.repair = Some(RepairOrigin {
        failed: failed.to_vec(),
        formation: survivors
            .uavs
            .iter()
            .map(|u| Station {
                uav: u.id.clone(),
                at: [u.x, u.y],
            })
            .collect(),
    });
    plan.verify_and_repair(scenario);
    Ok(Repaired { plan, strategy })
}

/// The no-spare repair: keep everyone, or the cheapest certifying shift.
fn shift(
    survivors: &Scenario,
    base: &Plan,
    positions: &[crate::barrier::potential_positions::PotentialPosition],
) -> Result<(Assignment, Strategy), RepairError> {
    let index: HashMap<String, usize> = (0..positions.len()).map(|i| (position_id(i), i)).collect();
    let serving: HashMap<&str, usize> = base
        .moves
        .iter()
        .filter_map(|m| index.get(&m.position).map(|&p| (m.uav.as_str(), p)))
        .collect();
    let fates: Vec<Fate> = survivors
        .uavs
        .iter()
        .map(|u| match serving.get(u.id.as_str()) {
            Some(&p) => Fate::Serves(p),
            None => Fate::Idle,
        })
        .collect();
    let radius = survivors.sensing_range * (1.0 + crate::barrier::certificate::SENSING_TOLERANCE);
    let formation = |fates: &[Fate]| -> Vec<Point> {
        fates
            .iter()
            .filter_map(|f| match f {
                Fate::Serves(p) => Some(positions[*p].point),
                _ => None,
            })
            .collect()
    };
    let certified = |fates: &[Fate]| {
        crate::barrier::certificate::is_certified(&survivors.region, &formation(fates), radius)
            .unwrap_or(false)
    };
    if certified(&fates) {
        return Ok((Assignment { fates }, Strategy::Unneeded));
    }
    // Greedy shifts: each time the cheapest move of a UAV not yet moved to
    // an empty position that shrinks the diagonals' uncovered length and
    // keeps clear of the others, until the barrier certifies.
    let uncovered = |fates: &[Fate]| -> f64 {
        let disks = formation(fates);
        crate::barrier::region::Barrier::BOTH
            .iter()
            .flat_map(|&b| crate::plan::verify::diagonal_gaps(&survivors.region, b, &disks, radius))
            .map(|(from, to)| to - from)
            .sum()
    };
    let safety = survivors.safety_distance;
    let mut fates = fates;
    let mut moved: HashSet<usize> = HashSet::new();
    while !certified(&fates) {
        let filled: HashSet<usize> = fates
            .iter()
            .filter_map(|f| match f {
                Fate::Serves(p) => Some(*p),
                _ => None,
            })
            .collect();
        let mut candidates: Vec<(f64, usize, usize)> = Vec::new();
        for e in (0..positions.len()).filter(|p| !filled.contains(p)) {
            for (d, u) in survivors.uavs.iter().enumerate() {
                if !moved.contains(&d) {
                    candidates.push((u.start().distance(positions[e].point), d, e));
                }
            }
        }
        candidates.sort_by(|a, b| a.0.total_cmp(&b.0).then((a.1, a.2).cmp(&(b.1, b.2))));
        let now = uncovered(&fates);
        let step = candidates.into_iter().find_map(|(_, d, e)| {
            let (from, to) = (survivors.uavs[d].start(), positions[e].point);
            let keeps_clear = survivors.uavs.iter().enumerate().all(|(k, u)| {
                k == d
                    || crate::barrier::certificate::distance_to_segment(u.start(), from, to)
                        >= safety
            });
            let mut trial = fates.clone();
            trial[d] = Fate::Serves(e);
            (keeps_clear && (certified(&trial) || uncovered(&trial) < now)).then_some((d, trial))
        });
        match step {
            Some((d, trial)) => {
                moved.insert(d);
                fates = trial;
            }
            None => {
                return Err(RepairError::Unrepairable {
                    survivors: survivors.uavs.len(),
                });
            }
        }
    }
    Ok((Assignment { fates }, Strategy::Shift))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::generate::{GenerateParams, generate};

    fn standing(uavs: Option<usize>) -> (Scenario, Plan) {
        let s = generate(&GenerateParams {
            width: 1000.0,
            height: 1000.0,
            sensing_range: 180.0,
            uavs,
            seed: 4,
            safety_distance: 3.0,
            speed: 10.0,
        })
        .unwrap();
        let (positions, starts) = (s.positions(), s.starts());
        let instance = Instance {
            region: s.region,
            starts: &starts,
            positions: &positions,
        };
        let assignment = Solver::Optimal.solve(&instance).unwrap();
        let mut plan = Plan::new(&s, &positions, "optimal", &assignment, Timing::SameSpeed);
        plan.verify_and_repair(&s);
        (s, plan)
    }

    /// The UAV on position `id`.
    fn on(plan: &Plan, id: &str) -> String {
        plan.moves
            .iter()
            .find(|m| m.position == id)
            .unwrap()
            .uav
            .clone()
    }

    #[test]
    fn a_spare_flies_into_the_gap() {
        let (s, plan) = standing(Some(20));
        let lost = on(&plan, "p1");
        let fixed = repair(&s, &plan, std::slice::from_ref(&lost)).unwrap();
        assert_eq!(fixed.strategy, Strategy::Spares);
        let p = &fixed.plan;
        assert!(
            p.summary.complete && p.summary.certified,
            "{}",
            p.summary_line()
        );
        // Only one UAV actually moves: an idle one, onto p1.
        let flying: Vec<_> = p.moves.iter().filter(|m| m.distance > 0.0).collect();
        assert_eq!(flying.len(), 1);
        assert_eq!(flying[0].position, "p1");
        assert!(plan.idle.contains(&flying[0].uav));
        assert!(!p.moves.iter().any(|m| m.uav == lost));
        let v = crate::plan::verify::verify(&s, p);
        assert!(v.passed, "{}", v.report());
    }

    #[test]
    fn without_spares_a_neighbour_shifts_onto_the_corner() {
        let (s, plan) = standing(None);
        let lost = on(&plan, "p1");
        let before = crate::barrier::certificate::is_certified(
            &s.region,
            &plan
                .moves
                .iter()
                .filter(|m| m.uav != lost)
                .map(|m| Point::new(m.to[0], m.to[1]))
                .collect::<Vec<_>>(),
            plan.sensing_radius(),
        )
        .unwrap();
        assert!(!before, "losing the corner UAV must break the barrier");
        let fixed = repair(&s, &plan, &[lost]).unwrap();
        assert_eq!(fixed.strategy, Strategy::Shift);
        let p = &fixed.plan;
        assert!(p.summary.certified);
        assert_eq!(p.moves.iter().filter(|m| m.distance > 0.0).count(), 1);
        let v = crate::plan::verify::verify(&s, p);
        assert!(v.passed, "{}", v.report());
        assert_eq!(v.status("filled"), Some(crate::plan::verify::Status::Info));
    }

    #[test]
    fn an_interior_loss_needs_no_move_without_spares() {
        let (s, plan) = standing(None);
        let fixed = repair(&s, &plan, &[on(&plan, "p3")]).unwrap();
        assert_eq!(fixed.strategy, Strategy::Unneeded);
        assert!(fixed.plan.moves.iter().all(|m| m.distance == 0.0));
        assert!(crate::plan::verify::verify(&s, &fixed.plan).passed);
    }

    #[test]
    fn unknown_and_missing_failures_are_errors() {
        let (s, plan) = standing(None);
        assert!(matches!(
            repair(&s, &plan, &["u999".into()]),
            Err(RepairError::UnknownUav(_))
        ));
        assert!(matches!(
            repair(&s, &plan, &[]),
            Err(RepairError::NothingFailed)
        ));
    }

    #[test]
    fn repairs_chain() {
        let (s, plan) = standing(Some(20));
        let first = repair(&s, &plan, &[on(&plan, "p1")]).unwrap().plan;
        let second = repair(&s, &first, &[on(&first, "p2")]).unwrap().plan;
        assert!(second.summary.complete && second.summary.certified);
        assert!(crate::plan::verify::verify(&s, &second).passed);
    }
}
