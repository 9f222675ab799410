//! Each check on its own: the demo's optimal plan passes every one, and a
//! forgery aimed at one check fails that check, with the offender named in
//! its structured problems.

use super::verify;
use crate::plan::Plan;
use crate::plan::report::{CheckName, Status, Verification};
use crate::plan::scenario::{Scenario, ScenarioFile};
use crate::solvers::{Solver, Timing};

fn demo() -> (Scenario, Plan) {
    let file = ScenarioFile::from_json(include_str!("../../../data/demo-scenario.json")).unwrap();
    let scenario = Scenario::new(file).unwrap();
    let plan = crate::plan::pipeline::Planner::new(&scenario)
        .solver(Solver::Optimal)
        .timing(Timing::SameSpeed)
        .plan()
        .unwrap()
        .plan;
    (scenario, plan)
}

/// Verifies `forge(plan)` and returns the report.
fn forged(forge: impl FnOnce(&mut Plan)) -> Verification {
    let (scenario, mut plan) = demo();
    forge(&mut plan);
    verify(&scenario, &plan, &[])
}

fn check(v: &Verification, name: CheckName) -> &crate::plan::report::Check {
    v.checks
        .iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("no {name} check in {}", v.report()))
}

/// `name` fails, naming UAV `uav` (when given) among its problems.
fn fails(v: &Verification, name: CheckName, uav: Option<&str>) {
    let c = check(v, name);
    assert_eq!(c.status, Status::Fail, "{}", v.report());
    assert!(!v.passed);
    assert!(!c.problems.is_empty(), "{name}: no structured problem");
    if let Some(u) = uav {
        assert!(
            c.problems.iter().any(|p| p.uav.as_deref() == Some(u)),
            "{name}: {u} not named in {:?}",
            c.problems
        );
    }
}

#[test]
fn the_demo_plan_passes_every_check() {
    let (scenario, plan) = demo();
    let v = verify(&scenario, &plan, &[]);
    assert!(v.passed, "{}", v.report());
    for c in &v.checks {
        assert_ne!(c.status, Status::Fail, "{}", c.detail);
        assert!(c.problems.is_empty());
    }
    let names: Vec<CheckName> = v.checks.iter().map(|c| c.name).collect();
    use CheckName::*;
    assert_eq!(
        names,
        [
            Scenario,
            Positions,
            Filled,
            Uavs,
            Starts,
            Targets,
            Distances,
            Timing,
            Crossings,
            Separation,
            Barrier,
            Certificate,
            Summary,
            Solver
        ]
    );
}

#[test]
fn a_repair_block_without_a_base_is_the_only_check() {
    let v = forged(|p| {
        p.repair = Some(crate::plan::RepairOrigin {
            failed: vec!["u1".into()],
            formation: Vec::new(),
        })
    });
    assert_eq!(v.checks.len(), 1);
    assert_eq!(v.status(CheckName::Repair), Some(Status::Fail));
}

#[test]
fn copies_of_scenario_facts_are_claims() {
    let v = forged(|p| p.speed = 11.0);
    fails(&v, CheckName::Scenario, None);
    let v = forged(|p| p.moves[3].delay = 2.0);
    fails(&v, CheckName::Scenario, Some("u4"));
}

#[test]
fn positions_are_the_scenarios() {
    let v = forged(|p| p.positions[0].x += 1.0);
    fails(&v, CheckName::Positions, None);
    let c = check(&v, CheckName::Positions);
    assert_eq!(c.problems[0].position.as_deref(), Some("p1"));
}

#[test]
fn every_position_hosts_one_uav() {
    let v = forged(|p| {
        let target = p.moves[1].position.clone();
        p.moves[0].position = target;
    });
    fails(&v, CheckName::Filled, None);
    let c = check(&v, CheckName::Filled);
    assert!(
        c.problems.iter().any(|p| p.position.is_some()),
        "{:?}",
        c.problems
    );
    let v = forged(|p| p.unfilled.push("p1".into()));
    fails(&v, CheckName::Filled, None);
}

#[test]
fn every_uav_once_and_none_unknown() {
    let v = forged(|p| p.idle.push("ghost".into()));
    fails(&v, CheckName::Uavs, Some("ghost"));
    let v = forged(|p| {
        let u = p.moves[0].uav.clone();
        p.idle.push(u);
    });
    fails(&v, CheckName::Uavs, Some("u1"));
}

