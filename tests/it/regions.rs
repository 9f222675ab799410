//! Regions of any shape and several at once, end to end: scenarios with
//! polygons and several regions plan, verify and certify under every
//! layout; `cofre layout` and `cofre positions` report them; the optimum
//! over several regions equals the dense solver's; bad polygons are named.

use crate::common::Sandbox;
use cofre::barrier::layout::LayoutKind;
use cofre::plan::generate::{GenerateParams, Shape, generate};
use cofre::plan::scenario::Scenario;
use cofre::solvers::{Instance, Solver, Timing};
use serde_json::{Value, json};
use strum::VariantArray;

fn generated(shape: Shape, layout: LayoutKind, range: f64, extra: usize, seed: u64) -> Scenario {
    let base = GenerateParams {
        width: 1000.0,
        height: 800.0,
        sensing_range: range,
        uavs: None,
        seed,
        safety_distance: 3.0,
        speed: 10.0,
        shape,
        layout,
    };
    let need = generate(&base).unwrap().uavs().len();
    generate(&GenerateParams {
        uavs: Some(need + extra),
        ..base
    })
    .unwrap()
}

/// Every shape with every layout that can be built on it: the optimal plan
/// fills every position, verifies (the verifier re-derives the polygon
/// layout) and certifies every region; the greedy certifies when complete.
#[test]
fn every_shape_and_layout_plans_verifies_and_certifies() {
    for shape in Shape::VARIANTS.iter().copied() {
        for layout in LayoutKind::VARIANTS.iter().copied() {
            let params = GenerateParams {
                width: 1000.0,
                height: 800.0,
                sensing_range: 110.0,
                uavs: None,
                seed: 3,
                safety_distance: 3.0,
                speed: 10.0,
                shape,
                layout,
            };
            if cofre::plan::generate::empty(&params).is_err() {
                // Only diagonals on the L-shape: its centroid does not see
                // the reflex corner's neighbours.
                assert_eq!((shape, layout), (Shape::Concave, LayoutKind::Diagonals));
                continue;
            }
            let s = generated(shape, layout, 110.0, 3, 3);
            let plan = cofre::Planner::new(&s)
                .solver(Solver::Optimal)
                .timing(Timing::SameSpeed)
                .plan()
                .unwrap()
                .plan;
            let v = cofre::verify(&s, &plan, &[]);
            let what = format!("{} {layout}", shape.name());
            assert!(plan.summary.complete, "{what}");
            assert!(plan.summary.certified, "{what}: {}", v.report());
            assert_eq!(plan.summary.crossings, 0, "{what}");
            assert_eq!(
                plan.summary.regions.len(),
                if shape == Shape::Regions { 3 } else { 1 }
            );
            assert!(
                plan.summary
                    .regions
                    .iter()
                    .all(|r| r.certified && r.filled == r.positions)
            );
            // Verification re-derives everything. Separation in time is
            // another matter (delays cannot fix every conflict; altitude
            // layers can): every other check passes.
            let failed: Vec<_> = v
                .checks
                .iter()
                .filter(|c| c.status == cofre::plan::report::Status::Fail)
                .map(|c| c.name)
                .collect();
            assert!(
                failed
                    .iter()
                    .all(|&n| n == cofre::plan::report::CheckName::Separation),
                "{what}: {}",
                v.report()
            );
            let greedy = cofre::Planner::new(&s)
                .solver(Solver::Greedy)
                .timing(Timing::SameSpeed)
                .plan()
                .unwrap()
                .plan;
            if greedy.summary.complete {
                assert!(greedy.summary.certified, "{what}: greedy");
            }
        }
    }
}

/// Steiner layouts need fewer positions than the diagonals on rectangles:
/// 16.5% shorter on a 2:1 strip, and about 14% fewer positions (each edge
/// rounds its count up: five edges round more than two).
#[test]
fn steiner_needs_fewer_uavs_than_the_diagonals() {
    let count = |layout| {
        let params = GenerateParams {
            width: 2000.0,
            height: 1000.0,
            sensing_range: 50.0,
            uavs: None,
            seed: 1,
            safety_distance: 3.0,
            speed: 10.0,
            shape: Shape::Rectangle,
            layout,
        };
        cofre::plan::generate::positions_needed(&params).unwrap()
    };
    let (d, s) = (count(LayoutKind::Diagonals), count(LayoutKind::Steiner));
    let saving = 1.0 - s as f64 / d as f64;
    assert!((0.12..0.17).contains(&saving), "{d} → {s}");
}

