//! The command line through the real binary: formats, exit codes, bad input.

use crate::common::{Sandbox, fixture};
use serde_json::Value;
use strum::VariantArray;

/// Every bad-input rule of the scenario file: exit 2, one line naming the
/// file, the field and the value, and no output file left behind.
#[test]
fn bad_scenarios_are_refused_by_name() {
    let cases: &[(&str, &[&str])] = &[
        ("bad-malformed.json", &["EOF while parsing"]),
        ("bad-missing-range.json", &["missing field `sensing_range`"]),
        ("bad-negative-width.json", &["`region.width`", "-100"]),
        ("bad-zero-height.json", &["`region.height`", "got 0"]),
        (
            "bad-infinite-width.json",
            &["`region.width`", "out of range"],
        ),
        ("bad-zero-range.json", &["`sensing_range`", "got 0"]),
        ("bad-negative-speed.json", &["`speed`", "-1"]),
        ("bad-negative-safety.json", &["`safety_distance`", "-0.5"]),
        (
            "bad-range-below-safety.json",
            &["`sensing_range`", "2", "`safety_distance` 3"],
        ),
        ("bad-unknown-field.json", &["unknown field `colour`"]),
        ("bad-wrong-type.json", &["`sensing_range`", "\"far\""]),
        ("bad-empty-uavs.json", &["`uavs`", "empty"]),
        ("bad-duplicate-id.json", &["`uavs[2].id`", "\"u1\""]),
        ("bad-outside.json", &["`uavs[2]`", "\"u3\"", "(130, 10)"]),
        ("bad-too-close.json", &["\"u1\"", "\"u3\"", "1.5 m"]),
        (
            "bad-too-few.json",
            &["2 UAVs", "at least 4 UAVs are needed"],
        ),
    ];
    for (file, needles) in cases {
        let sandbox = Sandbox::new();
        let path = fixture(file);
        // `positions` sizes a fleet: a fault of the fleet alone does not
        // stop it (issue 28); it still lists the positions.
        let fleets_fault = [
            "bad-empty-uavs.json",
            "bad-outside.json",
            "bad-too-close.json",
            "bad-too-few.json",
        ]
        .contains(file);
        if fleets_fault {
            let run = sandbox.cofre(&["positions", &path]);
            assert_eq!(run.code, 0, "{file}: {}", run.stderr);
            let listed: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
            assert!(!listed.as_array().unwrap().is_empty(), "{file}");
        }
        for command in [
            vec!["plan", &path, "-o", "plan.json", "--svg", "plan.svg"],
            vec!["positions", &path],
        ] {
            if fleets_fault && command[0] == "positions" {
                continue;
            }
            let run = sandbox.cofre(&command);
            let mut with_file = needles.to_vec();
            with_file.push(file);
            run.assert_bad_input(&with_file);
            assert_eq!(run.stdout, "", "{file}");
        }
        assert!(
            sandbox.files().is_empty(),
            "{file}: left {:?}",
            sandbox.files()
        );
    }
}

#[test]
fn missing_scenario_file_is_bad_input() {
    let sandbox = Sandbox::new();
    sandbox
        .cofre(&["plan", "nowhere.json"])
        .assert_bad_input(&["nowhere.json", "cannot read"]);
}

#[test]
fn usage_errors_exit_2() {
    let sandbox = Sandbox::new();
    let run = sandbox.cofre(&["plan", &fixture("small-valid.json"), "--solver", "magic"]);
    run.assert_bad_input(&["--solver", "magic", "greedy"]);
    assert_eq!(sandbox.cofre(&["frobnicate"]).code, 2);
    assert_eq!(sandbox.cofre(&["--help"]).code, 0);
}

#[test]
fn output_into_a_missing_folder_writes_nothing() {
    let sandbox = Sandbox::new();
    let run = sandbox.cofre(&[
        "plan",
        &fixture("small-valid.json"),
        "-o",
        "out.json",
        "--svg",
        "no/such/p.svg",
    ]);
    run.assert_bad_input(&["no/such/p.svg", "does not exist"]);
    assert!(sandbox.files().is_empty());
}