#[test]
fn starts_targets_and_distances_are_derived() {
    let v = forged(|p| p.moves[2].from.x += 0.5);
    fails(&v, CheckName::Starts, Some("u3"));
    assert_eq!(v.status(CheckName::Targets), Some(Status::Pass));
    let v = forged(|p| p.moves[2].to.y -= 0.5);
    fails(&v, CheckName::Targets, Some("u3"));
    assert!(check(&v, CheckName::Targets).problems[0].position.is_some());
    let v = forged(|p| p.moves[2].distance += 0.5);
    fails(&v, CheckName::Distances, Some("u3"));
}

#[test]
fn no_move_faster_than_its_uav() {
    let v = forged(|p| {
        let m = &mut p.moves[5];
        m.arrive = m.depart + (m.arrive - m.depart) / 2.0;
    });
    fails(&v, CheckName::Timing, Some("u6"));
    assert!(
        check(&v, CheckName::Timing)
            .detail
            .contains("above the limit")
    );
}

#[test]
fn two_uavs_meeting_fail_separation_with_the_time() {
    let v = forged(|p| {
        // u1 claims u2's position: the two UAVs meet there.
        let (position, to) = (p.moves[1].position.clone(), p.moves[1].to);
        let m = &mut p.moves[0];
        (m.position, m.to) = (position, to);
    });
    fails(&v, CheckName::Separation, None);
    let c = check(&v, CheckName::Separation);
    assert!(
        c.problems
            .iter()
            .all(|p| p.time.is_some() && p.uav.is_some())
    );
    assert!(v.conflict_count > 0 && v.closest.is_some());
}

#[test]
fn a_formation_with_a_hole_fails_the_barrier_and_the_certificate() {
    // Every UAV claims one position: the rest of the region is open.
    let v = forged(|p| {
        let (position, to) = (p.moves[0].position.clone(), p.moves[0].to);
        for m in &mut p.moves {
            (m.position, m.to) = (position.clone(), to);
        }
    });
    fails(&v, CheckName::Barrier, None);
    fails(&v, CheckName::Certificate, None);
    assert!(!v.gaps.is_empty());
    assert!(v.certificate.as_ref().is_some_and(|c| !c.certified));
}

#[test]
fn the_summary_is_a_claim() {
    let v = forged(|p| p.summary.total_distance += 1.0);
    fails(&v, CheckName::Summary, None);
    let v = forged(|p| p.summary.layers = 2);
    fails(&v, CheckName::Summary, None);
}

/// What is flown is what the scenario says: a plan that shifts a start by
/// a hair fails `starts` (its copies are compared exactly), and its
/// separation is computed from the scenario's start, not the shifted one.
#[test]
fn copies_must_equal_the_scenarios_and_are_never_flown() {
    let (scenario, mut plan) = demo();
    let honest = verify(&scenario, &plan, &[]);
    plan.moves[0].from.x = f64::from_bits(plan.moves[0].from.x.to_bits() + 1);
    let v = verify(&scenario, &plan, &[]);
    fails(&v, CheckName::Starts, Some("u1"));
    assert_eq!(v.closest, honest.closest);
}

/// Transit layers lie `k × layer_spacing` above the formation, k ≥ 1: an
/// underground layer or one of half a spacing fails.
#[test]
fn layers_are_whole_spacings_above_the_formation() {
    let (scenario, plan) = demo();
    let climb = 3.0 / scenario.vertical_speed();
    for h in [-3.0, 1.5, 3.0] {
        let mut forged = plan.clone();
        let m = &mut forged.moves[0];
        let (f, t, d) = (m.from, m.to, m.depart);
        m.arrive += 2.0 * climb;
        let a = m.arrive;
        m.waypoints = Some(vec![
            [f.x, f.y, 0.0, d],
            [f.x, f.y, h, d + climb],
            [t.x, t.y, h, a - climb],
            [t.x, t.y, 0.0, a],
        ]);
        let v = verify(&scenario, &forged, &[]);
        let timing = check(&v, CheckName::Timing);
        let refused = timing.detail.contains("transit layer");
        assert_eq!(refused, h != 3.0, "{h}: {}", timing.detail);
    }
}

#[test]
fn a_one_range_plan_makes_no_range_claims() {
    let v = forged(|p| p.moves[0].sensing_range = Some(999.0));
    fails(&v, CheckName::Ranges, Some("u1"));
}
