//! Geographic scenarios in, flight files out: GeoJSON scenarios plan end
//! to end, and every export parses back (serde for JSON, the `zip` crate
//! for the archive, the `geojson` crate for GeoJSON) with every waypoint
//! checked against the plan — longitude and latitude taken forward
//! through `map_3d` (not through cofre's inverse) to within 1 mm, and
//! within 1e-7° of cofre's own conversion; times within 1 ms.

use crate::common::{FIELD, Sandbox, plan_in};
use cofre::geometry::Point;
use cofre::geometry::frame::GeoFrame;
use cofre::output::export::{ExportOptions, Format, export};
use cofre::plan::Plan;
use cofre::plan::scenario::Scenario;
use cofre::plan::scenario::geojson::scenario_from_geojson;
use cofre::{Planner, Solver, Timing};
use serde_json::{Value, json};
use std::collections::HashMap;
use std::io::Read;

/// The shipped field, planned.
fn field_plan() -> (Scenario, Plan) {
    let scenario = Scenario::new(scenario_from_geojson(FIELD).unwrap().scenario).unwrap();
    let plan = Planner::new(&scenario)
        .solver(Solver::Optimal)
        .timing(Timing::SameSpeed)
        .plan()
        .unwrap()
        .plan;
    (scenario, plan)
}

/// East and north of a geodetic place in `frame`, by `map_3d` directly
/// (at the frame's height).
fn forward(frame: &GeoFrame, lon: f64, lat: f64) -> Point {
    let (e, n, _) = map_3d::geodetic2enu(
        lat.to_radians(),
        lon.to_radians(),
        frame.height,
        frame.latitude.to_radians(),
        frame.longitude.to_radians(),
        frame.height,
        map_3d::Ellipsoid::WGS84,
    );
    Point::new(e, n)
}

/// Asserts that `[lon, lat]` is the plan point `p`.
fn assert_place(frame: &GeoFrame, lon: f64, lat: f64, p: Point, what: &str) {
    let back = forward(frame, lon, lat);
    assert!(back.distance(p) < 1e-3, "{what}: {back:?} vs {p:?}");
    let (elon, elat) = frame.to_geodetic(p);
    assert!(
        (elon - lon).abs() < 1e-7 && (elat - lat).abs() < 1e-7,
        "{what}: [{lon}, {lat}] vs [{elon}, {elat}]"
    );
}

fn moves_by_uav(plan: &Plan) -> HashMap<&str, &cofre::plan::Move> {
    plan.moves.iter().map(|m| (m.uav.as_str(), m)).collect()
}

#[test]
fn the_shipped_field_plans_verifies_and_certifies() {
    let (scenario, plan) = field_plan();
    let frame = scenario.frame().expect("a GeoJSON scenario has a frame");
    assert_eq!(plan.frame, Some(frame));
    assert_eq!(plan.altitude, Some(40.0));
    assert!(plan.verified(), "{:?}", plan.verification);
    assert!(plan.summary.safe && plan.summary.certified && plan.summary.complete);
    // The origin is the field's centroid: the field polygon's corners
    // are spread around it, a few km away at most.
    let region = plan.region.as_ref().unwrap().polygon.as_ref().unwrap();
    let (mut sx, mut sy) = (0.0, 0.0);
    for c in region {
        assert!(c[0].hypot(c[1]) < 3000.0, "{c:?}");
        sx += c[0];
        sy += c[1];
    }
    assert!((sx / region.len() as f64).abs() < 500.0 && (sy / region.len() as f64).abs() < 500.0);
    // The UAVs' metres are the features' longitude and latitude, forward.
    let doc: serde_json::Value = serde_json::from_str(FIELD).unwrap();
    let features = doc["features"].as_array().unwrap();
    let uav_features: Vec<_> = features
        .iter()
        .filter(|f| f["properties"]["role"] == "uav")
        .collect();
    assert_eq!(uav_features.len(), scenario.uavs().len());
    for (f, u) in uav_features.iter().zip(scenario.uavs()) {
        let c = &f["geometry"]["coordinates"];
        let p = forward(&frame, c[0].as_f64().unwrap(), c[1].as_f64().unwrap());
        assert!(p.distance(u.start()) < 1e-6, "{}", u.id);
    }
}

