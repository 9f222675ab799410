//! Collision safety in time: verification catches broken plans, repair
//! delays departures until the plan verifies, CAPT's condition holds.

use crate::common::Sandbox;
use cofre::plan::Plan;
use cofre::plan::generate::{GenerateParams, generate};
use cofre::plan::pipeline::{DeconflictOptions, deconflict};
use cofre::plan::report::{CheckName, Status};
use cofre::plan::scenario::Scenario;
use cofre::plan::verify::verify;
use cofre::solvers::Timing;
use cofre::solvers::{Instance, Solver};
use proptest::prelude::*;
use serde_json::Value;

fn scenario(width: f64, r: f64, seed: u64, safety: f64) -> Scenario {
    generate(&GenerateParams {
        width,
        height: width,
        sensing_range: r,
        uavs: None,
        seed,
        safety_distance: safety,
        speed: 10.0,
        ..Default::default()
    })
    .unwrap()
}

fn planned(s: &Scenario, solver: Solver, timing: Timing) -> Plan {
    let (positions, starts) = (s.positions(), s.starts());
    let terrain = s.terrain();
    let instance = Instance {
        terrain,
        starts: &starts,
        positions: &positions,
    };
    Plan::new(
        s,
        &positions,
        solver.into(),
        &solver.solve(&instance).unwrap(),
        timing,
    )
}

#[test]
fn a_crowded_plan_needs_delays_and_the_repaired_plan_verifies() {
    // Safety distance 12 m with positions 30 m apart: the same-speed optimum
    // brings UAVs too close; delays fix it.
    let s = scenario(300.0, 30.0, 0, 12.0);
    let mut plan = planned(&s, Solver::Optimal, Timing::SameSpeed);
    let before = verify(&s, &plan, &[]);
    assert_eq!(before.status(CheckName::Separation), Some(Status::Fail));
    let after = deconflict(&mut plan, &s, s.uavs(), &[], DeconflictOptions::default());
    assert!(after.passed, "{}", after.report());
    assert!(plan.summary.safe && plan.summary.delayed > 0);
    assert!(plan.summary.min_separation.unwrap() >= 12.0);
    // The assignment and distances are untouched; only departures moved.
    let fresh = planned(&s, Solver::Optimal, Timing::SameSpeed);
    for (a, b) in plan.moves.iter().zip(&fresh.moves) {
        assert_eq!(
            (&a.uav, &a.position, a.distance),
            (&b.uav, &b.position, b.distance)
        );
        assert!((a.arrive - a.depart - (b.arrive - b.depart)).abs() < 1e-9);
        assert_eq!(a.depart, a.delay);
    }
    assert!(plan.summary.makespan >= fresh.summary.makespan);
}

