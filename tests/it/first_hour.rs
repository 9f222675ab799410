//! The first hour of a new user (issue 28): an operator's own field drawn
//! by hand, a researcher's comparison and sweep, with the README and
//! `--help` only. Each test fails on the binary before that work.

use crate::common::{DEMO, FIELD, Sandbox, read_json};
use serde_json::Value;

const README: &str = include_str!("../../README.md");

/// The README's complete GeoJSON example: the first `json` block of its
/// "Planning your own field" section.
fn readme_field() -> &'static str {
    let section = README
        .split("## Planning your own field")
        .nth(1)
        .expect("README has the section");
    let block = section
        .split("```json\n")
        .nth(1)
        .expect("a json block in it");
    &block[..block.find("```").expect("closed")]
}

/// The README's example with `edit` applied, written to `name`.
fn edited(sb: &Sandbox, name: &str, edit: impl FnOnce(&mut Value)) -> String {
    let mut v: Value = serde_json::from_str(readme_field()).unwrap();
    edit(&mut v);
    sb.write(name, &v.to_string());
    name.to_string()
}

fn features(v: &mut Value) -> &mut Vec<Value> {
    v["features"].as_array_mut().unwrap()
}

#[test]
fn the_readme_field_plans_and_exports_as_written() {
    let sb = Sandbox::new();
    sb.write("field-zurich.geojson", readme_field());
    // The commands the README shows, and the output it prints.
    let layout = sb.cofre(&["layout", "field-zurich.geojson"]);
    assert_eq!(layout.code, 0, "{}", layout.stderr);
    let shown = README
        .split("$ cofre layout field-zurich.geojson\n")
        .nth(1)
        .unwrap();
    let shown: Vec<&str> = shown.lines().take_while(|l| !l.starts_with('$')).collect();
    assert_eq!(layout.stdout.lines().collect::<Vec<_>>(), shown);
    let plan = sb.cofre(&["plan", "field-zurich.geojson", "-o", "zurich-plan.json"]);
    assert_eq!(plan.code, 0, "{}", plan.stderr);
    let export = sb.cofre(&[
        "export",
        "field-zurich.geojson",
        "zurich-plan.json",
        "--format",
        "qgc",
        "--out",
        "zurich-missions/",
    ]);
    assert_eq!(export.code, 0, "{}", export.stderr);
    let index = read_json(&sb, "zurich-missions/index.json");
    assert!(!index["files"].as_array().unwrap().is_empty());
    // And it is the operator's case: an L (no diagonals), a yard, a frame.
    assert!(layout.stdout.contains("diagonals (cannot be built)"));
    assert!(plan.stderr.contains("lon 8.5"), "{}", plan.stderr);
}