#[test]
fn a_scenario_round_trips_through_geojson() {
    use cofre::plan::generate::{GenerateParams, Shape};
    // A rectangle comes back a polygon whose corners are right angles only
    // to rounding, so its layout is the general polygon's: the totals are
    // compared on the shapes that are not rectangles to begin with (the
    // three regions of `Regions` are rectangles).
    for shape in [
        Shape::Rectangle,
        Shape::Convex,
        Shape::Concave,
        Shape::Regions,
    ] {
        let mut s = cofre::plan::generate::generate_file(&GenerateParams {
            width: 3000.0,
            height: 2000.0,
            sensing_range: 150.0,
            seed: 5,
            safety_distance: 3.0,
            speed: 10.0,
            shape,
            layout: if shape == Shape::Concave {
                cofre::barrier::layout::LayoutKind::Steiner
            } else {
                cofre::barrier::layout::LayoutKind::Diagonals
            },
            ..GenerateParams::default()
        })
        .unwrap();
        s.translate(Point::new(-1500.0, -1000.0));
        s.frame = Some(GeoFrame::new(-73.6, 45.5, 30.0).unwrap());
        let text = cofre::plan::scenario::geojson::scenario_to_geojson(&s).unwrap();
        text.parse::<geojson::GeoJson>().expect("valid GeoJSON");
        let back = scenario_from_geojson(&text).unwrap().scenario;
        assert_eq!(back.frame, s.frame);
        assert_eq!(back.uavs.len(), s.uavs.len());
        for (a, b) in s.uavs.iter().zip(&back.uavs) {
            assert_eq!(a.id, b.id);
            assert!(a.start().distance(b.start()) < 1e-3, "{shape:?} {}", a.id);
        }
        assert_eq!(
            back.regions.as_ref().map(Vec::len),
            s.regions.as_ref().map(Vec::len)
        );
        if matches!(shape, Shape::Rectangle | Shape::Regions) {
            continue;
        }
        // Planning both gives the same totals (to the round trip).
        let (s, back) = (Scenario::new(s).unwrap(), Scenario::new(back).unwrap());
        let p1 = Planner::new(&s)
            .solver(Solver::Optimal)
            .timing(Timing::SameSpeed)
            .plan()
            .unwrap()
            .plan;
        let p2 = Planner::new(&back)
            .solver(Solver::Optimal)
            .timing(Timing::SameSpeed)
            .plan()
            .unwrap()
            .plan;
        let (t1, t2) = (p1.summary.total_distance, p2.summary.total_distance);
        assert!(
            (t1 - t2).abs() <= 1e-6 * t1 + 0.05,
            "{shape:?}: {t1} vs {t2}"
        );
    }
}

#[test]
fn geojson_export_parses_and_matches_the_plan() {
    let (scenario, plan) = field_plan();
    let frame = scenario.frame().unwrap();
    let files = export(&plan, Format::Geojson, &ExportOptions::of(&plan)).unwrap();
    let text = std::str::from_utf8(&files[0].bytes).unwrap();
    let collection: geojson::FeatureCollection = text.parse().expect("the geojson crate reads it");
    let by_uav = moves_by_uav(&plan);
    let mut kinds: HashMap<String, usize> = HashMap::new();
    for f in &collection.features {
        let kind = f.property("kind").unwrap().as_str().unwrap().to_string();
        *kinds.entry(kind.clone()).or_default() += 1;
        if kind == "move" {
            let uav = f.property("uav").unwrap().as_str().unwrap();
            let m = by_uav[uav];
            let Some(geojson::GeometryValue::LineString { coordinates }) =
                f.geometry.as_ref().map(|g| &g.value)
            else {
                panic!("a move is a LineString");
            };
            for (c, p) in coordinates.iter().zip([m.from, m.to]) {
                assert_place(&frame, c[0], c[1], p, uav);
            }
            for (key, value) in [
                ("depart", m.depart),
                ("arrive", m.arrive),
                ("distance", m.distance),
            ] {
                let got = f.property(key).unwrap().as_f64().unwrap();
                assert!((got - value).abs() < 1e-3, "{uav} {key}");
            }
        }
    }
    assert_eq!(kinds["move"], plan.moves.len());
    assert_eq!(kinds["position"], plan.positions.len());
    assert_eq!(kinds["region"], 1);
    assert!(kinds["layout-edge"] >= 1);
}

