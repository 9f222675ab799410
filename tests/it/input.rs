//! Hostile and malformed input through the real binary: extreme numbers
//! and huge counts are refused by name, every error is one `error:` line
//! naming the file, text from inputs cannot drive the terminal, and no
//! mutation of a scenario makes cofre panic, abort or hang. Each test
//! failed before the fix it pins.

use crate::common::mutate::*;
use crate::common::*;
use proptest::prelude::*;
use serde_json::{Value, json};

/// Extreme numbers are refused by name instead of panicking in exact
/// arithmetic, wrapping a count to zero, or planning "successfully" with
/// no positions.
#[test]
fn extreme_numbers_are_refused_by_name() {
    let sb = Sandbox::new();
    let scenario = |region: Value, r: f64, speed: f64, x: f64| {
        json!({"region": region, "sensing_range": r, "speed": speed,
               "uavs": [{"id": "a", "x": x, "y": 1.0}, {"id": "b", "x": 10.0, "y": 1.0}]})
        .to_string()
    };
    let square = json!({"width": 1000, "height": 1000});
    let cases = [
        (
            scenario(square.clone(), 1e308, 10.0, 1.0),
            "`sensing_range`",
        ),
        (
            scenario(square.clone(), 1e-17, 10.0, 1.0),
            "`sensing_range`",
        ),
        (
            scenario(json!({"width": 1e308, "height": 1000}), 180.0, 10.0, 1.0),
            "`region.width`",
        ),
        (scenario(square.clone(), 180.0, 1e300, 1.0), "`speed`"),
        (scenario(square.clone(), 180.0, 10.0, 1e300), "`uavs[0].x`"),
    ];
    for (text, field) in cases {
        sb.write("s.json", &text);
        for command in ["plan", "positions"] {
            let run = sb.cofre(
                &[command, "s.json", "-o", "p.json"][..if command == "plan" { 4 } else { 2 }],
            );
            run.assert_bad_input(&["s.json", field]);
        }
    }
    assert!(!sb.path("p.json").exists());
}

/// Limits hold everywhere a barrier is built: a sweep cell asking for
/// 10¹² positions aborted asking for 135 GB; `generate` drew for hours.
#[test]
fn limits_apply_to_sweeps_generate_and_flags() {
    let sb = Sandbox::new();
    let run = sb.cofre(&[
        "experiment",
        "--quick",
        "--sensing-ranges",
        "0.001",
        "--safety-distances",
        "0",
        "--out",
        "o",
    ]);
    run.assert_bad_input(&["range 0.001", "potential positions, more than the limit"]);
    for (args, needle) in [
        (
            vec!["experiment", "--quick", "--threads", "100000"],
            "--threads 100000",
        ),
        (
            vec!["experiment", "--quick", "--seeds", "1000000000"],
            "--seeds",
        ),
        (
            vec![
                "generate",
                "--width",
                "100",
                "--height",
                "100",
                "--range",
                "20",
                "--uavs",
                "1000000000000",
            ],
            "--uavs",
        ),
        (
            vec![
                "generate", "--width", "100", "--height", "100", "--range", "20", "--uavs",
                "100000",
            ],
            "at most",
        ),
        (
            vec!["intrude", "x.json", "--paths", "1000000000000"],
            "--paths",
        ),
    ] {
        sb.cofre(&args).assert_bad_input(&[needle]);
    }
    assert!(sb.files().is_empty(), "{:?}", sb.files());
}