#[test]
fn a_concave_field_naming_no_layout_plans_with_steiner_and_says_so() {
    let sb = Sandbox::new();
    let name = edited(&sb, "nolayout.geojson", |v| {
        features(v)[0]["properties"]
            .as_object_mut()
            .unwrap()
            .remove("layout");
    });
    let run = sb.cofre(&["plan", &name, "-o", "plan.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let notes: Vec<&str> = run
        .stderr
        .lines()
        .filter(|l| l.starts_with("note:"))
        .collect();
    assert_eq!(notes.len(), 1, "{}", run.stderr);
    assert!(
        notes[0].contains("region \"field\"") && notes[0].contains("`steiner`"),
        "{}",
        notes[0]
    );
    // The same plan as naming steiner.
    sb.write("steiner.geojson", readme_field());
    let named = sb.cofre(&["plan", "steiner.geojson", "-o", "named.json"]);
    assert_eq!(named.code, 0);
    assert!(!named.stderr.contains("note:"));
    let (a, b) = (read_json(&sb, "plan.json"), read_json(&sb, "named.json"));
    assert_eq!(a["moves"], b["moves"]);
    // A convex region that names no layout still gets the diagonals, quietly.
    sb.write("demo.json", DEMO);
    let demo = sb.cofre(&["layout", "demo.json"]);
    assert!(demo.stdout.starts_with("region: diagonals layout"));
    assert!(!demo.stderr.contains("note:"));
}

#[test]
fn layout_and_positions_size_a_fleet_of_any_size() {
    let sb = Sandbox::new();
    let name = edited(&sb, "two.geojson", |v| features(v).truncate(4));
    let layout = sb.cofre(&["layout", &name]);
    assert_eq!(layout.code, 0, "{}", layout.stderr);
    assert!(
        layout.stdout.contains(
            "positions: 13 to fill, 2 UAVs (too few to plan); with every region's layout: diagonals (cannot be built), mst 13, steiner 13, perimeter 18"
        ),
        "{}",
        layout.stdout
    );
    let json = sb.cofre(&["layout", &name, "--json"]);
    let v: Value = serde_json::from_str(&json.stdout).unwrap();
    assert_eq!(
        (v["positions"].as_u64(), v["uavs"].as_u64()),
        (Some(13), Some(2))
    );
    assert_eq!(v["positions_by_layout"]["perimeter"], 18);
    assert!(v["positions_by_layout"]["diagonals"].is_null());
    // No fleet at all: positions still lists them.
    let none = edited(&sb, "none.geojson", |v| features(v).truncate(2));
    let positions = sb.cofre(&["positions", &none]);
    assert_eq!(positions.code, 0, "{}", positions.stderr);
    let p: Value = serde_json::from_str(&positions.stdout).unwrap();
    assert_eq!(p.as_array().unwrap().len(), 13);
    // plan still refuses the fleet, as bad input.
    sb.cofre(&["plan", &name])
        .assert_bad_input(&["2 UAVs", "13"]);
}

#[test]
fn too_few_uavs_are_told_which_layout_or_range_fits() {
    let sb = Sandbox::new();
    sb.write("field-zurich.geojson", readme_field());
    let run = sb.cofre(&["plan", "field-zurich.geojson", "--layout", "perimeter"]);
    run.assert_bad_input(&[
        "14 UAVs, but the barrier has 18 potential positions",
        "layout `mst` (13 positions; `--layout mst`)",
        "layout `steiner` (13 positions; `--layout steiner`)",
        "a sensing range of at least",
    ]);
    // The range it names is enough: the same fleet plans with it.
    let line = run.stderr.trim_end();
    let range: f64 = line
        .rsplit("at least ")
        .next()
        .unwrap()
        .trim_end_matches(" m")
        .parse()
        .unwrap_or_else(|e| panic!("{line}: {e}"));
    let longer = edited(&sb, "longer.geojson", |v| {
        features(v)[0]["properties"]["layout"] = "perimeter".into();
        v["cofre"]["sensing_range"] = range.into();
    });
    let plan = sb.cofre(&["plan", &longer, "-o", "p.json"]);
    assert_eq!(plan.code, 0, "{}", plan.stderr);
    // A sensor cone's range is its footprint: that is what is named, with
    // the way to grow it.
    let cone = crate::common::fixture("sensor-alt50.json");
    sb.cofre(&["plan", &cone])
        .assert_bad_input(&["a sensor footprint of radius at least", "`--altitude auto`"]);
    assert_eq!(
        sb.cofre(&["plan", &cone, "--altitude", "auto", "-o", "c.json"])
            .code,
        0
    );
}

#[test]
fn a_uav_outside_every_region_is_placed_in_lon_lat_and_an_area_suggested() {
    let sb = Sandbox::new();
    let name = edited(&sb, "noarea.geojson", |v| {
        features(v).retain(|f| f["properties"]["role"] != "area");
    });
    sb.cofre(&["plan", &name]).assert_bad_input(&[
        "noarea.geojson",
        "uav \"u1\"",
        "lon 8.5421, lat 47.3691 as drawn",
        r#""role": "area""#,
    ]);
}

#[test]
fn plan_names_the_frames_origin_in_lon_lat() {
    let sb = Sandbox::new();
    sb.write("field.geojson", FIELD);
    let run = sb.cofre(&["plan", "field.geojson", "-o", "plan.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let plan = read_json(&sb, "plan.json");
    let frame = &plan["frame"];
    let line = run
        .stderr
        .lines()
        .find(|l| l.starts_with("frame: "))
        .unwrap_or_else(|| panic!("no frame line: {}", run.stderr));
    let lon = format!("lon {:.6}", frame["longitude"].as_f64().unwrap());
    let lat = format!("lat {:.6}", frame["latitude"].as_f64().unwrap());
    assert!(
        line.contains(&lon) && line.contains(&lat),
        "{line} / {frame}"
    );
    // A scenario in metres has no frame, and no such line.
    sb.write("demo.json", DEMO);
    let metres = sb.cofre(&["plan", "demo.json", "-o", "demo-plan.json"]);
    assert!(!metres.stderr.contains("frame:"));
}

#[test]
fn help_says_json_or_geojson_and_explains_the_summary() {
    let sb = Sandbox::new();
    for cmd in [
        "plan",
        "verify",
        "certify",
        "intrude",
        "repair",
        "layout",
        "positions",
        "export",
        "view",
    ] {
        let run = sb.cofre(&[cmd, "--help"]);
        assert_eq!(run.code, 0);
        assert!(
            run.stdout
                .contains("(JSON or GeoJSON, or JSON naming a Shapefile, KML or CSV)"),
            "{cmd} --help: {}",
            run.stdout
        );
    }
    let plan = sb.cofre(&["plan", "--help"]).stdout;
    assert!(
        plan.contains("layer(s)") && plan.contains("transit layer"),
        "{plan}"
    );
    // A missing argument names the command's help.
    let view = sb.cofre(&["view", "plan.json"]);
    assert_eq!(view.code, 2);
    assert!(
        view.stderr.contains("`cofre view --help`"),
        "{}",
        view.stderr
    );
}

#[test]
fn solver_all_compares_every_solver_on_the_users_scenario() {
    let sb = Sandbox::new();
    sb.write("field.geojson", FIELD);
    let run = sb.cofre(&["plan", "field.geojson", "--solver", "all", "-o", "cmp"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let rows: Vec<&str> = run.stdout.lines().collect();
    assert!(rows[0].starts_with("solver") && rows[0].contains("certified"));
    for s in ["optimal", "greedy", "bottleneck", "capt"] {
        assert!(rows.iter().any(|r| r.starts_with(s)), "{s}: {}", run.stdout);
        let plan = read_json(&sb, &format!("cmp/plan-{s}.json"));
        assert_eq!(plan["solver"], s);
        assert!(sb.read(&format!("cmp/plan-{s}.svg")).starts_with("<svg"));
    }
    // The ILP refuses 92 positions × 100 UAVs, with its reason, and writes nothing.
    let ilp = rows.iter().find(|r| r.starts_with("ilp")).unwrap();
    assert!(ilp.contains("not run:") && ilp.contains("9200"), "{ilp}");
    assert!(!sb.path("cmp/plan-ilp.json").exists());
    // The table's optimal row is the plan's own total.
    let optimal = read_json(&sb, "cmp/plan-optimal.json");
    let total = format!(
        "{:.1}",
        optimal["summary"]["total_distance"].as_f64().unwrap()
    );
    assert!(
        rows.iter()
            .any(|r| r.starts_with("optimal") && r.contains(&total))
    );
    // Flags that make no sense for a comparison are refused.
    sb.cofre(&["plan", "field.geojson", "--solver", "all", "--svg", "x.svg"])
        .assert_bad_input(&["--svg"]);
    assert!(!sb.path("x.svg").exists());
}

#[test]
fn export_names_the_grounded_uavs_and_skybrush_records_its_origin() {
    let sb = Sandbox::new();
    sb.write("field.geojson", FIELD);
    let plan = sb.cofre(&["plan", "field.geojson", "-o", "plan.json"]);
    assert_eq!(plan.code, 0);
    let p = read_json(&sb, "plan.json");
    let idle: Vec<&str> = p["idle"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(idle.len(), 8);
    let run = sb.cofre(&[
        "export",
        "field.geojson",
        "plan.json",
        "--format",
        "skybrush",
        "--out",
        "show",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let line = run
        .stderr
        .lines()
        .find(|l| l.contains("no flight"))
        .unwrap_or_else(|| panic!("{}", run.stderr));
    assert!(line.starts_with("export: 8 UAVs get no flight"), "{line}");
    for id in &idle {
        assert!(line.contains(id), "{id} missing from {line}");
    }
    let index = read_json(&sb, "show/index.json");
    assert_eq!(index["origin"]["longitude"], p["frame"]["longitude"]);
    assert_eq!(index["origin"]["latitude"], p["frame"]["latitude"]);
    assert!(index["axes"].as_str().unwrap().contains("x metres east"));
    // A plan with every UAV flying names nobody.
    sb.write("demo.json", DEMO);
    assert_eq!(
        sb.cofre(&["plan", "demo.json", "-o", "demo-plan.json"])
            .code,
        0
    );
    let demo = sb.cofre(&[
        "export",
        "demo.json",
        "demo-plan.json",
        "--format",
        "skybrush",
        "-o",
        "demo.zip",
    ]);
    assert_eq!(demo.code, 0, "{}", demo.stderr);
    assert!(!demo.stderr.contains("no flight"));
}

#[test]
fn experiment_help_lists_the_defaults_a_sweep_really_uses() {
    let sb = Sandbox::new();
    let help = sb.cofre(&["experiment", "--help"]).stdout;
    assert!(
        help.contains("each list or value not given keeps its default"),
        "{help}"
    );
    assert!(!help.contains("src/"), "{help}");
    // The quick sweep's own record of itself agrees with the help.
    let run = sb.cofre(&["experiment", "--quick", "--out", "q"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let sweep: toml::Value = toml::from_str(&sb.read("q/sweep.toml")).unwrap();
    let list = |key: &str| -> String {
        sweep[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| match v {
                toml::Value::Float(f) => format!("{f}"),
                toml::Value::Integer(i) => format!("{i}"),
                toml::Value::String(s) => s.clone(),
                other => panic!("{other}"),
            })
            .collect::<Vec<_>>()
            .join(",")
    };
    let quick = help
        .lines()
        .find(|l| l.starts_with("--quick starts from:"))
        .unwrap_or_else(|| panic!("{help}"));
    assert!(
        quick.contains(&format!("--sensing-ranges {}", list("sensing_ranges"))),
        "{quick}"
    );
    assert!(
        quick.contains(&format!("--seeds {}", sweep["seeds"])),
        "{quick}"
    );
    assert!(
        help.contains(&format!("--solvers {}", list("solvers"))),
        "{help}"
    );
    assert!(
        help.contains(&format!("--sides {}", list("sides"))),
        "{help}"
    );
    // summary.md says how to regenerate with the program, not with cargo.
    let summary = sb.read("q/summary.md");
    assert!(
        summary.contains("Regenerate with `cofre experiment"),
        "{summary}"
    );
    assert!(!summary.contains("cargo run"));
    // The plots: solve time in the summary's milliseconds, the ILP drawn
    // beside the optimum it equals, an all-zero chart said to be so.
    assert!(summary.contains("Solve time (ms)"));
    let solve = sb.read("q/solve-time.svg");
    assert!(solve.contains("solve time (ms)"), "{solve}");
    let distance = sb.read("q/total-distance.svg");
    assert!(distance.contains("<tspan>ilp:</tspan>") && distance.contains("same as optimal"));
    let delays = sb.read("q/delays.svg");
    assert!(delays.contains("every value is 0") && !delays.contains("<polyline"));
}

/// The range a too-few message suggests, parsed from its line.
fn suggested_range(line: &str) -> f64 {
    let tail = line
        .split("a sensing range of at least ")
        .nth(1)
        .unwrap_or_else(|| panic!("{line}"));
    tail.trim_end()
        .trim_end_matches(" m")
        .parse()
        .unwrap_or_else(|e| panic!("{line}: {e}"))
}

/// The suggested range is the least that fills the barrier (to three
/// significant digits), judged by the real count after merges: on this
/// polygon the count before merges asked for 379 m where 172 m does.
#[test]
fn the_suggested_range_is_the_least_that_fits() {
    let sb = Sandbox::new();
    let scenario = |r: f64| {
        serde_json::json!({"region": {"polygon": [[949.16, 512.48], [449.16, 686.35], [438.69, 689.17],
            [420.09, 648.95], [180.98, 555.02], [716.38, 196.12], [726.23, 478.22]]},
            "sensing_range": r, "safety_distance": 10, "layout": "diagonals",
            "uavs": (0..8).map(|i| serde_json::json!({"id": format!("u{i}"),
                "x": 500 + 11 * (i % 3), "y": 500 + 11 * (i / 3)})).collect::<Vec<_>>()})
        .to_string()
    };
    sb.write("s.json", &scenario(150.0));
    let run = sb.cofre(&["plan", "s.json"]);
    run.assert_bad_input(&["8 UAVs"]);
    let r = suggested_range(&run.stderr);
    sb.write("r.json", &scenario(r));
    assert_eq!(
        sb.cofre(&["plan", "r.json", "-o", "p.json"]).code,
        0,
        "r = {r}"
    );
    let unit = 10f64.powi(r.log10().floor() as i32 - 2);
    sb.write("less.json", &scenario(r - unit));
    sb.cofre(&["plan", "less.json"])
        .assert_bad_input(&["8 UAVs, but"]);
}

/// A cone whose largest footprint is too small is told so, not sent to
/// an altitude that cannot help.
#[test]
fn a_cone_too_small_at_any_altitude_is_told_its_largest_footprint() {
    let sb = Sandbox::new();
    let uavs: Vec<Value> = (0..12)
        .map(|i| serde_json::json!({"id": format!("u{i}"), "x": 5 + 60 * i, "y": 5}))
        .collect();
    sb.write(
        "cone.json",
        &serde_json::json!({"region": {"width": 1000, "height": 1000},
            "sensor": {"half_angle_deg": 45, "max_range": 200}, "uavs": uavs})
        .to_string(),
    );
    let run = sb.cofre(&["plan", "cone.json"]);
    run.assert_bad_input(&["this cone's largest is 141.4 m", "a longer `max_range`"]);
    assert!(!run.stderr.contains("--altitude auto"), "{}", run.stderr);
}

/// `layout` and `positions` size a fleet of any size, none included (no
/// `uavs` key at all); one UAV is "1 UAV".
#[test]
fn layout_runs_without_a_fleet_and_with_a_faulty_one() {
    let sb = Sandbox::new();
    sb.write(
        "none.json",
        r#"{"region": {"width": 1000, "height": 1000}, "sensing_range": 180}"#,
    );
    let run = sb.cofre(&["layout", "none.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stdout.contains("16 to fill, 0 UAVs (too few to plan)"),
        "{}",
        run.stdout
    );
    sb.cofre(&["plan", "none.json"])
        .assert_bad_input(&["none.json", "`uavs`", "empty"]);
    // A file with a bad id is a bad file, fleet or not.
    sb.write(
        "twice.json",
        r#"{"region": {"width": 1000, "height": 1000}, "sensing_range": 180,
            "uavs": [{"id": "a", "x": 1, "y": 1}, {"id": "a", "x": 9, "y": 9}]}"#,
    );
    sb.cofre(&["positions", "twice.json"])
        .assert_bad_input(&["twice.json", "\"a\""]);
    sb.write(
        "one.json",
        r#"{"region": {"width": 2, "height": 2}, "sensing_range": 3, "uavs": [{"id": "a", "x": 0.5, "y": 0.5}]}"#,
    );
    let run = sb.cofre(&["layout", "one.json"]);
    assert!(run.stdout.contains(", 1 UAV;"), "{}", run.stdout);
    // One UAV has no closest pair: the comparison says `-`, not NaN.
    let all = sb.cofre(&["plan", "one.json", "--solver", "all"]);
    assert_eq!(all.code, 0, "{}", all.stderr);
    assert!(
        !all.stdout.contains("NaN") && all.stdout.contains(" - "),
        "{}",
        all.stdout
    );
}

/// With an area, every start must be in it: the hint says so instead of
/// "a region or the area"; a lone concave region is "the region".
#[test]
fn the_start_rule_and_a_lone_region_are_named_right() {
    let sb = Sandbox::new();
    let name = edited(&sb, "noarea.geojson", |v| {
        features(v).retain(|f| f["properties"]["role"] != "area");
    });
    let run = sb.cofre(&["plan", &name]);
    run.assert_bad_input(&[
        "without an area UAVs start inside a region",
        "around every start",
    ]);
    sb.write(
        "l.json",
        r#"{"region": {"polygon": [[0, 0], [1000, 0], [1000, 400], [400, 400], [400, 1000], [0, 1000]]},
            "sensing_range": 150, "uavs": []}"#,
    );
    let run = sb.cofre(&["layout", "l.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stderr.starts_with("note: the region: no layout given"),
        "{}",
        run.stderr
    );
    // --solver all names the frame too.
    sb.write("field.geojson", FIELD);
    let all = sb.cofre(&["plan", "field.geojson", "--solver", "all"]);
    assert!(
        all.stderr.contains("frame: the plan's (0, 0) is lon 1.63"),
        "{}",
        all.stderr
    );
}

/// A very long UAV id is cut in the feature's name as in the field's.
#[test]
fn a_long_id_is_cut_in_the_features_name() {
    let sb = Sandbox::new();
    let long = "x".repeat(5000);
    let name = edited(&sb, "long.geojson", |v| {
        let f = features(v);
        f.retain(|f| f["properties"]["role"] != "area");
        f[1]["properties"]["id"] = long.clone().into();
    });
    let run = sb.cofre(&["plan", &name]);
    assert_eq!(run.code, 2);
    assert!(run.stderr.len() < 1200, "{} bytes", run.stderr.len());
}
