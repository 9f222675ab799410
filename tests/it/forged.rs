//! Forged plans and claims never verify: a plan's copies of scenario
//! facts, its starting state, its repair block, its verdicts and its
//! summary are claims, checked against what the scenario gives; exports
//! trust no plan field; and no mutation of a plan that changes a move, a
//! time or a position verifies. Each test failed before the fix it pins
//! (run them against an older binary with `COFRE_BIN=…`).

use crate::common::mutate::*;
use crate::common::*;
use proptest::prelude::*;
use serde_json::{Value, json};

/// The review's forgery: a plan with its own `repair` block (`failed: []`,
/// every UAV already at its target, zero-length moves) passed `verify`,
/// because the verifier took the starting formation from the plan.
#[test]
fn a_plan_carrying_its_own_starting_state_never_verifies() {
    let sb = demo_sandbox();
    let mut p = read_json(&sb, "d/plan-optimal.json");
    let moves = p["moves"].as_array().unwrap().clone();
    p["repair"] = json!({
        "failed": [],
        "formation": moves.iter().map(|m| json!({"uav": m["uav"], "at": m["to"]})).collect::<Vec<_>>(),
    });
    for m in p["moves"].as_array_mut().unwrap() {
        m["from"] = m["to"].clone();
        m["distance"] = 0.0.into();
        m["depart"] = 0.0.into();
        m["arrive"] = 0.0.into();
    }
    sb.write("forged.json", &p.to_string());
    let run = sb.cofre(&["verify", "d/scenario.json", "forged.json"]);
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(run.stdout.contains("FAIL repair") && run.stdout.contains("--base"));
    // With the real plan as its base: `failed` is empty and the recorded
    // places are not where the base left the UAVs.
    let run = sb.cofre(&[
        "verify",
        "d/scenario.json",
        "forged.json",
        "--base",
        "d/plan-optimal.json",
    ]);
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(
        run.stdout.contains("`repair.failed` is empty"),
        "{}",
        run.stdout
    );
}