/// Over several regions, `optimal` (the auction above 300 positions) is the
/// least total over the union of positions: the dense solver agrees, and
/// some UAVs fly from one region to another.
#[test]
fn the_optimum_over_several_regions_equals_the_dense_solver() {
    let s = generated(Shape::Regions, LayoutKind::Steiner, 5.0, 40, 5);
    let positions = s.positions();
    assert!(positions.len() > cofre::solvers::optimal::DENSE_LIMIT);
    let (starts, field) = (s.starts(), s.terrain());
    let instance = Instance {
        terrain: field,
        starts: &starts,
        positions: &positions,
    };
    let auction = cofre::solvers::line_auction::line_auction(&instance).unwrap();
    let targets: Vec<_> = positions.iter().map(|p| p.point).collect();
    let dense = cofre::solvers::lap::assign(&targets, &starts, f64::INFINITY).unwrap();
    assert!(
        (auction.solution.total - dense.total).abs() <= 1e-9 * dense.total,
        "{} vs {}",
        auction.solution.total,
        dense.total
    );
    // UAVs cross between regions: some start in one region's zone and
    // serve a position of another.
    let optimal = Solver::Optimal.solve(&instance).unwrap();
    let moved_across = optimal
        .fates
        .iter()
        .zip(&starts)
        .filter(|(f, p)| match f {
            cofre::solvers::Fate::Serves(q) => {
                let home = field
                    .sites
                    .iter()
                    .position(|site| site.region.contains(**p));
                home.is_some_and(|h| h != positions[*q].region())
            }
            _ => false,
        })
        .count();
    assert!(moved_across > 0);
}

