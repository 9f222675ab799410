//! The `repair` check: a repair plan starts where its base plans left the
//! fleet, less the UAVs that failed — as the operator lists them
//! ([`super::verify_repair`]), which the plan's own `failed` must equal.

use super::{some, verdict};
use crate::geometry::Point;
use crate::plan::Plan;
use crate::plan::report::{Check, CheckName, Problem, Status};
use crate::plan::scenario::Uav;
use std::collections::{HashMap, HashSet};

/// Which failures a repair plan must record.
pub(super) enum Expect {
    /// Its own record, taken as it is (bases; the planner's own plans).
    Recorded,
    /// Nobody said: a repair plan fails, asking for the list.
    Missing,
    /// The operator's list less the bases' failures (`own`), and the
    /// bases' failures the list does not name (`stray`).
    Given {
        /// The failures this plan must record.
        own: HashSet<String>,
        /// Failures recorded by base plans that the operator did not list.
        stray: Vec<String>,
    },
}

impl Expect {
    /// The operator's `list` of every failure of the chain, against the
    /// `earlier` failures the base plans record.
    pub fn given(list: &[String], earlier: &[&str]) -> Expect {
        let all: HashSet<&str> = list.iter().map(String::as_str).collect();
        let before: HashSet<&str> = earlier.iter().copied().collect();
        Expect::Given {
            own: all
                .iter()
                .filter(|id| !before.contains(*id))
                .map(|id| id.to_string())
                .collect(),
            stray: earlier
                .iter()
                .filter(|id| !all.contains(*id))
                .map(|id| id.to_string())
                .collect(),
        }
    }
}

/// The `repair` check, and the fleet the plan's moves start from; `Err`
/// when the starting state cannot be known at all (then nothing else is
/// checked: every comparison would be against the wrong state).
pub(super) fn check(
    plan: &Plan,
    start: &[Uav],
    based: bool,
    expect: &Expect,
) -> Result<(Option<Check>, Vec<Uav>), Check> {
    let fail = |detail: &str| Check::new(CheckName::Repair, Status::Fail, detail);
    let Some(origin) = &plan.repair else {
        return if based {
            Err(fail(
                "base plans were given (--base), but this plan has no `repair` block",
            ))
        } else if matches!(expect, Expect::Given { own, .. } if !own.is_empty()) {
            Err(fail(
                "failed UAVs were given (--failed), but this plan is no repair plan",
            ))
        } else {
            Ok((None, start.to_vec()))
        };
    };
    if !based {
        return Err(fail(
            "a repair plan starts where another plan left the fleet: give that plan with \
             --base BASE (repeat --base for chained repairs, oldest first)",
        ));
    }
    let place: HashMap<&str, Point> = start.iter().map(|u| (u.id.as_str(), u.start())).collect();
    let mut problems = Vec::new();
    if origin.failed.is_empty() {
        problems.push(Problem::new(
            "`repair.failed` is empty: a repair needs a failed UAV",
        ));
    }
    let mut failed = HashSet::new();
    for id in &origin.failed {
        if !place.contains_key(id.as_str()) {
            problems.push(Problem::uav(
                id,
                format!("failed UAV \"{id}\" is not in the base plan's formation"),
            ));
        } else if !failed.insert(id.as_str()) {
            problems.push(Problem::uav(
                id,
                format!("failed UAV \"{id}\" is listed twice"),
            ));
        }
    }
    let mut listed = HashSet::new();
    for s in &origin.formation {
        let at = Point::new(s.at[0], s.at[1]);
        let problem = match place.get(s.uav.as_str()) {
            None => Some(format!("UAV \"{}\" is not in the base plan's fleet", s.uav)),
            Some(_) if failed.contains(s.uav.as_str()) => {
                Some(format!("UAV \"{}\" is listed as failed", s.uav))
            }
            Some(_) if !listed.insert(s.uav.as_str()) => {
                Some(format!("UAV \"{}\" is listed twice", s.uav))
            }
            Some(&p) if at != p => Some(format!(
                "UAV \"{}\" recorded at ({}, {}) but the base plan leaves it at ({}, {})",
                s.uav, at.x, at.y, p.x, p.y
            )),
            Some(_) => None,
        };
        if let Some(text) = problem {
            problems.push(Problem::uav(&s.uav, text));
        }
    }
    // Which UAVs failed is the operator's fact: the plan's list must be it,
    // and the rest of the checks fly the fleet less the operator's.
    let failed: HashSet<&str> = match expect {
        Expect::Recorded => failed,
        Expect::Missing => {
            problems.push(Problem::new(
                "which UAVs failed is the operator's fact, not the plan's: give every UAV that failed since the first plan with --failed LIST",
            ));
            failed
        }
        Expect::Given { own, stray } => {
            for id in stray {
                problems.push(Problem::uav(
                    id,
                    format!("a base plan records {id} as failed, but --failed does not name it"),
                ));
            }
            let mut named: Vec<&String> = own.iter().collect();
            named.sort();
            for id in named {
                if !failed.contains(id.as_str()) {
                    problems.push(Problem::uav(
                        id,
                        format!("{id} failed (--failed), but the plan does not list it as failed"),
                    ));
                }
            }
            for id in &origin.failed {
                if !own.contains(id) {
                    problems.push(Problem::uav(
                        id,
                        format!("the plan lists {id} as failed, but --failed does not name it (a healthy UAV left out of the checks)"),
                    ));
                }
            }
            own.iter().map(String::as_str).collect()
        }
    };
    let survivors: Vec<Uav> = start
        .iter()
        .filter(|u| !failed.contains(u.id.as_str()))
        .cloned()
        .collect();
    let missing: Vec<String> = survivors
        .iter()
        .filter(|u| !listed.contains(u.id.as_str()))
        .map(|u| u.id.clone())
        .collect();
    if !missing.is_empty() {
        problems.push(Problem::new(format!(
            "{} surviving UAV(s) missing from `repair.formation`: {}",
            missing.len(),
            some(&missing)
        )));
    }
    let pass = format!(
        "repair of {} failed UAV(s) ({}) from the base plan's formation of {}",
        origin.failed.len(),
        some(&origin.failed),
        start.len()
    );
    Ok((Some(verdict(CheckName::Repair, problems, pass)), survivors))
}