/// The same trick placed a UAV 5 km outside the region, or left one out.
#[test]
fn a_repair_formation_must_be_where_the_base_left_it() {
    let sb = demo_sandbox();
    let base = read_json(&sb, "d/plan-optimal.json");
    let lost = base["moves"][0]["uav"].as_str().unwrap().to_string();
    let run = sb.cofre(&[
        "repair",
        "d/scenario.json",
        "d/plan-optimal.json",
        "--failed",
        &lost,
        "-o",
        "r.json",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let honest = read_json(&sb, "r.json");
    let verify = |plan: &Value| {
        sb.write("edited.json", &plan.to_string());
        sb.cofre(&[
            "verify",
            "d/scenario.json",
            "edited.json",
            "--base",
            "d/plan-optimal.json",
            "--failed",
            &lost,
        ])
    };
    assert_eq!(verify(&honest).code, 0);
    let mut far = honest.clone();
    far["repair"]["formation"][1]["at"] = json!([6000.0, 500.0]);
    let run = verify(&far);
    assert_eq!(run.code, 1);
    assert!(run.stdout.contains("FAIL repair"), "{}", run.stdout);
    let mut short = honest.clone();
    short["repair"]["formation"]
        .as_array_mut()
        .unwrap()
        .remove(2);
    let run = verify(&short);
    assert_eq!(run.code, 1);
    assert!(
        run.stdout.contains("missing from `repair.formation`"),
        "{}",
        run.stdout
    );
    let mut none = honest.clone();
    none["repair"]["failed"] = json!([]);
    assert_eq!(verify(&none).code, 1);
    // An ordinary plan given a base is refused too.
    let run = sb.cofre(&[
        "verify",
        "d/scenario.json",
        "d/plan-optimal.json",
        "--base",
        "d/plan-optimal.json",
    ]);
    assert_eq!(run.code, 1);
    assert!(run.stdout.contains("no `repair` block"), "{}", run.stdout);
}

/// The plan's copies of scenario facts, its delays and its summary are
/// claims: each disagreement fails.
#[test]
fn the_plans_copies_of_scenario_facts_are_checked() {
    let sb = demo_sandbox();
    let plan = read_json(&sb, "d/plan-optimal.json");
    type Edit = Box<dyn Fn(&mut Value)>;
    let cases: Vec<(&str, Edit)> = vec![
        (
            "scenario",
            Box::new(|p| p["region"]["width"] = 2000.0.into()),
        ),
        ("scenario", Box::new(|p| p["sensing_range"] = 5000.0.into())),
        ("scenario", Box::new(|p| p["safety_distance"] = 0.5.into())),
        ("scenario", Box::new(|p| p["speed"] = 99.0.into())),
        (
            "scenario",
            Box::new(|p| p["moves"][3]["delay"] = 7.0.into()),
        ),
        (
            "summary",
            Box::new(|p| p["summary"]["total_distance"] = 10.0.into()),
        ),
        (
            "summary",
            Box::new(|p| p["summary"]["crossings"] = 3.into()),
        ),
        ("filled", Box::new(|p| p["unfilled"] = json!(["p3"]))),
        (
            "uavs",
            Box::new(|p| {
                p["idle"] = json!(["u1"]);
            }),
        ),
    ];
    for (check, edit) in cases {
        let mut p = plan.clone();
        edit(&mut p);
        sb.write("edited.json", &p.to_string());
        let run = sb.cofre(&["verify", "d/scenario.json", "edited.json"]);
        assert_eq!(run.code, 1, "{check}: {}", run.stdout);
        assert!(
            run.stdout.contains(&format!("FAIL {check}")),
            "{check}: {}",
            run.stdout
        );
    }
    // A timing model that is none of the two does not read as a plan.
    let mut p = plan.clone();
    p["timing"] = "teleport".into();
    sb.write("edited.json", &p.to_string());
    sb.cofre(&["verify", "d/scenario.json", "edited.json"])
        .assert_bad_input(&["edited.json", "field `timing`", "teleport"]);
    // Same-speed timing is the model, not just a speed limit: flying slower
    // than the model says is a different plan.
    let mut slow = plan.clone();
    let a = slow["moves"][0]["arrive"].as_f64().unwrap();
    slow["moves"][0]["arrive"] = (a * 2.0 + 1.0).into();
    sb.write("slow.json", &slow.to_string());
    let run = sb.cofre(&["verify", "d/scenario.json", "slow.json"]);
    assert!(run.stdout.contains("FAIL timing"), "{}", run.stdout);
}

/// `intrude` and `certify` take the region and range from the scenario: a
/// plan claiming a huge sensing range no longer hides a hole (it is refused
/// as another scenario's), and the hole is found.
#[test]
fn intrude_and_certify_use_the_scenarios_range() {
    let sb = demo_sandbox();
    let mut p = read_json(&sb, "d/plan-optimal.json");
    // Drop the move onto p9 (r from S2): a hole opens by the corner.
    p["moves"]
        .as_array_mut()
        .unwrap()
        .retain(|m| m["position"] != "p9");
    sb.write("holed.json", &p.to_string());
    let run = sb.cofre(&["intrude", "d/scenario.json", "holed.json", "--paths", "300"]);
    assert_eq!(run.code, 1, "{}", run.stdout);
    let run = sb.cofre(&["certify", "d/scenario.json", "holed.json"]);
    assert_eq!(run.code, 1, "{}", run.stdout);
    p["sensing_range"] = 5000.0.into();
    sb.write("claims.json", &p.to_string());
    for command in ["intrude", "certify"] {
        sb.cofre(&[command, "d/scenario.json", "claims.json"])
            .assert_bad_input(&["claims.json", "sensing_range 5000"]);
    }
}

/// `repair` turned a plan that does not verify into one that does.
#[test]
fn repair_refuses_a_base_that_does_not_verify() {
    let sb = demo_sandbox();
    let mut p = read_json(&sb, "d/plan-optimal.json");
    p["moves"][0]["from"] = json!([1.0, 1.0]);
    let uav = p["moves"][1]["uav"].as_str().unwrap().to_string();
    sb.write("bad-base.json", &p.to_string());
    let run = sb.cofre(&[
        "repair",
        "d/scenario.json",
        "bad-base.json",
        "--failed",
        &uav,
        "-o",
        "r.json",
    ]);
    run.assert_bad_input(&["bad-base.json", "does not verify", "starts"]);
    assert!(!sb.path("r.json").exists());
}

#[test]
fn false_region_and_capt_verdicts_fail_verification() {
    let sb = Sandbox::new();
    sb.write("s.json", DEMO);
    let plan = plan_in(&sb, "s.json", &[]);
    let mut lie = plan.clone();
    lie["summary"]["regions"] =
        json!([{"id": "ghost", "positions": 16, "filled": 16, "certified": true}]);
    sb.write("lie.json", &lie.to_string());
    let run = sb.cofre(&["verify", "s.json", "lie.json"]);
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(
        run.stdout.contains("FAIL summary") && run.stdout.contains("ghost"),
        "{}",
        run.stdout
    );
    // CAPT's guarantee claimed where two starts are 3.5 m apart (< √2 × 3).
    let mut s: Value = serde_json::from_str(DEMO).unwrap();
    s["uavs"][1]["x"] = json!(s["uavs"][0]["x"].as_f64().unwrap() + 3.5);
    s["uavs"][1]["y"] = s["uavs"][0]["y"].clone();
    sb.write("close.json", &s.to_string());
    let mut capt = plan_in(&sb, "close.json", &["--solver", "capt"]);
    assert_eq!(capt["summary"]["capt_guarantee"], json!(false));
    capt["summary"]["capt_guarantee"] = json!(true);
    sb.write("capt-lie.json", &capt.to_string());
    let run = sb.cofre(&["verify", "close.json", "capt-lie.json"]);
    assert_eq!(run.code, 1);
    assert!(run.stdout.contains("capt_guarantee"), "{}", run.stdout);
}

#[test]
fn export_owns_only_what_its_index_lists_and_trusts_no_plan_field() {
    let sb = Sandbox::new();
    sb.write("field.geojson", FIELD);
    plan_in(&sb, "field.geojson", &[]);
    std::fs::create_dir(sb.path("u")).unwrap();
    sb.write("u/mine.plan", "precious");
    sb.cofre(&["export", "plan.json", "--format", "wpl", "--out", "u"])
        .assert_bad_input(&["--out u", "mine.plan"]);
    assert_eq!(sb.read("u/mine.plan"), "precious");
    // An export's own folder is replaced, files it no longer writes included.
    assert_eq!(
        sb.cofre(&["export", "plan.json", "--format", "wpl", "--out", "w"])
            .code,
        0
    );
    assert_eq!(
        sb.cofre(&["export", "plan.json", "--format", "geojson", "--out", "w"])
            .code,
        0
    );
    let mut names: Vec<String> = std::fs::read_dir(sb.path("w"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["index.json", "plan.geojson"]);
    let plan: Value = serde_json::from_str(&sb.read("plan.json")).unwrap();
    let forged = |edit: &dyn Fn(&mut Value)| {
        let mut p = plan.clone();
        edit(&mut p);
        p.to_string()
    };
    for (name, text, needles) in [
        (
            "lat.json",
            forged(&|p| p["frame"]["latitude"] = json!(91.0)),
            vec!["frame", "latitude 91"],
        ),
        (
            "pos.json",
            forged(&|p| p["positions"][0]["x"] = json!(1e300)),
            vec!["positions[0]"],
        ),
        (
            "speed.json",
            forged(&|p| p["speed"] = json!(0.0)),
            vec!["speed"],
        ),
        (
            "dup.json",
            forged(&|p| {
                let first = p["moves"][0].clone();
                p["moves"].as_array_mut().unwrap().push(first);
            }),
            vec!["another move"],
        ),
    ] {
        sb.write(name, &text);
        sb.cofre(&["export", name, "--format", "geojson", "-o", "out.geojson"])
            .assert_bad_input(&needles);
        assert!(!sb.path("out.geojson").exists());
    }
}

proptest! {
    #![proptest_config(seeded(128))]

    #[test]
    fn mutated_plans_never_fool_verify(pick in any::<prop::sample::Index>(), m in mutation()) {
        let (scenario, plan) = demo_files();
        let mut value: Value = serde_json::from_str(plan).unwrap();
        let mut all = Vec::new();
        paths(&value, &mut Vec::new(), &mut all);
        let path = pick.get(&all).clone();
        if !apply(&mut value, &path, m) {
            apply(&mut value, &path, Mutation::Retype(0));
        }
        let text = value.to_string();
        let sb = Sandbox::new();
        sb.write("s.json", scenario);
        sb.write("p.json", &text);
        let run = sb.cofre(&["verify", "s.json", "p.json"]);
        prop_assert!(!run.stderr.contains("panicked"), "{path:?} {m:?}: {}", run.stderr);
        prop_assert!((0..=2).contains(&run.code), "{path:?} {m:?}: exit {}", run.code);
        let changed = differ(&motion(&text), &motion(plan));
        if changed {
            prop_assert_ne!(run.code, 0, "{:?} {:?} changed the plan and verified:\n{}", path, m, run.stdout);
        }
    }
}

/// A layered move's waypoints negated (layers at −2.5 m and −5 m, under
/// the ground) or at half a layer spacing passed `verify`, and `export`
/// then wrote them: layers are `k × layer_spacing` above the formation,
/// k ≥ 1.
#[test]
fn layers_under_the_ground_or_between_spacings_fail() {
    let sb = Sandbox::new();
    std::fs::copy(
        crate::common::fixture("dense-yard.geojson"),
        sb.path("yard.geojson"),
    )
    .unwrap();
    let plan = plan_in(&sb, "yard.geojson", &[]);
    let layered = plan["moves"]
        .as_array()
        .unwrap()
        .iter()
        .position(|m| m.get("waypoints").is_some())
        .expect("the yard's plan flies a layer");
    let base = plan["moves"][layered]["waypoints"][0][2].as_f64().unwrap();
    for (what, lift) in [("underground", -1.0), ("half a spacing", 0.5)] {
        let mut p = plan.clone();
        for w in p["moves"][layered]["waypoints"].as_array_mut().unwrap() {
            let z = w[2].as_f64().unwrap();
            w[2] = (base + (z - base) * lift).into();
        }
        sb.write("forged.json", &p.to_string());
        let run = sb.cofre(&["verify", "yard.geojson", "forged.json"]);
        assert_eq!(run.code, 1, "{what}: {}", run.stdout);
        assert!(
            run.stdout.contains("FAIL timing") && run.stdout.contains("layers are k ×"),
            "{what}: {}",
            run.stdout
        );
        let run = sb.cofre(&[
            "export",
            "yard.geojson",
            "forged.json",
            "--format",
            "skybrush",
            "-o",
            "show.zip",
        ]);
        assert_eq!(run.code, 1, "{what}: {}", run.stderr);
        assert!(!sb.path("show.zip").exists());
    }
}

/// Far from the origin, the old relative tolerance let a plan move two
/// starts by almost a centimetre and pass a safety distance it does not
/// keep: the plan's copies must equal the scenario's exactly, and what is
/// checked is flown from the scenario's own starts.
#[test]
fn copies_a_centimetre_off_never_verify() {
    let sb = Sandbox::new();
    let x0 = 9.999e6;
    let uavs: Vec<Value> = (0..6)
        .map(|i| json!({"id": format!("u{i}"), "x": x0 + 10.0 + 20.0 * i as f64, "y": 5.0}))
        .collect();
    let scenario = json!({"region": {"polygon": [[x0, 0], [x0 + 200.0, 0], [x0 + 200.0, 200], [x0, 200]]},
        "sensing_range": 100, "uavs": uavs});
    sb.write("far.json", &scenario.to_string());
    let mut plan = plan_in(&sb, "far.json", &[]);
    assert_eq!(sb.cofre(&["verify", "far.json", "plan.json"]).code, 0);
    let x = plan["moves"][0]["from"][0].as_f64().unwrap();
    plan["moves"][0]["from"][0] = (x + 0.0098).into();
    sb.write("shifted.json", &plan.to_string());
    let run = sb.cofre(&["verify", "far.json", "shifted.json"]);
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(run.stdout.contains("FAIL starts"), "{}", run.stdout);
}

/// A plan flown at a sensor cone's verified altitude exported at another
/// (its footprint no longer the barrier's) was written without a word, and
/// `certify` and `intrude` judged a plan made at `--altitude 100` with the
/// scenario's default: each now compares the plan with the scenario.
#[test]
fn a_sensor_formation_is_judged_and_flown_at_its_altitude() {
    let sb = Sandbox::new();
    let uavs: Vec<Value> = (0..80)
        .map(|i| json!({"id": format!("u{i}"), "x": 10.0 + 12.0 * (i % 40) as f64, "y": 480.0 + 40.0 * (i / 40) as f64}))
        .collect();
    let scenario = json!({"region": {"width": 1000, "height": 1000},
        "sensor": {"half_angle_deg": 40, "max_range": 200}, "altitude": 50, "uavs": uavs});
    sb.write("s.json", &scenario.to_string());
    let run = sb.cofre(&["plan", "s.json", "-o", "p.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    sb.cofre(&[
        "export",
        "s.json",
        "p.json",
        "--format",
        "skybrush",
        "-o",
        "show.zip",
        "--altitude",
        "20",
    ])
    .assert_bad_input(&["--altitude 20", "sensor"]);
    assert!(!sb.path("show.zip").exists());
    let run = sb.cofre(&["plan", "s.json", "--altitude", "auto", "-o", "pauto.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    sb.cofre(&["certify", "s.json", "pauto.json"])
        .assert_bad_input(&["pauto.json", "not a plan of this scenario"]);
    sb.cofre(&["intrude", "s.json", "pauto.json", "--paths", "10"])
        .assert_bad_input(&["pauto.json", "not a plan of this scenario"]);
    // At the altitude it was made with, both judge it.
    assert_eq!(
        sb.cofre(&["certify", "s.json", "pauto.json", "--altitude", "auto"])
            .code,
        0
    );
}

/// Verifies `plan` (written to `forged.json`) against `scenario`.
fn verify_forged(sb: &Sandbox, scenario: &str, plan: &Value) -> Run {
    sb.write("forged.json", &plan.to_string());
    sb.cofre(&["verify", scenario, "forged.json"])
}

/// A `bottleneck` plan relabelled `optimal` verified (it flies more than
/// the optimum): a solver's label claims its defining property, which
/// `verify` re-solves.
#[test]
fn a_solver_label_claims_what_the_solver_guarantees() {
    let sb = demo_sandbox();
    for (made, timing, claimed, what) in [
        ("bottleneck", "same-speed", "optimal", "total distance"),
        ("bottleneck", "same-speed", "ilp", "total distance"),
        ("optimal", "same-speed", "bottleneck", "longest flight time"),
        (
            "bottleneck",
            "synchronized",
            "capt",
            "total squared distance",
        ),
    ] {
        let mut plan = plan_in(
            &sb,
            "d/scenario.json",
            &["--solver", made, "--timing", timing],
        );
        let honest = verify_forged(&sb, "d/scenario.json", &plan);
        assert_eq!(honest.code, 0, "{made}: {}", honest.stdout);
        assert!(honest.stdout.contains("PASS solver"), "{}", honest.stdout);
        plan["solver"] = json!(claimed);
        let run = verify_forged(&sb, "d/scenario.json", &plan);
        assert_eq!(run.code, 1, "{made} as {claimed}: {}", run.stdout);
        assert!(
            run.stdout.contains("FAIL solver") && run.stdout.contains(what),
            "{made} as {claimed}: {}",
            run.stdout
        );
    }
}

/// `{"by":"reassign","layers":0,"layer_lower_bound":99,"extra_distance":1e9}`
/// passed: the planner's record of its deconfliction is checked against
/// the moves.
#[test]
fn the_deconflicted_block_is_checked() {
    let sb = demo_sandbox();
    let plan = read_json(&sb, "d/plan-optimal.json");
    for (block, needle) in [
        (
            json!({"by": "reassign", "layers": 0, "layer_lower_bound": 99, "extra_distance": 1e9}),
            "layer_lower_bound",
        ),
        (
            json!({"by": "delays", "layers": 0, "layer_lower_bound": 0, "extra_distance": 0}),
            "deconflicted.by",
        ),
        (
            json!({"by": "layers", "layers": 3, "layer_lower_bound": 1, "extra_distance": 0}),
            "deconflicted.layers",
        ),
        (
            json!({"by": "layers", "layers": 0, "layer_lower_bound": 0, "extra_distance": -5}),
            "extra_distance",
        ),
        (
            json!({"by": "reassign", "layers": 0, "layer_lower_bound": 0, "extra_distance": 40}),
            "extra_distance 40",
        ),
    ] {
        let mut p = plan.clone();
        p["summary"]["deconflicted"] = block.clone();
        let run = verify_forged(&sb, "d/scenario.json", &p);
        assert_eq!(run.code, 1, "{block}: {}", run.stdout);
        assert!(run.stdout.contains(needle), "{block}: {}", run.stdout);
    }
}

/// `capt_guarantee: true` ("provably collision-free") passed on a
/// same-speed `optimal` plan: the claim holds only for CAPT's own plan.
#[test]
fn capt_guarantee_is_claimed_only_by_capts_plan() {
    let sb = demo_sandbox();
    let capt = plan_in(&sb, "d/scenario.json", &["--solver", "capt"]);
    assert_eq!(capt["summary"]["capt_guarantee"], json!(true));
    assert_eq!(verify_forged(&sb, "d/scenario.json", &capt).code, 0);
    let mut p = read_json(&sb, "d/plan-optimal.json");
    p["summary"]["capt_guarantee"] = json!(true);
    let run = verify_forged(&sb, "d/scenario.json", &p);
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(
        run.stdout
            .contains("capt_guarantee: true, but the plan is made by optimal, flown same-speed"),
        "{}",
        run.stdout
    );
}

/// The plan's own `verification` block could contradict the truth (its
/// closest pair 250 m away against a real 18.2 m) and still verify.
#[test]
fn the_recorded_verification_must_be_the_truth() {
    let sb = demo_sandbox();
    let plan = read_json(&sb, "d/plan-optimal.json");
    assert!(
        plan["verification"]["closest"]["distance"]
            .as_f64()
            .unwrap()
            < 100.0
    );
    for (path, value, needle) in [
        (
            "closest",
            json!(250.0),
            "verification.closest: 250 m recorded",
        ),
        ("conflict_count", json!(7), "verification.conflict_count: 7"),
        ("layers", json!(2), "verification.layers: 2"),
    ] {
        let mut p = plan.clone();
        if path == "closest" {
            p["verification"]["closest"]["distance"] = value;
        } else {
            p["verification"][path] = value;
        }
        let run = verify_forged(&sb, "d/scenario.json", &p);
        assert_eq!(run.code, 1, "{path}: {}", run.stdout);
        assert!(
            run.stdout.contains("FAIL summary") && run.stdout.contains(needle),
            "{path}: {}",
            run.stdout
        );
    }
    // A failing plan whose block says it passed: one position emptied.
    let mut p = plan.clone();
    let gone = p["moves"].as_array_mut().unwrap().remove(0);
    p["unassigned"] = json!([gone["uav"]]);
    p["unfilled"] = json!([gone["position"]]);
    let run = verify_forged(&sb, "d/scenario.json", &p);
    assert_eq!(run.code, 1);
    assert!(
        run.stdout
            .contains("verification.passed: true, but it does not"),
        "{}",
        run.stdout
    );
}

/// Unknown keys (a per-move `speed`, a top-level `approved: true`) passed
/// without a word, and a spare listed `unassigned` in a complete plan
/// passed: the keys are named as unchecked (a plan from a later version
/// still verifies on what this one knows), the spare fails.
#[test]
fn unknown_fields_are_named_and_mislabelled_spares_fail() {
    let sb = demo_sandbox();
    let mut p = read_json(&sb, "d/plan-optimal.json");
    p["approved"] = json!(true);
    p["moves"][3]["speed"] = json!(1000);
    p["summary"]["altitude"] = json!(-40);
    let run = verify_forged(&sb, "d/scenario.json", &p);
    assert_eq!(run.code, 0, "{}", run.stdout);
    for needle in [
        "INFO fields: 3 field(s) this version does not read",
        "`approved`",
        "`moves[3].speed`",
        "`summary.altitude`",
    ] {
        assert!(run.stdout.contains(needle), "{needle}: {}", run.stdout);
    }
    // A spare: one more UAV than positions.
    let mut s: Value = serde_json::from_str(DEMO).unwrap();
    s["uavs"]
        .as_array_mut()
        .unwrap()
        .push(json!({"id": "spare", "x": 5.0, "y": 5.0}));
    sb.write("s.json", &s.to_string());
    let mut plan = plan_in(&sb, "s.json", &[]);
    assert_eq!(plan["idle"].as_array().unwrap().len(), 1);
    plan["unassigned"] = plan["idle"].clone();
    plan["idle"] = json!([]);
    let run = verify_forged(&sb, "s.json", &plan);
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(
        run.stdout.contains("FAIL uavs") && run.stdout.contains("spares are `idle`"),
        "{}",
        run.stdout
    );
}

/// An idle UAV hovering where a position was left empty covered the gap in
/// the `barrier` check (the certificate, rightly, did not count it): the
/// barrier is the formation's, and spares are flown nowhere.
#[test]
fn spares_do_not_cover_the_barrier() {
    let sb = demo_sandbox();
    let plan = read_json(&sb, "d/plan-optimal.json");
    // Put a UAV on p1 from the start; plan; then leave it idle there.
    let mut s: Value = serde_json::from_str(DEMO).unwrap();
    let p1 = &plan["positions"][0];
    s["uavs"][0]["x"] = p1["x"].clone();
    s["uavs"][0]["y"] = p1["y"].clone();
    sb.write("s.json", &s.to_string());
    let mut p = plan_in(&sb, "s.json", &[]);
    let id = s["uavs"][0]["id"].clone();
    let moves = p["moves"].as_array_mut().unwrap();
    let k = moves.iter().position(|m| m["uav"] == id).unwrap();
    assert_eq!(moves[k]["position"], "p1");
    moves.remove(k);
    p["idle"] = json!([id]);
    p["unfilled"] = json!(["p1"]);
    let run = verify_forged(&sb, "s.json", &p);
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(run.stdout.contains("FAIL barrier"), "{}", run.stdout);
    assert!(run.stdout.contains("FAIL certificate"), "{}", run.stdout);
}

/// `repair … --failed u18,u19` when only u18 failed verified against its
/// base, and u19 — healthy, hovering where it was — was dropped from the
/// separation check. Which UAVs failed is the operator's fact: `verify`,
/// `export` and `view` take it with `--failed` and compare it exactly.
#[test]
fn which_uavs_failed_is_the_operators_fact() {
    let sb = demo_sandbox();
    let base = read_json(&sb, "d/plan-optimal.json");
    let (lost, healthy) = (
        base["moves"][0]["uav"].as_str().unwrap().to_string(),
        base["moves"][1]["uav"].as_str().unwrap().to_string(),
    );
    let both = format!("{lost},{healthy}");
    let run = sb.cofre(&[
        "repair",
        "d/scenario.json",
        "d/plan-optimal.json",
        "--failed",
        &both,
        "-o",
        "r.json",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let verify = |failed: Option<&str>| {
        let mut args = vec![
            "verify",
            "d/scenario.json",
            "r.json",
            "--base",
            "d/plan-optimal.json",
        ];
        if let Some(f) = failed {
            args.extend(["--failed", f]);
        }
        sb.cofre(&args)
    };
    assert_eq!(verify(Some(&both)).code, 0);
    // Only one failed: the plan's second name is a healthy UAV.
    let run = verify(Some(&lost));
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(
        run.stdout.contains(&format!(
            "the plan lists {healthy} as failed, but --failed does not name it"
        )),
        "{}",
        run.stdout
    );
    // Without the list, a repair plan says what it needs and does not pass.
    let run = verify(None);
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(run.stdout.contains("--failed LIST"), "{}", run.stdout);
    // --failed needs --base.
    sb.cofre(&["verify", "d/scenario.json", "r.json", "--failed", &lost])
        .assert_bad_input(&["--base"]);
    // export and view verify a repair plan the same way (they took no
    // --base: a repair went out only with --unverified).
    let export = |failed: &str, out: &str| {
        sb.cofre(&[
            "export",
            "d/scenario.json",
            "r.json",
            "--format",
            "geojson",
            "--origin",
            "8.5,47.3",
            "-o",
            out,
            "--base",
            "d/plan-optimal.json",
            "--failed",
            failed,
        ])
    };
    let run = export(&both, "r.geojson");
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(sb.path("r.geojson").exists());
    let run = export(&lost, "wrong.geojson");
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(!sb.path("wrong.geojson").exists());
    let run = sb.cofre(&[
        "view",
        "d/scenario.json",
        "r.json",
        "-o",
        "r.html",
        "--base",
        "d/plan-optimal.json",
        "--failed",
        &both,
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stderr.contains("the plan verifies"), "{}", run.stderr);
}