/// `cofre layout` and `cofre positions` report regions, edges and lengths;
/// `--layout` replaces the scenario's, and `verify` must be told the same.
#[test]
fn layout_and_positions_commands() {
    let sb = Sandbox::new();
    let s = generated(Shape::Convex, LayoutKind::Diagonals, 150.0, 8, 2);
    sb.write("s.json", &s.to_json());
    let run = sb.cofre(&[
        "layout", "s.json", "--layout", "steiner", "--json", "--svg", "l.svg",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let v: Value = serde_json::from_str(&run.stdout).unwrap();
    let region = &v["regions"][0];
    assert_eq!(region["id"], "region");
    assert_eq!(region["layout"], "steiner");
    assert!(region["length"].as_f64().unwrap() > 0.0);
    assert!(region["edges"].as_array().unwrap().len() >= 5);
    assert!(sb.read("l.svg").contains("steiner"));
    let run = sb.cofre(&["positions", "s.json"]);
    let p: Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(p[0]["region"], "region");
    assert_eq!(p[0]["edge"], 1);
    // Plan with a layout the scenario does not name: verify needs it too.
    let more = generated(Shape::Convex, LayoutKind::Diagonals, 150.0, 10, 2);
    sb.write("m.json", &more.to_json());
    let run = sb.cofre(&["plan", "m.json", "--layout", "mst", "-o", "p.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let plan: Value = serde_json::from_str(&sb.read("p.json")).unwrap();
    assert_eq!(plan["region"]["layout"], "mst");
    assert_eq!(
        sb.cofre(&["verify", "m.json", "p.json", "--layout", "mst"])
            .code,
        0
    );
    let run = sb.cofre(&["verify", "m.json", "p.json"]);
    assert_eq!(run.code, 1);
    assert!(run.stdout.contains("FAIL scenario") && run.stdout.contains("FAIL positions"));
}

/// Several regions through the binary: plan, verify, certify each region,
/// intrude per region.
#[test]
fn several_regions_through_the_binary() {
    let sb = Sandbox::new();
    let s = generated(Shape::Regions, LayoutKind::Steiner, 60.0, 5, 9);
    sb.write("s.json", &s.to_json());
    let run = sb.cofre(&["plan", "s.json", "-o", "p.json", "--svg", "p.svg"]);
    let plan: Value = serde_json::from_str(&sb.read("p.json")).unwrap();
    // Exit 0 when safe in time; 1 (and said so) when delays could not
    // separate every pair.
    let safe = plan["summary"]["safe"] == true;
    assert_eq!(run.code, if safe { 0 } else { 1 }, "{}", run.stderr);
    assert_eq!(plan["summary"]["complete"], true);
    assert_eq!(plan["regions"].as_array().unwrap().len(), 3);
    assert_eq!(plan["summary"]["regions"].as_array().unwrap().len(), 3);
    let run = sb.cofre(&["verify", "s.json", "p.json"]);
    assert_eq!(run.code, if safe { 0 } else { 1 }, "{}", run.stdout);
    assert_eq!(
        run.stdout.matches("FAIL").count(),
        usize::from(!safe),
        "{}",
        run.stdout
    );
    let run = sb.cofre(&["certify", "s.json", "p.json", "--json"]);
    assert_eq!(run.code, 0, "{}", run.stdout);
    let c: Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(c["certified"], true);
    let ids: Vec<&str> = c["regions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["region"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["west", "east", "north"]);
    let run = sb.cofre(&["intrude", "s.json", "p.json", "--paths", "300"]);
    assert_eq!(run.code, 0, "{}", run.stdout);
    assert!(run.stdout.contains("region north"));
    // Remove the moves onto one region's positions: that region opens.
    let mut holed = plan.clone();
    let north: Vec<String> = plan["positions"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["region"] == "north")
        .map(|p| p["id"].as_str().unwrap().to_string())
        .collect();
    holed["moves"]
        .as_array_mut()
        .unwrap()
        .retain(|m| !north.contains(&m["position"].as_str().unwrap().to_string()));
    sb.write("holed.json", &holed.to_string());
    let run = sb.cofre(&["certify", "s.json", "holed.json"]);
    assert_eq!(run.code, 1);
    assert!(
        run.stdout.contains("north: NOT certified"),
        "{}",
        run.stdout
    );
    assert!(run.stdout.contains("west: certified"), "{}", run.stdout);
}

/// Polygon and region rules through the binary: one `error:` line naming
/// the file, the field and the value; nothing written.
#[test]
fn bad_regions_are_refused_by_name() {
    let sb = Sandbox::new();
    let uav = json!([{"id": "a", "x": 1, "y": 1}]);
    let cases = [
        (
            json!({"region": {"polygon": [[0, 0], [10, 10], [10, 0], [0, 10]]}, "sensing_range": 5, "uavs": uav}),
            vec!["`region`", "side 0", "not simple"],
        ),
        (
            json!({"region": {"polygon": [[0, 0], [10, 0], [20, 0], [0, 10]]}, "sensing_range": 5, "uavs": uav}),
            vec!["`region`", "corner 1"],
        ),
        (
            json!({"region": {"polygon": [[0, 0], [10, 0], [10, 0], [0, 10]]}, "sensing_range": 5, "uavs": uav}),
            vec!["corner 2 repeats corner 1"],
        ),
        (
            json!({"regions": [{"id": "a", "width": 10, "height": 10},
                               {"id": "b", "polygon": [[5, 5], [20, 5], [20, 20]]}],
                   "sensing_range": 5, "uavs": uav}),
            vec!["\"a\" and \"b\" overlap"],
        ),
        (
            json!({"region": {"polygon": [[0, 0], [10, 0], [10, 10], [5, 2], [0, 10]]},
                   "layout": "diagonals", "sensing_range": 5, "uavs": uav}),
            vec!["`layout`", "mst", "steiner"],
        ),
        (
            json!({"region": {"width": 10, "height": 10}, "layout": "spiral", "sensing_range": 5, "uavs": uav}),
            vec!["`layout`", "spiral"],
        ),
    ];
    for (scenario, needles) in cases {
        let path = sb.write("bad.json", &scenario.to_string());
        let run = sb.cofre(&["plan", path.to_str().unwrap(), "-o", "out.json"]);
        let mut all = needles.clone();
        all.push("bad.json");
        run.assert_bad_input(&all);
        assert!(!sb.path("out.json").exists());
    }
}

/// On the paper's rectangle, the faces-as-zones greedy gives exactly the
/// plans of the half-plane rule: the hand-worked instance of the greedy's
/// tests, through the binary, and the demo's greedy plan (compared in the
/// CLI tests) are unchanged.
#[test]
fn greedy_on_the_paper_rectangle_is_unchanged() {
    let sb = Sandbox::new();
    let scenario = r#"{"region": {"width": 100, "height": 100}, "sensing_range": 80,
      "uavs": [{"id": "a", "x": 60, "y": 90}, {"id": "b", "x": 95, "y": 40},
               {"id": "c", "x": 40, "y": 5}, {"id": "d", "x": 10, "y": 50},
               {"id": "e", "x": 1, "y": 1}, {"id": "f", "x": 100, "y": 60}]}"#;
    sb.write("s.json", scenario);
    let run = sb.cofre(&["plan", "s.json", "--solver", "greedy", "-o", "p.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let plan: Value = serde_json::from_str(&sb.read("p.json")).unwrap();
    let served: Vec<(String, String)> = plan["moves"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| {
            (
                m["uav"].as_str().unwrap().to_string(),
                m["position"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    let expect: Vec<(String, String)> = [("a", "p3"), ("b", "p1"), ("c", "p2"), ("f", "p4")]
        .iter()
        .map(|(u, p)| (u.to_string(), p.to_string()))
        .collect();
    assert_eq!(served, expect);
    assert_eq!(plan["unassigned"], json!(["d", "e"]));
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

/// Fields a GIS snapped together along a parallel share the parallel but,
/// with corners in different places, not their chords in the plane: the
/// band between the chords (247 m² over 2.3 km here) is touching, since
/// the regions only touch as drawn in longitude and latitude (refused
/// before). Regions that overlap as drawn are refused, however thin or
/// near the pole (a strip inside a field, crossing strips: a first version
/// compared the band's mean width with the sides' bow, and let them
/// through); in metres there is no allowance, a frame or not; and an
/// overlap too thin to measure says so (it read "about 0.000e0 m²").
#[test]
fn fields_snapped_together_along_a_parallel_touch() {
    let sb = Sandbox::new();
    let square = |lon0: f64, lat0: f64, lon1: f64, lat1: f64| {
        json!([[
            [lon0, lat0],
            [lon1, lat0],
            [lon1, lat1],
            [lon0, lat1],
            [lon0, lat0]
        ]])
    };
    let field = |south_of_b: f64| {
        let mut features = vec![
            json!({"type": "Feature", "properties": {"role": "region", "id": "a"},
                   "geometry": {"type": "Polygon", "coordinates": square(8.50, 47.38, 8.56, 47.40)}}),
            json!({"type": "Feature", "properties": {"role": "region", "id": "b"},
                   "geometry": {"type": "Polygon", "coordinates": square(8.53, south_of_b, 8.59, 47.42)}}),
        ];
        for i in 0..230 {
            let (lon, lat) = (
                8.501 + 0.0005 * (i % 100) as f64,
                47.381 + 0.0005 * (i / 100) as f64,
            );
            features.push(
                json!({"type": "Feature", "properties": {"role": "uav", "id": format!("u{i}")},
                "geometry": {"type": "Point", "coordinates": [lon, lat]}}),
            );
        }
        json!({"type": "FeatureCollection", "cofre": {"sensing_range": 90, "safety_distance": 3},
               "features": features})
        .to_string()
    };
    sb.write("snapped.geojson", &field(47.40));
    let run = sb.cofre(&["layout", "snapped.geojson"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    // 2.2 m south: a real overlap.
    sb.write("over.geojson", &field(47.39998));
    sb.cofre(&["layout", "over.geojson"]).assert_bad_input(&[
        "over.geojson",
        "\"a\" and \"b\" overlap",
        "as drawn in longitude and latitude too",
    ]);
    // A 50 km × 110 m strip inside a field near the pole, and two strips
    // crossing: the band test passed both.
    for (name, outer, inner, uav) in [
        (
            "pole.geojson",
            square(8.0, 85.0, 9.0, 85.3),
            square(8.2, 85.1, 8.8, 85.101),
            [8.05, 85.05],
        ),
        (
            "cross.geojson",
            square(8.50, 47.380, 8.56, 47.381),
            square(8.53, 47.37, 8.531, 47.39),
            [8.5005, 47.3805],
        ),
    ] {
        let text = json!({"type": "FeatureCollection", "cofre": {"sensing_range": 90},
            "features": [
                {"type": "Feature", "properties": {"role": "region", "id": "outer"},
                 "geometry": {"type": "Polygon", "coordinates": outer}},
                {"type": "Feature", "properties": {"role": "region", "id": "inner"},
                 "geometry": {"type": "Polygon", "coordinates": inner}},
                {"type": "Feature", "properties": {"role": "uav", "id": "u"},
                 "geometry": {"type": "Point", "coordinates": uav}}]})
        .to_string();
        sb.write(name, &text);
        sb.cofre(&["layout", name])
            .assert_bad_input(&[name, "\"outer\" and \"inner\" overlap"]);
    }
    let metres = |south_of_b: f64| {
        json!({"regions": [
            {"id": "a", "polygon": [[0, 0], [100, 0], [100, 100], [0, 100]]},
            {"id": "b", "polygon": [[0, south_of_b], [100, south_of_b], [100, 200], [0, 200]]}],
            "sensing_range": 10, "uavs": [{"id": "u", "x": 5, "y": 5}]})
        .to_string()
    };
    sb.write("thin.json", &metres(100.0 - 1e-13));
    sb.cofre(&["layout", "thin.json"])
        .assert_bad_input(&["thin.json", "an overlap too thin to measure"]);
    sb.write("band.json", &metres(99.9));
    sb.cofre(&["layout", "band.json"])
        .assert_bad_input(&["band.json", "about 10", "m² in common"]);
    // A frame in a metre scenario changes nothing: its sides are straight
    // in the plane.
    let mut framed: Value = serde_json::from_str(&metres(99.99)).unwrap();
    framed["frame"] = json!({"longitude": 8.5, "latitude": 85.0});
    sb.write("framed.json", &framed.to_string());
    sb.cofre(&["layout", "framed.json"])
        .assert_bad_input(&["framed.json", "overlap"]);
}

/// `--layout` replaces every region's layout before the scenario is
/// validated: an L-shaped field that names no layout, where the default
/// `diagonals` cannot be built, plans, verifies and shows its layout with
/// `--layout mst` (it was refused with "layout `diagonals` … leaves the
/// polygon", a layout the user never asked for).
#[test]
fn layout_flag_applies_before_validation() {
    let sb = Sandbox::new();
    let uavs: Vec<Value> = (0..40)
        .map(|i| json!({"id": format!("u{i}"), "x": 10.0 + 9.0 * (i % 20) as f64, "y": 10.0 + 9.0 * (i / 20) as f64}))
        .collect();
    let scenario = json!({
        "region": {"polygon": [[0, 0], [400, 0], [400, 150], [150, 150], [150, 400], [0, 400]]},
        "sensing_range": 60, "uavs": uavs});
    sb.write("l.json", &scenario.to_string());
    // Without the flag the default `diagonals` cannot be built: the
    // region gets `steiner`, and one line says so.
    let run = sb.cofre(&["layout", "l.json", "--json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let shown: Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(shown["regions"][0]["layout"], "steiner");
    assert_eq!(run.stderr.lines().count(), 1, "{}", run.stderr);
    assert!(run.stderr.contains("using `steiner`"), "{}", run.stderr);
    let run = sb.cofre(&["layout", "l.json", "--layout", "mst", "--json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let shown: Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(shown["regions"][0]["layout"], "mst");
    let run = sb.cofre(&["plan", "l.json", "--layout", "mst", "-o", "p.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let run = sb.cofre(&["verify", "l.json", "p.json", "--layout", "mst"]);
    assert_eq!(run.code, 0, "{}", run.stdout);
    let run = sb.cofre(&["positions", "l.json", "--layout", "steiner"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    // A layout flag that breaks a valid file says it was the flag.
    let square = json!({"region": {"width": 400, "height": 400}, "sensing_range": 60,
        "uavs": (0..22).map(|i| json!({"id": format!("u{i}"), "x": 10.0 + 9.0 * i as f64, "y": 5.0})).collect::<Vec<_>>()});
    sb.write("sq.json", &square.to_string());
    assert_eq!(sb.cofre(&["layout", "sq.json"]).code, 0);
    sb.cofre(&["plan", "sq.json", "--layout", "perimeter", "-o", "q.json"])
        .assert_bad_input(&["sq.json", "with --layout perimeter"]);
}