/// The items of a QGroundControl `.plan`, read as plain JSON.
fn qgc_items(text: &str) -> Vec<serde_json::Value> {
    let v: serde_json::Value = serde_json::from_str(text).unwrap();
    assert_eq!(v["fileType"], "Plan");
    assert!(v["version"].is_u64() && v["version"] == 1, "an integer 1");
    assert!(v["groundStation"].is_string());
    assert!(v["mission"]["version"].is_u64() && v["mission"]["version"] == 2);
    assert!(v["mission"]["firmwareType"].is_u64());
    assert_eq!(
        v["mission"]["plannedHomePosition"]
            .as_array()
            .unwrap()
            .len(),
        3
    );
    assert_eq!(v["geoFence"]["version"], 2);
    assert!(v["geoFence"]["circles"].is_array());
    assert_eq!(v["rallyPoints"]["version"], 2);
    assert!(v["rallyPoints"]["points"].is_array());
    let fence = &v["geoFence"]["polygons"][0];
    assert_eq!(
        (fence["version"].as_u64(), fence["inclusion"].as_bool()),
        (Some(1), Some(true))
    );
    v["mission"]["items"].as_array().unwrap().clone()
}

/// Every waypoint and the home of every QGroundControl mission lies
/// strictly inside its inclusion fence as written (sides straight in
/// longitude and latitude, as the autopilot tests them), with the default
/// margin and with `--fence-margin 0`, where the start and the position
/// are corners of the hull: rounding and the sides' bow put 9 of the 92
/// missions' waypoints outside before.
#[test]
fn every_waypoint_lies_inside_its_fence_even_without_a_margin() {
    let (_, plan) = field_plan();
    for margin in [0.0, 10.0] {
        let options = ExportOptions {
            fence_margin: margin,
            ..ExportOptions::of(&plan)
        };
        let files = export(&plan, Format::Qgc, &options).unwrap();
        for f in files.iter().filter(|f| f.name.ends_with(".plan")) {
            let v: Value = serde_json::from_slice(&f.bytes).unwrap();
            let ring: Vec<[f64; 2]> = v["geoFence"]["polygons"][0]["polygon"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| [p[1].as_f64().unwrap(), p[0].as_f64().unwrap()])
                .collect();
            let mut places: Vec<[f64; 2]> = v["mission"]["items"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|i| [16, 21, 22].contains(&i["command"].as_u64().unwrap()))
                .map(|i| {
                    [
                        i["params"][5].as_f64().unwrap(),
                        i["params"][4].as_f64().unwrap(),
                    ]
                })
                .collect();
            let home = &v["mission"]["plannedHomePosition"];
            places.push([home[1].as_f64().unwrap(), home[0].as_f64().unwrap()]);
            // Strictly inside a convex ring: on the inner side of every
            // side, by robust orientation.
            let ccw = cofre::geometry::polygon::signed_area(
                &ring
                    .iter()
                    .map(|p| Point::new(p[0], p[1]))
                    .collect::<Vec<_>>(),
            ) > 0.0;
            for p in &places {
                for k in 0..ring.len() {
                    let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                    let o = robust::orient2d(
                        robust::Coord { x: a[0], y: a[1] },
                        robust::Coord { x: b[0], y: b[1] },
                        robust::Coord { x: p[0], y: p[1] },
                    );
                    assert!(
                        if ccw { o > 0.0 } else { o < 0.0 },
                        "margin {margin}: {} has {p:?} outside or on side {k} of its fence",
                        f.name
                    );
                }
            }
        }
    }
}