#[test]
fn plan_writes_the_documented_format() {
    let sandbox = Sandbox::new();
    let run = sandbox.cofre(&[
        "plan",
        &fixture("small-valid.json"),
        "--solver",
        "greedy",
        "-o",
        "plan.json",
        "--svg",
        "plan.svg",
    ]);
    assert!(run.code == 0 || run.code == 1, "{}", run.stderr);
    assert!(run.stderr.contains("greedy:"), "{}", run.stderr);
    let plan: Value = serde_json::from_str(&sandbox.read("plan.json")).unwrap();
    assert_eq!(plan["format"], "cofre-plan/1");
    assert_eq!(plan["solver"], "greedy");
    assert_eq!(plan["timing"], "same-speed");
    assert_eq!(plan["positions"].as_array().unwrap().len(), 4);
    for key in ["unassigned", "idle", "unfilled", "moves"] {
        assert!(plan[key].is_array(), "{key}");
    }
    let summary = &plan["summary"];
    for key in [
        "total_distance",
        "max_distance",
        "makespan",
        "crossings",
        "touching",
        "complete",
    ] {
        assert!(!summary[key].is_null(), "summary.{key}");
    }
    let complete = summary["complete"].as_bool().unwrap();
    assert_eq!(run.code, if complete { 0 } else { 1 });
    let mut total = 0.0;
    for m in plan["moves"].as_array().unwrap() {
        let d = m["distance"].as_f64().unwrap();
        let (from, to) = (&m["from"], &m["to"]);
        let dx = from[0].as_f64().unwrap() - to[0].as_f64().unwrap();
        let dy = from[1].as_f64().unwrap() - to[1].as_f64().unwrap();
        assert!((dx.hypot(dy) - d).abs() < 1e-9);
        assert_eq!(m["depart"], 0.0);
        // A move lifted to a transit layer (the default `auto` deconfliction
        // puts one there: greedy's u2 passes u3, which waits unassigned)
        // also climbs and descends, 3 m at 2 m/s each way.
        let climbs = if m.get("waypoints").is_some() {
            3.0
        } else {
            0.0
        };
        assert!((m["arrive"].as_f64().unwrap() - d / 10.0 - climbs).abs() < 1e-9);
        total += d;
    }
    assert!((summary["total_distance"].as_f64().unwrap() - total).abs() < 1e-9);
    let svg = sandbox.read("plan.svg");
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
}

#[test]
fn plan_to_standard_output() {
    let sandbox = Sandbox::new();
    let run = sandbox.cofre(&["plan", &fixture("small-valid.json")]);
    let plan: Value = serde_json::from_str(&run.stdout).expect("plan JSON on stdout");
    assert_eq!(plan["format"], "cofre-plan/1");
    assert!(sandbox.files().is_empty());
}

#[test]
fn incomplete_plan_exits_1_and_shows_it() {
    // The hand-worked greedy instance (see greedy_point_movement's tests):
    // u4 and u5 cannot reach p4 without meeting u1's path; u6 then takes p4.
    // Without u6 and u7, p4 stays empty.
    let sandbox = Sandbox::new();
    let scenario = r#"{"region": {"width": 100, "height": 100}, "sensing_range": 80,
      "uavs": [{"id": "a", "x": 60, "y": 90}, {"id": "b", "x": 95, "y": 40},
               {"id": "c", "x": 40, "y": 5}, {"id": "d", "x": 10, "y": 50},
               {"id": "e", "x": 1, "y": 1}]}"#;
    let path = sandbox.write("s.json", scenario);
    let run = sandbox.cofre(&[
        "plan",
        path.to_str().unwrap(),
        "--solver",
        "greedy",
        "-o",
        "plan.json",
    ]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(run.stderr.contains("INCOMPLETE"));
    let plan: Value = serde_json::from_str(&sandbox.read("plan.json")).unwrap();
    assert_eq!(plan["unfilled"], serde_json::json!(["p4"]));
    assert_eq!(plan["unassigned"], serde_json::json!(["d", "e"]));
    assert_eq!(plan["summary"]["complete"], false);
    assert_eq!(plan["summary"]["crossings"], 0);
    assert_eq!(plan["summary"]["touching"], 0);
}