#[test]
fn the_cli_writes_a_repaired_plan_that_verify_accepts() {
    let sandbox = Sandbox::new();
    let s = scenario(300.0, 30.0, 0, 12.0);
    sandbox.write("s.json", &s.to_json());
    let run = sandbox.cofre(&["plan", "s.json", "-o", "plan.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let plan: Value = serde_json::from_str(&sandbox.read("plan.json")).unwrap();
    assert_eq!(plan["summary"]["safe"], true);
    assert!(plan["summary"]["delayed"].as_u64().unwrap() > 0);
    assert_eq!(plan["verification"]["passed"], true);
    let run = sandbox.cofre(&["verify", "s.json", "plan.json"]);
    assert_eq!(run.code, 0, "{}", run.stdout);
    assert!(run.stdout.contains("PASS separation"));
    let run = sandbox.cofre(&["verify", "s.json", "plan.json", "--json"]);
    let report: Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(report["passed"], true);
}

/// A sandbox holding a valid scenario `s.json` (800 m square, r = 150 m)
/// and its plan `plan.json` from `cofre plan`, returned parsed.
fn planned_in_sandbox() -> (Sandbox, Value) {
    let sandbox = Sandbox::new();
    let s = scenario(800.0, 150.0, 4, 3.0);
    sandbox.write("s.json", &s.to_json());
    assert_eq!(
        sandbox.cofre(&["plan", "s.json", "-o", "plan.json"]).code,
        0
    );
    let plan = serde_json::from_str(&sandbox.read("plan.json")).unwrap();
    (sandbox, plan)
}

/// Breaks a valid plan file in one way and expects `cofre verify` to fail
/// the named check (exit 1).
fn broken(edit: impl Fn(&mut Value), check: &str) {
    let (sandbox, mut plan) = planned_in_sandbox();
    edit(&mut plan);
    sandbox.write("broken.json", &plan.to_string());
    let run = sandbox.cofre(&["verify", "s.json", "broken.json"]);
    assert_eq!(run.code, 1, "{check}: {}", run.stdout);
    assert!(
        run.stdout.contains(&format!("FAIL {check}")),
        "{check}: {}",
        run.stdout
    );
}

#[test]
fn hand_broken_plans_fail_with_the_right_reason() {
    broken(
        |p| p["moves"][0]["from"][0] = (p["moves"][0]["from"][0].as_f64().unwrap() + 5.0).into(),
        "starts",
    );
    broken(
        |p| {
            p["moves"].as_array_mut().unwrap().remove(0);
        },
        "filled",
    );
    broken(
        |p| p["moves"][1]["uav"] = p["moves"][0]["uav"].clone(),
        "uavs",
    );
    broken(
        |p| {
            let m = &mut p["moves"][0];
            let d = m["distance"].as_f64().unwrap();
            m["arrive"] = (m["depart"].as_f64().unwrap() + d / 20.0).into();
        },
        "timing",
    );
    broken(|p| p["moves"][2]["distance"] = 1.0.into(), "distances");
    // Two UAVs too close at some time: the second claims the first's
    // position and times, so both arrive there together (what is flown is
    // the scenario's position of the claimed id, never a claimed point).
    broken(
        |p| {
            let first = p["moves"][0].clone();
            let m = &mut p["moves"][1];
            for key in ["position", "to", "depart", "arrive", "delay"] {
                m[key] = first[key].clone();
            }
        },
        "separation",
    );
}

#[test]
fn verify_refuses_bad_input() {
    let (sandbox, mut plan) = planned_in_sandbox();
    sandbox.write("bad.json", "{\"format\": \"cofre-plan/1\"");
    sandbox
        .cofre(&["verify", "s.json", "bad.json"])
        .assert_bad_input(&["bad.json"]);
    plan["format"] = "other/9".into();
    sandbox.write("other.json", &plan.to_string());
    sandbox
        .cofre(&["verify", "s.json", "other.json"])
        .assert_bad_input(&["other.json", "`format`", "other/9"]);
}

#[test]
fn synchronized_flights_arrive_together() {
    let s = scenario(800.0, 150.0, 9, 3.0);
    let mut plan = planned(&s, Solver::Optimal, Timing::Synchronized);
    let v = deconflict(&mut plan, &s, s.uavs(), &[], DeconflictOptions::default());
    assert_eq!(v.status(CheckName::Timing), Some(Status::Pass));
    let t = plan.summary.max_distance / s.speed();
    assert!(
        plan.moves
            .iter()
            .filter(|m| m.delay == 0.0)
            .all(|m| (m.arrive - t).abs() < 1e-9)
    );
    assert_eq!(plan.timing, Timing::Synchronized);
}

#[test]
fn capt_instances_meeting_its_condition_never_need_a_delay() {
    for seed in 0..8 {
        // Starts drawn at least 4.5 m apart, positions 60 m apart; with a
        // 3 m safety distance both exceed √2 · 3 ≈ 4.24 m.
        let mut s = scenario(600.0, 60.0, seed, 4.5).file().clone();
        s.safety_distance = 3.0;
        let s = Scenario::new(s).unwrap();
        let mut plan = planned(&s, Solver::Capt, Timing::Synchronized);
        let before = verify(&s, &plan, &[]);
        assert!(
            before.conflicts.is_empty(),
            "seed {seed}: {}",
            before.report()
        );
        deconflict(&mut plan, &s, s.uavs(), &[], DeconflictOptions::default());
        assert_eq!(plan.summary.delayed, 0);
        assert!(plan.summary.safe);
    }
    let sandbox = Sandbox::new();
    let mut s = scenario(600.0, 60.0, 1, 4.5).file().clone();
    s.safety_distance = 3.0;
    sandbox.write("s.json", &s.to_json());
    let run = sandbox.cofre(&["plan", "s.json", "--solver", "capt", "-o", "plan.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let plan: Value = serde_json::from_str(&sandbox.read("plan.json")).unwrap();
    assert_eq!(plan["summary"]["capt_guarantee"], true);
    assert_eq!(plan["timing"], "synchronized");
    let run = sandbox.cofre(&[
        "plan",
        "s.json",
        "--solver",
        "capt",
        "--timing",
        "same-speed",
    ]);
    run.assert_bad_input(&["--timing", "capt"]);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Every plan that comes out safe and complete passes verification.
    #[test]
    fn safe_complete_plans_verify(seed in 0u64..10_000, safety in 2.0f64..15.0, extra in 0usize..4) {
        let s = generate(&GenerateParams {
            width: 400.0, height: 300.0, sensing_range: 40.0, uavs: None,
            seed, safety_distance: safety, speed: 10.0, ..Default::default()
        }).unwrap();
        let more = generate(&GenerateParams {
            width: 400.0, height: 300.0, sensing_range: 40.0,
            uavs: Some(s.uavs().len() + extra), seed, safety_distance: safety, speed: 10.0, ..Default::default()
        }).unwrap();
        let s = Scenario::new(cofre::plan::scenario::ScenarioFile {
            uavs: more.uavs().to_vec(),
            ..s.file().clone()
        })
        .unwrap();
        for solver in [Solver::Optimal, Solver::Greedy, Solver::Bottleneck, Solver::Capt] {
            let timing = solver.timing().unwrap_or(Timing::SameSpeed);
            let mut plan = planned(&s, solver, timing);
            deconflict(&mut plan, &s, s.uavs(), &[], DeconflictOptions::default());
            if plan.summary.safe && plan.summary.complete {
                let v = verify(&s, &plan, &[]);
                prop_assert!(v.passed, "{}: {}", solver.name(), v.report());
            }
        }
    }
}

#[test]
fn plans_with_fields_from_later_versions_still_verify() {
    let (sandbox, mut plan) = planned_in_sandbox();
    plan["certificate"] = serde_json::json!({"kind": "from a later version"});
    plan["moves"][0]["battery"] = 0.5.into();
    sandbox.write("extended.json", &plan.to_string());
    let run = sandbox.cofre(&["verify", "s.json", "extended.json"]);
    assert_eq!(run.code, 0, "{}", run.stdout);
    // … and the fields nothing checked are named.
    assert!(
        run.stdout.contains("INFO fields: 2 field(s)")
            && run.stdout.contains("`certificate`, `moves[0].battery`"),
        "{}",
        run.stdout
    );
}

/// The paper's greedy leaves a spare standing within the safety distance of
/// a position another UAV flies to (seed 1, r = 60 m, k = 1.5n): no wait or
/// layer separates them, so `auto` lets the spare take that position and
/// the other UAV stay put. The plan is then safe, and it verifies.
#[test]
fn a_spare_standing_on_a_position_takes_it_under_auto() {
    let s = generate(&GenerateParams {
        width: 1000.0,
        height: 1000.0,
        sensing_range: 60.0,
        uavs: Some(72),
        seed: 1,
        safety_distance: 3.0,
        speed: 10.0,
        ..Default::default()
    })
    .unwrap();
    let options = |mode| cofre::plan::pipeline::DeconflictOptions {
        mode,
        ..Default::default()
    };
    use cofre::plan::pipeline::{Deconfliction, Planner};
    // With layers alone it stays unsafe: a spare is too close to a position.
    let layered = Planner::new(&s)
        .solver(Solver::Greedy)
        .timing(Timing::SameSpeed)
        .deconflict(options(Deconfliction::Layers))
        .plan()
        .unwrap()
        .plan;
    assert!(!layered.summary.safe);
    let spare_near = |p: &Plan| {
        let moved: std::collections::HashSet<&str> =
            p.moves.iter().map(|m| m.uav.as_str()).collect();
        s.uavs().iter().any(|u| {
            !moved.contains(u.id.as_str())
                && p.moves
                    .iter()
                    .any(|m| u.start().distance(m.to) < s.safety_distance())
        })
    };
    assert!(spare_near(&layered));
    let auto = Planner::new(&s)
        .solver(Solver::Greedy)
        .timing(Timing::SameSpeed)
        .deconflict(options(Deconfliction::Auto))
        .plan()
        .unwrap()
        .plan;
    assert!(
        auto.summary.safe,
        "min separation {:?}",
        auto.summary.min_separation
    );
    assert!(!spare_near(&auto));
    assert_eq!(
        auto.summary.deconflicted.as_ref().map(|d| d.by.name()),
        Some("reassign")
    );
    // The same positions are filled, and the fleet flies less.
    let filled = |p: &Plan| {
        let mut v: Vec<String> = p.moves.iter().map(|m| m.position.clone()).collect();
        v.sort();
        v
    };
    assert_eq!(filled(&auto), filled(&layered));
    assert!(auto.summary.total_distance < layered.summary.total_distance);
    // The verifier agrees (the greedy's barrier stays incomplete: that
    // check fails, as it should).
    let v = verify(&s, &auto, &[]);
    assert_eq!(v.status(CheckName::Separation), Some(Status::Pass));
    assert_eq!(
        verify(&s, &layered, &[]).status(CheckName::Separation),
        Some(Status::Fail)
    );
}

/// A chain: the UAV a spare displaces stands near another filled position
/// itself (seed 7, r = 7.5 m, k = 1.5n, the last unsafe plan of the default
/// sweep): the swaps repeat until none is left, and the plan is safe.
#[test]
fn spares_displaced_in_a_chain_are_all_placed() {
    let s = generate(&GenerateParams {
        width: 1000.0,
        height: 1000.0,
        sensing_range: 7.5,
        uavs: Some(566),
        seed: 7,
        safety_distance: 3.0,
        speed: 10.0,
        ..Default::default()
    })
    .unwrap();
    use cofre::plan::pipeline::{DeconflictOptions, Planner};
    let plan = Planner::new(&s)
        .solver(Solver::Greedy)
        .timing(Timing::SameSpeed)
        .deconflict(DeconflictOptions::default())
        .plan()
        .unwrap()
        .plan;
    assert!(
        plan.summary.safe,
        "min separation {:?}",
        plan.summary.min_separation
    );
    let v = verify(&s, &plan, &[]);
    assert_eq!(v.status(CheckName::Separation), Some(Status::Pass));
}

/// A hostile search's find: a greedy plan reassigned to deconflict flies
/// less than greedy's own assignment (its `extra_distance` is negative),
/// and a greedy plan may leave UAVs `unassigned` while others fill every
/// position. `plan` exited 0 on both, and the stricter `verify` failed
/// them: `plan` exits 0 only when its plan verifies, and both verify.
#[test]
fn greedy_plans_that_plan_accepts_verify() {
    let sb = Sandbox::new();
    sb.write(
        "hex.json",
        r#"{"regions": [{"id": "r0", "layout": "mst", "polygon": [[163.669, 155.992], [43.451, 134.571],
              [1.894, 19.748], [80.554, -73.653], [200.772, -52.232], [242.33, 62.591]]}],
            "sensing_range": 100, "safety_distance": 8, "speed": 10,
            "uavs": [{"id": "u1", "x": 178.577, "y": 30.941}, {"id": "u2", "x": 56.752, "y": 97.003},
              {"id": "u3", "x": 66.831, "y": 132.706}, {"id": "u4", "x": 90.147, "y": 126.95},
              {"id": "u5", "x": 37.823, "y": 114.705}, {"id": "u6", "x": 201.503, "y": 44.346},
              {"id": "u7", "x": 162.102, "y": 57.871, "sensing_range": 236.0},
              {"id": "u8", "x": 21.199, "y": 8.328}, {"id": "u9", "x": 121.786, "y": 19.883},
              {"id": "u10", "x": 52.692, "y": 88.794}, {"id": "u11", "x": 96.766, "y": 30.281}]}"#,
    );
    let run = sb.cofre(&["plan", "hex.json", "--solver", "greedy", "-o", "p.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let plan: serde_json::Value = serde_json::from_str(&sb.read("p.json")).unwrap();
    let extra = plan["summary"]["deconflicted"]["extra_distance"]
        .as_f64()
        .unwrap();
    assert!(extra < 0.0, "{extra}");
    let run = sb.cofre(&["verify", "hex.json", "p.json"]);
    assert_eq!(run.code, 0, "{}", run.stdout);
}