#[test]
fn qgc_and_wpl_missions_fly_every_move() {
    let (scenario, mut plan) = field_plan();
    let frame = scenario.frame().unwrap();
    // Delay one UAV so that the hold at the start is exercised.
    plan.moves[3].depart = 12.5;
    plan.moves[3].arrive += 12.5;
    plan.moves[3].delay = 12.5;
    let options = ExportOptions {
        hold: 30.0,
        ..ExportOptions::of(&plan)
    };
    let qgc = export(&plan, Format::Qgc, &options).unwrap();
    let wpl = export(&plan, Format::Wpl, &options).unwrap();
    assert_eq!(qgc.len(), plan.moves.len() + 1, "one per UAV and an index");
    let index: serde_json::Value = serde_json::from_slice(&qgc.last().unwrap().bytes).unwrap();
    assert_eq!(index["files"].as_array().unwrap().len(), plan.moves.len());
    for (i, m) in plan.moves.iter().enumerate() {
        assert_eq!(index["uavs"][i]["uav"], m.uav.as_str());
        assert_eq!(index["uavs"][i]["file"], qgc[i].name.as_str());
        assert_eq!(qgc[i].name, format!("{}.plan", m.uav));
        assert_eq!(wpl[i].name, format!("{}.waypoints", m.uav));
        // QGroundControl: takeoff over the start, speed, (hold), waypoint.
        let items = qgc_items(std::str::from_utf8(&qgc[i].bytes).unwrap());
        let commands: Vec<u64> = items
            .iter()
            .map(|x| x["command"].as_u64().unwrap())
            .collect();
        let want: &[u64] = if m.depart > 0.0 {
            &[22, 178, 19, 16]
        } else {
            &[22, 178, 16]
        };
        assert_eq!(commands, want, "{}", m.uav);
        for item in &items {
            let p = item["params"].as_array().unwrap();
            assert_eq!(p.len(), 7);
            let (lat, lon, alt) = (
                p[4].as_f64().unwrap(),
                p[5].as_f64().unwrap(),
                p[6].as_f64().unwrap(),
            );
            match item["command"].as_u64().unwrap() {
                22 | 19 => {
                    assert_place(&frame, lon, lat, m.from, &m.uav);
                    assert_eq!((item["frame"].as_u64(), alt), (Some(3), 40.0));
                    assert_eq!(item["Altitude"], 40.0);
                    assert_eq!(item["AltitudeMode"], 1);
                    assert!(item["AMSLAltAboveTerrain"].is_null());
                }
                16 => {
                    assert_place(&frame, lon, lat, m.to, &m.uav);
                    assert_eq!(p[0].as_f64(), Some(30.0), "hold time");
                    assert!(p[3].is_null(), "yaw left to the vehicle");
                }
                178 => assert_eq!(
                    (p[0].as_f64(), p[1].as_f64()),
                    (Some(1.0), Some(plan.speed))
                ),
                c => panic!("unexpected command {c}"),
            }
            if item["command"] == 19 {
                assert!(
                    (p[0].as_f64().unwrap() - m.depart).abs() < 1e-3,
                    "delay as loiter time"
                );
            }
        }
        // QGC WPL 110: the same items after a home row, TAB-separated.
        let text = std::str::from_utf8(&wpl[i].bytes).unwrap();
        assert!(!text.contains('\r') && text.ends_with('\n') && !text.ends_with("\n\n"));
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("QGC WPL 110"));
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split('\t').collect()).collect();
        assert_eq!(rows.len(), items.len() + 1);
        for (k, row) in rows.iter().enumerate() {
            assert_eq!(row.len(), 12, "{row:?}");
            assert_eq!(row[0], k.to_string());
            assert_eq!(row[1], if k == 0 { "1" } else { "0" });
            if k == 0 {
                continue;
            }
            let item = &items[k - 1];
            assert_eq!(row[3], item["command"].to_string());
            if item["frame"] == 3 {
                let (lat, lon): (f64, f64) = (row[8].parse().unwrap(), row[9].parse().unwrap());
                let p = if item["command"] == 16 { m.to } else { m.from };
                assert_place(&frame, lon, lat, p, &m.uav);
            }
        }
    }
}

#[test]
fn skybrush_zip_samples_every_trajectory() {
    let (_, plan) = field_plan();
    let options = ExportOptions::of(&plan);
    let files = export(&plan, Format::Skybrush, &options).unwrap();
    assert_eq!(
        (files.len(), files[0].name.as_str(), files[1].name.as_str()),
        (2, "skybrush.zip", "index.json")
    );
    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(files[0].bytes.clone())).unwrap();
    assert_eq!(archive.len(), plan.moves.len());
    let end = plan.summary.makespan;
    let by_uav = moves_by_uav(&plan);
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).unwrap();
        let name = entry.name().unwrap().to_string();
        let uav = name.strip_suffix(".csv").unwrap().to_string();
        let m = by_uav[uav.as_str()];
        let mut text = String::new();
        entry.read_to_string(&mut text).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("Time_msec,x,y,z"));
        let rows: Vec<[f64; 4]> = lines
            .map(|l| {
                let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
                [v[0], v[1], v[2], v[3]]
            })
            .collect();
        assert_eq!(rows[0][0], 0.0, "{uav}: starts at 0");
        assert!(
            (rows.last().unwrap()[0] - end * 1000.0).abs() < 1.0,
            "{uav}: ends at the makespan"
        );
        let t = m.trajectory();
        for r in &rows {
            let p = t.at(r[0] / 1000.0);
            assert!(
                p.distance(Point::new(r[1], r[2])) < 1e-3,
                "{uav} at {} ms",
                r[0]
            );
            assert_eq!(r[3], 40.0);
        }
        // Every breakpoint is a row, and no gap while flying exceeds 1/rate.
        for b in [m.depart, m.arrive] {
            assert!(
                rows.iter().any(|r| (r[0] - b * 1000.0).abs() < 1.0),
                "{uav}: breakpoint {b}"
            );
        }
        for w in rows.windows(2) {
            let (a, b) = (w[0][0] / 1000.0, w[1][0] / 1000.0);
            assert!(b > a);
            if a >= m.depart && b <= m.arrive {
                assert!(b - a <= 1.0 / options.rate + 1e-6, "{uav}: gap {a}–{b}");
            }
        }
    }
}