#[test]
fn positions_lists_algorithm_1() {
    let sandbox = Sandbox::new();
    let run = sandbox.cofre(&["positions", &fixture("small-valid.json")]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let p: Value = serde_json::from_str(&run.stdout).unwrap();
    let ids: Vec<&str> = p
        .as_array()
        .unwrap()
        .iter()
        .map(|q| q["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["p1", "p2", "p3", "p4"]);
    assert_eq!(p[1]["x"], 100.0);
    assert_eq!(p[1]["y"], 0.0);
    assert_eq!(p[1]["barriers"], serde_json::json!([1]));
    assert_eq!(p[3]["barriers"], serde_json::json!([2]));
}

#[test]
fn generate_is_reproducible_and_valid() {
    let sandbox = Sandbox::new();
    let args = [
        "generate", "--width", "1000", "--height", "800", "--range", "150", "--seed", "9", "-o",
        "a.json",
    ];
    assert_eq!(sandbox.cofre(&args).code, 0);
    let mut again = args;
    again[10] = "b.json";
    assert_eq!(sandbox.cofre(&again).code, 0);
    assert_eq!(sandbox.read("a.json"), sandbox.read("b.json"));
    let scenario: Value = serde_json::from_str(&sandbox.read("a.json")).unwrap();
    // k = n by default: D = 1280.6, r = 150 → 8 interior points and T per line, 18 positions.
    assert_eq!(scenario["uavs"].as_array().unwrap().len(), 18);
    // The generated file plans without complaint.
    let run = sandbox.cofre(&["plan", "a.json", "-o", "plan.json"]);
    assert!(run.code == 0 || run.code == 1, "{}", run.stderr);
    // A different seed gives a different fleet.
    let run = sandbox.cofre(&[
        "generate", "--width", "1000", "--height", "800", "--range", "150", "--seed", "10",
    ]);
    assert_ne!(run.stdout, sandbox.read("a.json"));
}

#[test]
fn generate_rejects_bad_parameters() {
    let sandbox = Sandbox::new();
    let base = [
        "generate", "--width", "1000", "--height", "800", "--range", "150",
    ];
    let run = sandbox.cofre(&[&base[..], &["--uavs", "3", "-o", "x.json"]].concat());
    run.assert_bad_input(&["3 UAVs", "18"]);
    let run = sandbox.cofre(&[
        "generate", "--width", "-5", "--height", "800", "--range", "150",
    ]);
    run.assert_bad_input(&["`region.width`", "-5"]);
    let run = sandbox.cofre(&[
        "generate", "--width", "10", "--height", "10", "--range", "5", "--uavs", "400", "-o",
        "x.json",
    ]);
    run.assert_bad_input(&["--uavs 400", "at most 21 UAVs fit"]);
    assert!(sandbox.files().is_empty());
}

#[test]
fn demo_runs_every_solver_and_writes_its_files() {
    let sandbox = Sandbox::new();
    let run = sandbox.cofre(&["demo"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stdout.contains("16 potential positions, 16 UAVs"),
        "{}",
        run.stdout
    );
    for solver in cofre::solvers::Solver::VARIANTS.iter().map(|s| s.name()) {
        assert!(
            run.stdout.lines().any(|l| l.starts_with(solver)),
            "{solver} row"
        );
        let plan: Value =
            serde_json::from_str(&sandbox.read(&format!("cofre-demo/plan-{solver}.json"))).unwrap();
        assert_eq!(plan["solver"], solver);
        assert!(
            sandbox
                .read(&format!("cofre-demo/plan-{solver}.svg"))
                .starts_with("<svg")
        );
    }
    let scenario: Value = serde_json::from_str(&sandbox.read("cofre-demo/scenario.json")).unwrap();
    assert_eq!(scenario["uavs"].as_array().unwrap().len(), 16);
}

#[test]
fn ilp_refuses_large_instances_with_the_limit() {
    let sandbox = Sandbox::new();
    let generate = [
        "generate", "--width", "1000", "--height", "1000", "--range", "100", "--seed", "3", "-o",
        "s.json",
    ];
    assert_eq!(sandbox.cofre(&generate).code, 0);
    let run = sandbox.cofre(&["plan", "s.json", "--solver", "ilp", "-o", "plan.json"]);
    run.assert_bad_input(&["ilp", "at most 256"]);
    assert_eq!(sandbox.files(), ["s.json"]);
}

#[test]
fn every_solver_writes_a_complete_plan_for_the_demo_scenario() {
    let sandbox = Sandbox::new();
    assert_eq!(sandbox.cofre(&["demo", "--out", "d"]).code, 0);
    for solver in ["optimal", "bottleneck", "ilp"] {
        let out = format!("{solver}.json");
        let run = sandbox.cofre(&["plan", "d/scenario.json", "--solver", solver, "-o", &out]);
        assert_eq!(run.code, 0, "{solver}: {}", run.stderr);
        let plan: Value = serde_json::from_str(&sandbox.read(&out)).unwrap();
        assert_eq!(plan["solver"], solver);
        assert_eq!(plan["summary"]["complete"], true);
        assert_eq!(plan["unfilled"].as_array().unwrap().len(), 0);
    }
    // optimal and ilp agree on the demo; optimal never crosses.
    let total = |f: &str| -> f64 {
        let plan: Value = serde_json::from_str(&sandbox.read(f)).unwrap();
        plan["summary"]["total_distance"].as_f64().unwrap()
    };
    assert!((total("optimal.json") - total("ilp.json")).abs() < 1e-6);
    let plan: Value = serde_json::from_str(&sandbox.read("optimal.json")).unwrap();
    assert_eq!(plan["summary"]["crossings"], 0);
}
