//! Regressions from two adversarial reviews of the binary (each test
//! failed before its fix): forged reports and verdicts, inputs deleted by a
//! folder swap, exits that were not one line, witnesses missing, overlaps
//! missed, exports that trusted the plan, and a panic.

mod common;

use common::Sandbox;
use serde_json::{Value, json};

const DEMO: &str = include_str!("../data/demo-scenario.json");
const FIELD: &str = include_str!("../data/field.geojson");

fn planned(sb: &Sandbox, scenario: &str, extra: &[&str]) -> Value {
    let mut args = vec!["plan", scenario, "-o", "plan.json"];
    args.extend_from_slice(extra);
    let run = sb.cofre(&args);
    assert!(run.code <= 1, "{}", run.stderr);
    serde_json::from_str(&sb.read("plan.json")).unwrap()
}

#[test]
fn plan_strings_cannot_drive_the_terminal() {
    let sb = Sandbox::new();
    sb.write("s.json", DEMO);
    let mut plan = planned(&sb, "s.json", &[]);
    plan["moves"][0]["uav"] = json!("u1\u{1b}[2J\u{7}\r\nPASS forged: every check passed");
    plan["timing"] = json!("same-speed\u{1b}]0;owned\u{7}");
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
fn false_region_and_capt_verdicts_fail_verification() {
    let sb = Sandbox::new();
    sb.write("s.json", DEMO);
    let plan = planned(&sb, "s.json", &[]);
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
    let mut capt = planned(&sb, "close.json", &["--solver", "capt"]);
    assert_eq!(capt["summary"]["capt_guarantee"], json!(false));
    capt["summary"]["capt_guarantee"] = json!(true);
    sb.write("capt-lie.json", &capt.to_string());
    let run = sb.cofre(&["verify", "close.json", "capt-lie.json"]);
    assert_eq!(run.code, 1);
    assert!(run.stdout.contains("capt_guarantee"), "{}", run.stdout);
}

#[test]
fn experiment_never_deletes_its_config_or_the_working_folder() {
    let sb = Sandbox::new();
    std::fs::create_dir(sb.path("e")).unwrap();
    sb.write("e/sweep.svg", "seeds = 1\n");
    sb.cofre(&[
        "experiment",
        "--quick",
        "--config",
        "e/sweep.svg",
        "--out",
        "e",
    ])
    .assert_bad_input(&["--out", "e/sweep.svg"]);
    assert_eq!(sb.read("e/sweep.svg"), "seeds = 1\n");
    sb.cofre(&["experiment", "--quick", "--out", "."])
        .assert_bad_input(&["--out ."]);
}

#[test]
fn a_u_shaped_region_that_leaks_has_a_witness() {
    let sb = Sandbox::new();
    sb.write(
        "u.json",
        &json!({"region": {"polygon": [[0,0],[120,0],[120,90],[90,90],[90,30],[30,30],[30,90],[0,90]]},
                "layout": "perimeter", "sensing_range": 15, "safety_distance": 0.0,
                "uavs": (0..36).map(|k| json!({"id": format!("u{k}"), "x": 0, "y": 0})).collect::<Vec<_>>()})
        .to_string(),
    );
    sb.write("pts.json", "[[79.8,34.9],[99.5,17.5],[119.2,-0.6]]");
    let run = sb.cofre(&["certify", "u.json", "pts.json", "--json"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    let c: Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(c["certified"], json!(false));
    assert!(
        c["witness"]["path"]
            .as_array()
            .is_some_and(|p| p.len() >= 2),
        "{c}"
    );
}

#[test]
fn usage_and_input_errors_are_one_named_line() {
    let sb = Sandbox::new();
    sb.cofre(&[]).assert_bad_input(&["no command"]);
    sb.write("s.json", DEMO);
    planned(&sb, "s.json", &[]);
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
fn help_to_a_full_disk_is_an_error() {
    let out = std::process::Command::new(common::binary())
        .arg("--help")
        .stdout(std::fs::File::create("/dev/full").unwrap())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).starts_with("error: standard output"));
}

#[test]
fn demo_leaves_no_folder_behind_on_failure() {
    let sb = Sandbox::new();
    let out = std::process::Command::new(common::binary())
        .args(["demo", "--out", "a/b/c"])
        .current_dir(sb.path(""))
        .stdout(std::fs::File::create("/dev/full").unwrap())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(!sb.path("a").exists(), "a/ left behind");
}

#[test]
fn a_tiny_region_inside_a_huge_one_overlaps() {
    let sb = Sandbox::new();
    let regions = json!([
        {"id": "big", "polygon": [[-1e7, -1e7], [1e7, -1e7], [1e7, 1e7], [-1e7, 1e7]]},
        {"id": "tiny", "polygon": [[0, 0], [0.005, 0], [0.005, 0.005], [0, 0.005]]}
    ]);
    sb.write(
        "o.json",
        &json!({"regions": regions, "sensing_range": 1e6, "uavs": [{"id": "a", "x": 5, "y": 5}]})
            .to_string(),
    );
    sb.cofre(&["positions", "o.json"])
        .assert_bad_input(&["overlap", "big", "tiny"]);
    // Touching squares are fine.
    let regions = json!([
        {"id": "w", "polygon": [[0, 0], [10, 0], [10, 10], [0, 10]]},
        {"id": "e", "polygon": [[10, 0], [20, 0], [20, 10], [10, 10]]}
    ]);
    let uavs: Vec<Value> = [
        (2, 2),
        (8, 8),
        (2, 8),
        (8, 2),
        (12, 2),
        (18, 8),
        (12, 8),
        (18, 2),
    ]
    .iter()
    .enumerate()
    .map(|(k, &(x, y))| json!({"id": format!("u{k}"), "x": x, "y": y}))
    .collect();
    sb.write(
        "t.json",
        &json!({"regions": regions, "sensing_range": 30, "uavs": uavs}).to_string(),
    );
    let run = sb.cofre(&["layout", "t.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
}

#[test]
fn generate_handles_tiny_convex_boxes_and_read_only_outputs_stay_so() {
    let sb = Sandbox::new();
    let run = sb.cofre(&[
        "generate",
        "--width",
        "0.002",
        "--height",
        "0.002",
        "--range",
        "0.001",
        "--safety-distance",
        "0",
        "--shape",
        "convex",
        "-o",
        "tiny.json",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        sb.write("ro.json", "old");
        std::fs::set_permissions(sb.path("ro.json"), std::fs::Permissions::from_mode(0o444))
            .unwrap();
        sb.write("s.json", DEMO);
        assert_eq!(sb.cofre(&["plan", "s.json", "-o", "ro.json"]).code, 0);
        let mode = std::fs::metadata(sb.path("ro.json"))
            .unwrap()
            .permissions()
            .mode();
        assert_eq!(mode & 0o777, 0o444);
    }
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

#[test]
fn synchronized_missions_keep_each_uav_s_own_speed() {
    let sb = Sandbox::new();
    let run = sb.cofre(&[
        "generate",
        "--width",
        "1000",
        "--height",
        "600",
        "--range",
        "60",
        "--safety-distance",
        "15",
        "--seed",
        "1",
        "--geojson",
        "-o",
        "t.geojson",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let plan = planned(&sb, "t.geojson", &["--solver", "capt"]);
    let run = sb.cofre(&[
        "export",
        "t.geojson",
        "plan.json",
        "--format",
        "qgc",
        "--out",
        "m",
        "--altitude",
        "30",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let mut slower = 0;
    for m in plan["moves"].as_array().unwrap() {
        let (d, t) = (
            m["distance"].as_f64().unwrap(),
            m["arrive"].as_f64().unwrap() - m["depart"].as_f64().unwrap(),
        );
        if d == 0.0 {
            continue;
        }
        let file: Value =
            serde_json::from_str(&sb.read(&format!("m/{}.plan", m["uav"].as_str().unwrap())))
                .unwrap();
        let speed = file["mission"]["items"]
            .as_array()
            .unwrap()
            .iter()
            .find(|i| i["command"] == 178)
            .unwrap()["params"][1]
            .as_f64()
            .unwrap();
        assert!(
            (speed - d / t).abs() < 1e-9 * (d / t),
            "{} flies {speed}, the plan {}",
            m["uav"],
            d / t
        );
        assert_eq!(file["mission"]["cruiseSpeed"].as_f64(), Some(speed));
        slower += (speed < 10.0 * (1.0 - 1e-6)) as usize;
    }
    assert!(
        slower > 0,
        "a synchronized plan has UAVs slower than the scenario's speed"
    );
}

#[test]
fn export_owns_only_what_its_index_lists_and_trusts_no_plan_field() {
    let sb = Sandbox::new();
    sb.write("field.geojson", FIELD);
    planned(&sb, "field.geojson", &[]);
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

#[test]
fn export_takes_the_layout_the_plan_was_made_with() {
    let sb = Sandbox::new();
    let run = sb.cofre(&[
        "generate", "--width", "800", "--height", "600", "--range", "90", "--seed", "3", "-o",
        "g.json",
    ]);
    assert_eq!(run.code, 0);
    planned(&sb, "g.json", &["--layout", "steiner"]);
    let run = sb.cofre(&[
        "export",
        "g.json",
        "plan.json",
        "--format",
        "skybrush",
        "--out",
        "sk",
    ]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    let run = sb.cofre(&[
        "export",
        "g.json",
        "plan.json",
        "--format",
        "skybrush",
        "--out",
        "sk",
        "--layout",
        "steiner",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
}

#[test]
fn regions_across_the_antimeridian_are_not_written_as_plain_longitudes() {
    let sb = Sandbox::new();
    // A 2 km × 1 km field straddling 180° E, and a grid of UAVs in it.
    let mut features = vec![json!({"type": "Feature", "properties": {"role": "region"},
        "geometry": {"type": "Polygon", "coordinates": [[[179.99, -16.5], [-179.99, -16.5], [-179.99, -16.49], [179.99, -16.49], [179.99, -16.5]]]}})];
    for i in 0..8 {
        for j in 0..4 {
            let lon = 179.9915 + i as f64 * 0.0025;
            let lon = if lon > 180.0 { lon - 360.0 } else { lon };
            features.push(
                json!({"type": "Feature", "properties": {"role": "uav", "id": format!("u{i}-{j}")},
                "geometry": {"type": "Point", "coordinates": [lon, -16.4985 + j as f64 * 0.0025]}}),
            );
        }
    }
    sb.write(
        "am.geojson",
        &json!({"type": "FeatureCollection", "cofre": {"sensing_range": 300, "altitude": 30}, "features": features})
            .to_string(),
    );
    let run = sb.cofre(&["plan", "am.geojson", "-o", "plan.json"]);
    assert!(run.code <= 1, "{}", run.stderr);
    for format in ["qgc", "geojson"] {
        sb.cofre(&["export", "plan.json", "--format", format, "--out", format])
            .assert_bad_input(&["antimeridian"]);
    }
    // Skybrush is in metres: fine.
    assert_eq!(
        sb.cofre(&["export", "plan.json", "--format", "skybrush", "-o", "s.zip"])
            .code,
        0
    );
}