#[test]
fn export_through_the_binary() {
    let sb = Sandbox::new();
    let field = sb.write("field.geojson", FIELD);
    let run = sb.cofre(&["plan", "field.geojson", "-o", "plan.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    for format in ["geojson", "qgc", "skybrush", "wpl"] {
        let out = format!("out-{format}");
        let run = sb.cofre(&[
            "export",
            "field.geojson",
            "plan.json",
            "--format",
            format,
            "--out",
            &out,
        ]);
        assert_eq!(run.code, 0, "{format}: {}", run.stderr);
        assert!(std::fs::read_dir(sb.path(&out)).unwrap().count() >= 1);
        // Again into the same folder: replaced as a whole.
        let run = sb.cofre(&["export", "plan.json", "--format", format, "--out", &out]);
        assert_eq!(run.code, 0, "{format}: {}", run.stderr);
        assert!(run.stderr.contains("not verified"), "{}", run.stderr);
    }
    let run = sb.cofre(&[
        "export",
        "plan.json",
        "--format",
        "skybrush",
        "-o",
        "show.zip",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(sb.path("show.zip").is_file());
    // Refusals: per-UAV formats need a folder; a folder with other files
    // is not replaced; a forged plan is not exported against its scenario.
    sb.cofre(&["export", "plan.json", "--format", "qgc", "-o", "x.plan"])
        .assert_bad_input(&["-o", "qgc", "--out"]);
    std::fs::create_dir(sb.path("mine")).unwrap();
    sb.write("mine/notes.txt", "");
    sb.cofre(&["export", "plan.json", "--format", "qgc", "--out", "mine"])
        .assert_bad_input(&["mine", "notes.txt"]);
    assert!(sb.path("mine/notes.txt").exists());
    let mut forged: serde_json::Value = serde_json::from_str(&sb.read("plan.json")).unwrap();
    forged["moves"][0]["to"][0] =
        serde_json::json!(forged["moves"][0]["to"][0].as_f64().unwrap() + 50.0);
    sb.write("forged.json", &forged.to_string());
    let run = sb.cofre(&[
        "export",
        "field.geojson",
        "forged.json",
        "--format",
        "qgc",
        "--out",
        "forged",
    ]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(
        run.stderr.contains("does not verify") && run.stderr.contains("targets"),
        "{}",
        run.stderr
    );
    assert!(!sb.path("forged").exists(), "nothing written");
    // A metre plan needs --origin for missions, and a positive altitude.
    let run = sb.cofre(&[
        "generate", "--width", "500", "--height", "500", "--range", "80", "-o", "m.json",
    ]);
    assert_eq!(run.code, 0);
    assert_eq!(sb.cofre(&["plan", "m.json", "-o", "mp.json"]).code, 0);
    sb.cofre(&["export", "mp.json", "--format", "wpl", "--out", "w"])
        .assert_bad_input(&["mp.json", "--origin"]);
    sb.cofre(&[
        "export",
        "mp.json",
        "--format",
        "wpl",
        "--out",
        "w",
        "--origin",
        "2.35,48.85",
    ])
    .assert_bad_input(&["altitude"]);
    let run = sb.cofre(&[
        "export",
        "mp.json",
        "--format",
        "wpl",
        "--out",
        "w",
        "--origin",
        "2.35,48.85",
        "--altitude",
        "25",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    drop(field);
}

#[test]
fn bad_geojson_is_refused_naming_the_feature() {
    let sb = Sandbox::new();
    let region = r#"{"type": "Feature", "properties": {"role": "region", "id": "f"}, "geometry": {"type": "Polygon", "coordinates": [[[10.0, 50.0], [10.01, 50.0], [10.01, 50.01], [10.0, 50.01], [10.0, 50.0]]]}}"#;
    let uav = |id: &str, lon: f64, lat: f64| {
        format!(
            r#"{{"type": "Feature", "properties": {{"role": "uav", "id": "{id}"}}, "geometry": {{"type": "Point", "coordinates": [{lon}, {lat}]}}}}"#
        )
    };
    let doc = |features: &[String]| {
        format!(
            r#"{{"type": "FeatureCollection", "cofre": {{"sensing_range": 100}}, "features": [{}]}}"#,
            features.join(",")
        )
    };
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            doc(&[region.into(), r#"{"type": "Feature", "properties": {"id": "x"}, "geometry": {"type": "Point", "coordinates": [10, 50]}}"#.into()]),
            vec!["features[1]", "role"],
        ),
        (doc(&[region.into(), uav("u1", 190.0, 50.0)]), vec!["features[1]", "u1", "longitude 190"]),
        (doc(&[region.into(), uav("u1", 10.0, -91.0)]), vec!["features[1]", "latitude -91"]),
        (
            doc(&[r#"{"type": "Feature", "properties": {"role": "region"}, "geometry": {"type": "MultiPolygon", "coordinates": []}}"#.into()]),
            vec!["features[0]", "MultiPolygon with no parts"],
        ),
        (
            doc(&[r#"{"type": "Feature", "properties": {"role": "region"}, "geometry": {"type": "Polygon", "coordinates": [[[10.0, 50.0], [10.1, 50.0], [10.1, 50.1], [10.0, 50.0]], [[10.01, 50.01], [10.02, 50.01], [10.02, 50.02], [10.01, 50.01]]]}}"#.into()]),
            vec!["features[0]", "holes"],
        ),
        (doc(&[region.into(), uav("far", 11.0, 50.0)]), vec!["features[1]", "far", "50000 m"]),
        (
            doc(&[r#"{"type": "Feature", "properties": {"role": "region"}, "geometry": {"type": "Polygon", "coordinates": [[[10.0, 50.0], [11.0, 50.0], [11.0, 51.0], [10.0, 50.0]]]}}"#.into()]),
            vec!["features[0]", "from the frame's origin"],
        ),
        (doc(&[region.into(), uav("u1", 10.02, 50.005)]), vec!["uavs[0]", "outside", "features[1] (uav \"u1\")"]),
        (
            r#"{"type": "FeatureCollection", "features": []}"#.into(),
            vec!["member `cofre`"],
        ),
        (
            r#"{"type": "FeatureCollection", "cofre": {"sensing_range": 100, "uavs": []}, "features": []}"#.into(),
            vec!["`uavs`", "features"],
        ),
        (
            format!(r#"{{"type": "FeatureCollection", "cofre": {{"sensing_range": "far"}}, "features": [{region}, {}]}}"#, uav("u1", 10.005, 50.005)),
            vec!["cofre", "sensing_range"],
        ),
    ];
    for (i, (text, needles)) in cases.iter().enumerate() {
        let name = format!("bad{i}.geojson");
        sb.write(&name, text);
        let mut all = needles.clone();
        all.push(&name);
        sb.cofre(&["plan", &name, "-o", "never.json"])
            .assert_bad_input(&all);
        assert!(!sb.path("never.json").exists());
    }
    // Either orientation and an unclosed ring are accepted.
    let cw = r#"{"type": "Feature", "properties": {"role": "region"}, "geometry": {"type": "Polygon", "coordinates": [[[10.0, 50.0], [10.0, 50.01], [10.01, 50.01], [10.01, 50.0]]]}}"#;
    let ok = doc(&[
        cw.into(),
        uav("u1", 10.005, 50.005),
        uav("u2", 10.002, 50.002),
        uav("u3", 10.008, 50.008),
        uav("u4", 10.002, 50.008),
        uav("u5", 10.008, 50.002),
    ]);
    sb.write(
        "ok.geojson",
        &ok.replace("\"sensing_range\": 100", "\"sensing_range\": 700"),
    );
    let run = sb.cofre(&["positions", "ok.geojson"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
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
    let plan = plan_in(&sb, "t.geojson", &["--solver", "capt"]);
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
fn export_takes_the_layout_the_plan_was_made_with() {
    let sb = Sandbox::new();
    let run = sb.cofre(&[
        "generate", "--width", "800", "--height", "600", "--range", "90", "--seed", "3", "-o",
        "g.json",
    ]);
    assert_eq!(run.code, 0);
    plan_in(&sb, "g.json", &["--layout", "steiner"]);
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

/// A field that ends 50 m short of the antimeridian: its QGroundControl
/// fence, 100 m out, would cross it and is refused; WPL files carry no
/// fence, only waypoints, each a plain place, and are written (they were
/// refused with the QGroundControl-fence message).
#[test]
fn wpl_files_have_no_fence_to_refuse() {
    let sb = Sandbox::new();
    let mut features = vec![json!({"type": "Feature", "properties": {"role": "region"},
        "geometry": {"type": "Polygon", "coordinates": [[[179.98, -16.5], [179.9995, -16.5], [179.9995, -16.49], [179.98, -16.49], [179.98, -16.5]]]}})];
    for i in 0..8 {
        for j in 0..4 {
            features.push(
                json!({"type": "Feature", "properties": {"role": "uav", "id": format!("u{i}-{j}")},
                "geometry": {"type": "Point", "coordinates": [179.981 + i as f64 * 0.0025, -16.4985 + j as f64 * 0.0025]}}),
            );
        }
    }
    sb.write(
        "near.geojson",
        &json!({"type": "FeatureCollection", "cofre": {"sensing_range": 300, "altitude": 30}, "features": features})
            .to_string(),
    );
    let run = sb.cofre(&["plan", "near.geojson", "-o", "plan.json"]);
    assert!(run.code <= 1, "{}", run.stderr);
    let fence = ["--fence-margin", "100"];
    sb.cofre(
        &[
            &["export", "plan.json", "--format", "qgc", "--out", "q"][..],
            &fence[..],
        ]
        .concat(),
    )
    .assert_bad_input(&["geofence"]);
    let run = sb.cofre(
        &[
            &["export", "plan.json", "--format", "wpl", "--out", "w"][..],
            &fence[..],
        ]
        .concat(),
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    let one = std::fs::read_dir(sb.path("w"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|x| x == "waypoints"))
        .unwrap();
    let text = std::fs::read_to_string(one).unwrap();
    let mut places = 0;
    for line in text.lines().skip(1) {
        let cells: Vec<&str> = line.split('\t').collect();
        // Home (index 0) and the navigation commands carry places.
        if cells[0] == "0" || ["16", "21", "22"].contains(&cells[3]) {
            let lon: f64 = cells[9].parse().unwrap();
            assert!((179.97..180.0).contains(&lon), "{line}");
            places += 1;
        }
    }
    assert!(places >= 3, "{text}");
}

/// The GeoJSON writer writes every parameter the reader reads: a scenario
/// with a layout, an altitude, transit-layer spacing, a climb speed and a
/// sensor cone reads back with the same parameters (the writer used to
/// drop `layer_spacing`, `vertical_speed` and `sensor`).
#[test]
fn geojson_round_trips_every_parameter() {
    use cofre::plan::scenario::ScenarioFile;
    use cofre::plan::scenario::geojson::scenario_to_geojson;
    let mut s = ScenarioFile::from_json(
        r#"{"region": {"width": 600, "height": 400}, "layout": "steiner",
            "safety_distance": 2.5, "speed": 7.5, "layer_spacing": 4.0, "vertical_speed": 1.5,
            "sensor": {"half_angle_deg": 35, "max_range": 150}, "altitude": 90,
            "uavs": [{"id": "u1", "x": 10, "y": 20, "speed": 9, "sensing_range": 70, "altitude": 3}]}"#,
    )
    .unwrap();
    s.frame = Some(GeoFrame::new(8.5, 47.3, 400.0).unwrap());
    let back = scenario_from_geojson(&scenario_to_geojson(&s).unwrap())
        .unwrap()
        .scenario;
    assert_eq!(back.layout, s.layout);
    assert_eq!(back.safety_distance, s.safety_distance);
    assert_eq!(back.speed, s.speed);
    assert_eq!(back.layer_spacing, s.layer_spacing);
    assert_eq!(back.vertical_speed, s.vertical_speed);
    assert_eq!(back.sensor, s.sensor);
    assert_eq!(back.altitude, s.altitude);
    assert_eq!(back.sensing_range, s.sensing_range);
    assert_eq!(back.frame, s.frame);
    let (a, b) = (&s.uavs[0], &back.uavs[0]);
    assert_eq!(
        (a.speed, a.sensing_range, a.altitude),
        (b.speed, b.sensing_range, b.altitude)
    );
}

/// A region without an id is named by its place (`r1`); when another
/// region takes that name explicitly, the blame is the unnamed one's (it
/// fell on the feature that wrote its id). Two UAVs stacked over one spot
/// at different altitudes are refused saying so: they were "0 m apart".
#[test]
fn place_names_and_stacked_uavs_are_explained() {
    let sb = Sandbox::new();
    let square = |lon0: f64| {
        json!([[
            [lon0, 47.38],
            [lon0 + 0.01, 47.38],
            [lon0 + 0.01, 47.39],
            [lon0, 47.39],
            [lon0, 47.38]
        ]])
    };
    let scenario = |first_id: Option<&str>, second_altitude: f64| {
        let mut first = json!({"type": "Feature", "properties": {"role": "region"},
            "geometry": {"type": "Polygon", "coordinates": square(8.50)}});
        if let Some(id) = first_id {
            first["properties"]["id"] = json!(id);
        }
        json!({"type": "FeatureCollection", "cofre": {"sensing_range": 200},
            "features": [first,
                {"type": "Feature", "properties": {"role": "region", "id": "r1"},
                 "geometry": {"type": "Polygon", "coordinates": square(8.52)}},
                {"type": "Feature", "properties": {"role": "uav", "id": "low", "altitude": 0},
                 "geometry": {"type": "Point", "coordinates": [8.505, 47.385]}},
                {"type": "Feature", "properties": {"role": "uav", "id": "high", "altitude": second_altitude},
                 "geometry": {"type": "Point", "coordinates": [8.505, 47.385]}}]})
        .to_string()
    };
    sb.write("named.geojson", &scenario(None, 100.0));
    sb.cofre(&["layout", "named.geojson"]).assert_bad_input(&[
        "features[0] (region)",
        "named \"r1\" by its place",
        "features[1] (region \"r1\")",
    ]);
    sb.write("stacked.geojson", &scenario(Some("west"), 100.0));
    sb.cofre(&["plan", "stacked.geojson"]).assert_bad_input(&[
        "\"low\" and \"high\" start 0 m apart in the plane",
        "100 m apart in altitude",
    ]);
    // `layout` sizes a fleet, whatever its faults: it runs.
    assert_eq!(sb.cofre(&["layout", "stacked.geojson"]).code, 0);
}

/// A key given twice in the GeoJSON `cofre` member or in a feature's
/// properties is refused, naming the object (the last value was taken
/// without a word, where a JSON scenario refuses a repeated field); ids
/// with invisible format characters are refused (`u2` and `u\u{200b}2`
/// were two UAVs that print alike).
#[test]
fn repeated_keys_and_look_alike_ids_are_refused() {
    let sb = Sandbox::new();
    let field: Value = serde_json::from_str(FIELD).unwrap();
    let text = serde_json::to_string(&field).unwrap();
    let twice = text.replacen(
        "\"sensing_range\":90",
        "\"sensing_range\":90,\"sensing_range\":30",
        1,
    );
    assert_ne!(twice, text);
    sb.write("twice.geojson", &twice);
    sb.cofre(&["layout", "twice.geojson"]).assert_bad_input(&[
        "twice.geojson",
        "`cofre`",
        "key `sensing_range` is given twice",
    ]);
    let twice = text.replacen("\"id\":\"u7\"", "\"id\":\"u7\",\"id\":\"u7b\"", 1);
    assert_ne!(twice, text);
    sb.write("twice.geojson", &twice);
    sb.cofre(&["layout", "twice.geojson"]).assert_bad_input(&[
        "features[",
        "].properties",
        "key `id` is given twice",
    ]);
    for (i, sneaky) in ["u\u{200b}2", "u\u{202e}2", "\u{feff}u2", "u\u{2066}2"]
        .iter()
        .enumerate()
    {
        let mut f = field.clone();
        f["features"][3]["properties"]["id"] = json!(sneaky);
        let name = format!("sneaky{i}.geojson");
        sb.write(&name, &f.to_string());
        sb.cofre(&["layout", &name])
            .assert_bad_input(&[&name, "invisible format character"]);
    }
    let mut f = field.clone();
    f["features"][0]["properties"]["id"] = json!("fi\u{200d}eld");
    sb.write("region.geojson", &f.to_string());
    sb.cofre(&["layout", "region.geojson"])
        .assert_bad_input(&["invisible format character"]);
    // The area's id too (found by a review), and a long repeated key is
    // quoted by its first 60 characters.
    let mut f = field.clone();
    f["features"][1]["properties"]["id"] = json!("yard\u{200b}");
    sb.write("area.geojson", &f.to_string());
    sb.cofre(&["layout", "area.geojson"])
        .assert_bad_input(&["area.geojson", "invisible format character"]);
    let long = "k".repeat(5000);
    let twice = text.replacen(
        "\"sensing_range\":90",
        &format!("\"sensing_range\":90,\"{long}\":1,\"{long}\":2"),
        1,
    );
    sb.write("long.geojson", &twice);
    let run = sb.cofre(&["layout", "long.geojson"]);
    run.assert_bad_input(&["is given twice"]);
    assert!(run.stderr.len() < 300, "{}", run.stderr.len());
}