/// Pathological but valid inputs stay bounded: 10,000 identical moves once
/// made `verify` ask for 3.2 GB (every conflicting pair listed); 10,000
/// coincident sensing points made `certify` quadratic.
#[test]
fn copies_are_counted_not_enumerated() {
    let sb = demo_sandbox();
    let mut p = read_json(&sb, "d/plan-optimal.json");
    let first = p["moves"][0].clone();
    p["moves"] = Value::Array(vec![first; 10_000]);
    sb.write("copies.json", &p.to_string());
    let run = sb.cofre(&["verify", "d/scenario.json", "copies.json", "--json"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    let v: Value = serde_json::from_str(&run.stdout).unwrap();
    // The copies, plus the idle UAVs they pass, all within 3 m of each other.
    assert!(v["conflict_count"].as_u64().unwrap() >= 49_995_000);
    assert_eq!(v["conflicts"].as_array().unwrap().len(), 1000);
    let points: Vec<[f64; 2]> = vec![[500.0, 500.0]; 10_000];
    sb.write("points.json", &serde_json::to_string(&points).unwrap());
    let run = sb.cofre(&["certify", "d/scenario.json", "points.json"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert_no_panic(&run);
}

/// Readers: a byte-order mark is skipped; `region` as an array, control
/// characters in ids and oversized ids are refused by name; OS errors are
/// printed once; every error names the file.
#[test]
fn readers_refuse_what_they_cannot_trust() {
    let sb = demo_sandbox();
    let scenario = sb.read("d/scenario.json");
    sb.write("bom.json", &format!("\u{feff}{scenario}"));
    assert_eq!(sb.cofre(&["positions", "bom.json"]).code, 0);
    let mut s: Value = serde_json::from_str(&scenario).unwrap();
    s["region"] = json!([1000, 1000]);
    sb.write("array.json", &s.to_string());
    sb.cofre(&["positions", "array.json"]).assert_bad_input(&[
        "array.json",
        "`region`",
        "an object",
    ]);
    let mut s: Value = serde_json::from_str(&scenario).unwrap();
    s["uavs"][2]["id"] = "u3\u{1b}[31m".into();
    sb.write("ctl.json", &s.to_string());
    sb.cofre(&["positions", "ctl.json"]).assert_bad_input(&[
        "ctl.json",
        "`uavs[2].id`",
        "control character",
    ]);
    let mut s: Value = serde_json::from_str(&scenario).unwrap();
    s["uavs"][0]["id"] = "x".repeat(300).into();
    sb.write("long.json", &s.to_string());
    sb.cofre(&["positions", "long.json"])
        .assert_bad_input(&["long.json", "longer than 256 bytes"]);
    let run = sb.cofre(&["verify", "nowhere.json", "d/plan-optimal.json"]);
    run.assert_bad_input(&["nowhere.json", "cannot read"]);
    assert_eq!(
        run.stderr.matches("No such file").count(),
        1,
        "{}",
        run.stderr
    );
    let run = sb.cofre(&["verify", "d/scenario.json", "d"]);
    run.assert_bad_input(&["d", "is a folder"]);
    sb.write("bin.json", "\u{0}\u{1}");
    let run = sb.cofre(&["certify", "d/scenario.json", "bin.json"]);
    run.assert_bad_input(&["bin.json"]);
}

#[test]
fn plan_strings_cannot_drive_the_terminal() {
    let sb = Sandbox::new();
    sb.write("s.json", DEMO);
    let mut plan = plan_in(&sb, "s.json", &[]);
    plan["moves"][0]["uav"] = json!("u1\u{1b}[2J\u{7}\r\nPASS forged: every check passed");
    plan["solver"] = json!("optimal\u{1b}]0;owned\u{7}");
    sb.write("evil.json", &plan.to_string());
    // A label that is no solver's does not read as a plan; its one error
    // line is printable.
    let run = sb.cofre(&["verify", "s.json", "evil.json"]);
    assert_eq!(run.code, 2);
    assert!(
        !run.stderr.contains('\u{1b}') && !run.stderr.contains('\u{7}'),
        "{:?}",
        run.stderr
    );
    assert_eq!(run.stderr.lines().count(), 1);
    plan["solver"] = json!("optimal");
    sb.write("evil.json", &plan.to_string());
    let run = sb.cofre(&["verify", "s.json", "evil.json"]);
    assert_eq!(run.code, 1);
    assert!(
        !run.stdout.contains('\u{1b}')
            && !run.stdout.contains('\u{7}')
            && !run.stdout.contains('\r')
    );
    assert!(
        !run.stdout.lines().any(|l| l.starts_with("PASS forged")),
        "{}",
        run.stdout
    );
    plan["format"] = json!("cofre-plan/9\u{1b}[8m");
    sb.write("evil2.json", &plan.to_string());
    let run = sb.cofre(&["verify", "s.json", "evil2.json"]);
    assert_eq!(run.code, 2);
    assert!(!run.stderr.contains('\u{1b}'), "{:?}", run.stderr);
    assert_eq!(run.stderr.lines().count(), 1);
}

#[test]
fn usage_and_input_errors_are_one_named_line() {
    let sb = Sandbox::new();
    sb.cofre(&[]).assert_bad_input(&["no command"]);
    sb.write("s.json", DEMO);
    plan_in(&sb, "s.json", &[]);
    sb.cofre(&["repair", "s.json", "plan.json", "--failed", "u1,u1"])
        .assert_bad_input(&["--failed", "u1", "twice"]);
    sb.cofre(&["plan", "s.json", "-o", "nowhere/"])
        .assert_bad_input(&["nowhere/"]);
    let run = sb.cofre(&["plan", "s.json", "-o", "/dev/full"]);
    assert_eq!(
        (run.code, run.stderr.lines().count()),
        (2, 1),
        "{}",
        run.stderr
    );
    for (toml, needles) in [
        ("sides = \"x\"\n", vec!["line 1", "`sides`"]),
        (
            "seeds = 1\nseeds = 2\n",
            vec!["line 2", "`seeds`", "duplicate"],
        ),
    ] {
        sb.write("sweep.toml", toml);
        let mut all = needles.clone();
        all.push("sweep.toml");
        sb.cofre(&[
            "experiment",
            "--quick",
            "--config",
            "sweep.toml",
            "--out",
            "x",
        ])
        .assert_bad_input(&all);
    }
    let regions: Vec<Value> = (0..1001)
        .map(|k| json!({"id": format!("r{k}"), "width": 1, "height": 1}))
        .collect();
    sb.write(
        "many.json",
        &json!({"regions": regions, "sensing_range": 1, "uavs": []}).to_string(),
    );
    sb.cofre(&["positions", "many.json"])
        .assert_bad_input(&["`regions`", "1001", "1000"]);
    sb.write(
        "p3.json",
        r#"{"region": {"polygon": [[0,0],[10,0,5],[10,10]]}, "sensing_range": 5, "uavs": [{"id":"a","x":1,"y":1}]}"#,
    );
    sb.cofre(&["positions", "p3.json"]).assert_bad_input(&[
        "region.polygon[1]",
        "[x, y]",
        "3 number",
    ]);
    let mut far: Value = serde_json::from_str(DEMO).unwrap();
    far["uavs"][0]["x"] = json!(1e308);
    sb.write("far.json", &far.to_string());
    let run = sb.cofre(&["positions", "far.json"]);
    run.assert_bad_input(&["uavs[0].x", "1e308"]);
    assert!(run.stderr.len() < 200, "{}", run.stderr);
    sb.write("pts.json", "[[1e308, 0]]");
    sb.cofre(&["certify", "s.json", "pts.json"])
        .assert_bad_input(&["pts.json", "[0]"]);
    let mut thin: Value = serde_json::from_str(DEMO).unwrap();
    thin["region"]["width"] = json!(5e-324);
    sb.write("thin.json", &thin.to_string());
    sb.cofre(&["positions", "thin.json"])
        .assert_bad_input(&["width", "millimetre"]);
}

#[test]
fn a_short_geojson_position_is_an_error_not_a_panic() {
    let sb = Sandbox::new();
    for (name, ring) in [
        ("short", "[[10,50],[10.01],[10.01,50.01],[10,50]]"),
        ("empty", "[[10,50],[],[10.01,50.01],[10,50]]"),
    ] {
        sb.write(
            &format!("{name}.geojson"),
            &format!(r#"{{"type":"FeatureCollection","cofre":{{"sensing_range":100}},"features":[{{"type":"Feature","properties":{{"role":"region"}},"geometry":{{"type":"Polygon","coordinates":[{ring}]}}}}]}}"#),
        );
        sb.cofre(&["positions", &format!("{name}.geojson")])
            .assert_bad_input(&["features[0]", "coordinates[0][1]", "[longitude, latitude]"]);
    }
    // A frame written as an array is refused, as every object is.
    let mut s: Value = serde_json::from_str(DEMO).unwrap();
    s["frame"] = json!([1.6, 48.3]);
    sb.write("fa.json", &s.to_string());
    sb.cofre(&["positions", "fa.json"])
        .assert_bad_input(&["frame"]);
    // A sliver: three corners on one meridian, not quite collinear once projected.
    sb.write(
        "sliver.geojson",
        r#"{"type":"FeatureCollection","cofre":{"sensing_range":100},"features":[{"type":"Feature","properties":{"role":"region"},"geometry":{"type":"Polygon","coordinates":[[[1,48],[1,48.01],[1,48.02],[1,48]]]}},{"type":"Feature","properties":{"role":"uav","id":"a"},"geometry":{"type":"Point","coordinates":[1,48.01]}}]}"#,
    );
    sb.cofre(&["positions", "sliver.geojson"])
        .assert_bad_input(&["no area"]);
}

proptest! {
    #![proptest_config(seeded(128))]

    #[test]
    fn mutated_scenarios_exit_cleanly(pick in any::<prop::sample::Index>(), m in mutation()) {
        let (scenario, plan) = demo_files();
        let mut value: Value = serde_json::from_str(scenario).unwrap();
        let mut all = Vec::new();
        paths(&value, &mut Vec::new(), &mut all);
        let path = pick.get(&all).clone();
        if !apply(&mut value, &path, m) {
            apply(&mut value, &path, Mutation::Retype(1));
        }
        let sb = Sandbox::new();
        sb.write("s.json", &value.to_string());
        sb.write("p.json", plan);
        for args in [
            &["plan", "s.json", "-o", "out.json", "--svg", "out.svg"][..],
            &["verify", "s.json", "p.json"][..],
            &["certify", "s.json", "p.json"][..],
        ] {
            let run = sb.cofre(args);
            prop_assert!(!run.stderr.contains("panicked"), "{path:?} {m:?} {args:?}: {}", run.stderr);
            prop_assert!((0..=2).contains(&run.code), "{path:?} {m:?} {args:?}: exit {}", run.code);
            if run.code == 2 {
                prop_assert_eq!(run.stderr.lines().count(), 1, "{}", run.stderr);
                prop_assert!(run.stderr.starts_with("error: "), "{}", run.stderr);
                // Only `plan` writes: a refused plan writes nothing.
                if args[0] == "plan" {
                    prop_assert!(!sb.path("out.json").exists() && !sb.path("out.svg").exists());
                }
            }
        }
    }
}

/// A UAV's own sensing range of 400 m beside a cone whose `max_range` is
/// 300 m was accepted (and ignored the altitude): the cone sets every
/// UAV's range, so a range of its own beside it is refused by name.
#[test]
fn a_uav_range_beside_a_sensor_cone_is_refused() {
    let sb = Sandbox::new();
    let mut uavs: Vec<Value> = (0..80)
        .map(|i| json!({"id": format!("u{i}"), "x": 10.0 + 12.0 * (i % 40) as f64, "y": 480.0 + 40.0 * (i / 40) as f64}))
        .collect();
    uavs[3]["sensing_range"] = json!(400);
    let scenario = json!({"region": {"width": 1000, "height": 1000},
        "sensor": {"half_angle_deg": 40, "max_range": 300}, "uavs": uavs});
    sb.write("s.json", &scenario.to_string());
    sb.cofre(&["plan", "s.json", "-o", "p.json"])
        .assert_bad_input(&["s.json", "uavs[3].sensing_range", "sensor"]);
    assert!(!sb.path("p.json").exists());
}
