//! The `repair` check: a repair plan starts where its base plans left the
//! fleet, less the UAVs it names as failed.

use super::{some, verdict};
use crate::geometry::Point;
use crate::plan::Plan;
use crate::plan::report::{Check, CheckName, Problem, Status};
use crate::plan::scenario::Uav;
use std::collections::{HashMap, HashSet};

/// The `repair` check, and the fleet the plan's moves start from; `Err`
/// when the starting state cannot be known at all (then nothing else is
/// checked: every comparison would be against the wrong state).
pub(super) fn check(
    plan: &Plan,
    start: &[Uav],
    based: bool,
) -> Result<(Option<Check>, Vec<Uav>), Check> {
    let fail = |detail: &str| Check::new(CheckName::Repair, Status::Fail, detail);
    let Some(origin) = &plan.repair else {
        return if based {
            Err(fail(
                "base plans were given (--base), but this plan has no `repair` block",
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
