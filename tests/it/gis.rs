//! Fields as GIS tools write them (issue 26): QGIS and ogr2ogr write
//! regions as MultiPolygons and, with `-nlt PROMOTE_TO_MULTI`, points as
//! one-point MultiPoints. Each form plans exactly as the plain GeoJSON.

use crate::common::{FIELD, Sandbox, read_json};
use serde_json::{Value, json};

/// The shipped field with `edit` applied to its features.
fn field_with(edit: impl FnOnce(&mut Vec<Value>)) -> String {
    let mut v: Value = serde_json::from_str(FIELD).unwrap();
    edit(v["features"].as_array_mut().unwrap());
    v.to_string()
}

/// The features of the given role.
fn of_role<'a>(features: &'a mut [Value], role: &str) -> impl Iterator<Item = &'a mut Value> {
    features
        .iter_mut()
        .filter(move |f| f["properties"]["role"] == role)
}

/// `positions`' output of a scenario text.
fn positions(sb: &Sandbox, name: &str, text: &str) -> Value {
    sb.write(name, text);
    let run = sb.cofre(&["positions", name]);
    assert_eq!(run.code, 0, "{name}: {}", run.stderr);
    serde_json::from_str(&run.stdout).unwrap()
}

/// A Polygon geometry as a one-part MultiPolygon.
fn promote(f: &mut Value) {
    let rings = f["geometry"]["coordinates"].clone();
    f["geometry"] = json!({"type": "MultiPolygon", "coordinates": [rings]});
}

#[test]
fn promoted_geometries_plan_as_the_plain_ones() {
    let sb = Sandbox::new();
    let promoted = field_with(|fs| {
        for f in fs.iter_mut() {
            if f["geometry"]["type"] == "Polygon" {
                promote(f);
            } else {
                let p = f["geometry"]["coordinates"].clone();
                f["geometry"] = json!({"type": "MultiPoint", "coordinates": [p]});
            }
        }
    });
    assert!(promoted.contains("MultiPolygon") && promoted.contains("MultiPoint"));
    assert_eq!(
        positions(&sb, "plain.geojson", FIELD),
        positions(&sb, "multi.geojson", &promoted)
    );
    for name in ["plain.geojson", "multi.geojson"] {
        let run = sb.cofre(&["plan", name, "-o", &format!("{name}.plan.json")]);
        assert_eq!(run.code, 0, "{}", run.stderr);
    }
    let (a, b) = (
        read_json(&sb, "plain.geojson.plan.json"),
        read_json(&sb, "multi.geojson.plan.json"),
    );
    assert_eq!(a["moves"], b["moves"]);
    assert_eq!(a["positions"], b["positions"]);
}

#[test]
fn a_several_part_region_is_one_region_per_part() {
    let sb = Sandbox::new();
    // Two fields: the shipped one and a copy 0.05° east, as one feature.
    let shifted = |f: &Value| -> Value {
        let mut g = f["geometry"]["coordinates"].clone();
        for p in g[0].as_array_mut().unwrap() {
            p[0] = json!(p[0].as_f64().unwrap() + 0.05);
        }
        g
    };
    let multi = field_with(|fs| {
        let region = of_role(fs, "region").next().unwrap();
        let parts = json!([region["geometry"]["coordinates"].clone(), shifted(region)]);
        region["geometry"] = json!({"type": "MultiPolygon", "coordinates": parts});
    });
    let separate = field_with(|fs| {
        let region = of_role(fs, "region").next().unwrap().clone();
        let mut east = region.clone();
        east["geometry"]["coordinates"] = shifted(&region);
        east["properties"]["id"] = json!("field-2");
        let first = of_role(fs, "region").next().unwrap();
        first["properties"]["id"] = json!("field-1");
        fs.insert(1, east);
    });
    let a = positions(&sb, "multi.geojson", &multi);
    let b = positions(&sb, "separate.geojson", &separate);
    assert_eq!(a, b);
    let regions: std::collections::BTreeSet<&str> = a
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["region"].as_str().unwrap())
        .collect();
    assert_eq!(
        regions.into_iter().collect::<Vec<_>>(),
        ["field-1", "field-2"]
    );
    let layout = sb.cofre(&["layout", "multi.geojson"]);
    assert!(
        layout.stdout.starts_with("field-1: steiner layout")
            && layout.stdout.contains("\nfield-2: steiner layout"),
        "{}",
        layout.stdout
    );
}

#[test]
fn what_a_multi_geometry_cannot_be_is_refused_by_feature() {
    let sb = Sandbox::new();
    // A part with a hole: which part.
    let holed = field_with(|fs| {
        let region = of_role(fs, "region").next().unwrap();
        let outer = region["geometry"]["coordinates"][0].clone();
        let hole = json!([
            [1.63, 48.305],
            [1.631, 48.305],
            [1.631, 48.306],
            [1.63, 48.305]
        ]);
        region["geometry"] = json!({"type": "MultiPolygon",
            "coordinates": [[[[1.0, 48.0], [1.01, 48.0], [1.01, 48.01], [1.0, 48.0]]], [outer, hole]]});
    });
    sb.write("holed.geojson", &holed);
    sb.cofre(&["layout", "holed.geojson"]).assert_bad_input(&[
        "holed.geojson",
        "features[0] (region \"field\")",
        "part 2 of the MultiPolygon has 1 holes",
    ]);
    // A launch area of two parts.
    let split = field_with(|fs| {
        let area = of_role(fs, "area").next().unwrap();
        let rings = area["geometry"]["coordinates"].clone();
        area["geometry"] = json!({"type": "MultiPolygon", "coordinates": [rings.clone(), rings]});
    });
    sb.write("split.geojson", &split);
    sb.cofre(&["layout", "split.geojson"]).assert_bad_input(&[
        "features[1] (area \"yard\")",
        "MultiPolygon of several parts",
    ]);
    // Two UAVs in one feature.
    let pair = field_with(|fs| {
        let uav = of_role(fs, "uav").next().unwrap();
        let p = uav["geometry"]["coordinates"].clone();
        uav["geometry"] = json!({"type": "MultiPoint", "coordinates": [p.clone(), p]});
    });
    sb.write("pair.geojson", &pair);
    sb.cofre(&["plan", "pair.geojson"])
        .assert_bad_input(&["features[2] (uav \"u1\")", "MultiPoint of several points"]);
    // A bad coordinate in a part is named by its place in the part.
    let far = field_with(|fs| {
        let region = of_role(fs, "region").next().unwrap();
        let mut outer = region["geometry"]["coordinates"].clone();
        outer[0][3] = json!([1.6, 95.0]);
        region["geometry"] = json!({"type": "MultiPolygon",
            "coordinates": [region["geometry"]["coordinates"].clone(), outer]});
    });
    sb.write("far.geojson", &far);
    sb.cofre(&["layout", "far.geojson"])
        .assert_bad_input(&["features[0] (region \"field\")", "[1][0][3]"]);
}

/// Found by a review: every refusal of a part names the part, its path,
/// or its feature, and stays bounded.
#[test]
fn a_parts_faults_are_named_by_part_and_bounded() {
    let sb = Sandbox::new();
    let region_with = |geometry: Value, id: Option<&str>| {
        field_with(|fs| {
            let region = of_role(fs, "region").next().unwrap();
            region["geometry"] = geometry;
            match id {
                Some(id) => region["properties"]["id"] = json!(id),
                None => {
                    region["properties"].as_object_mut().unwrap().remove("id");
                }
            }
        })
    };
    let field: Value = serde_json::from_str(FIELD).unwrap();
    let outer = field["features"][0]["geometry"]["coordinates"].clone();
    // A corner beyond 50 km in part 2: named at its path in the part.
    let mut far = outer.clone();
    far[0][2] = json!([3.0, 48.3]);
    let far_part = far.clone();
    // The frame fixed at the field, so that only that corner is far.
    let mut v: Value = serde_json::from_str(&region_with(
        json!({"type": "MultiPolygon", "coordinates": [outer.clone(), far]}),
        Some("a"),
    ))
    .unwrap();
    v["cofre"]["frame"] = json!({"longitude": 1.637, "latitude": 48.31, "height": 0});
    sb.write("far.geojson", &v.to_string());
    sb.cofre(&["layout", "far.geojson"]).assert_bad_input(&[
        "features[0] part 2 (region \"a-2\")",
        "coordinates[1][0][2]",
    ]);
    // A part of two corners.
    let short = json!([[[1.6, 48.3], [1.61, 48.3]]]);
    sb.write(
        "short.geojson",
        &region_with(
            json!({"type": "MultiPolygon", "coordinates": [outer.clone(), short]}),
            Some("a"),
        ),
    );
    sb.cofre(&["layout", "short.geojson"])
        .assert_bad_input(&["part 2 of the MultiPolygon has 2 corners"]);
    // An empty id is refused, as on a Polygon.
    sb.write(
        "empty.geojson",
        &region_with(
            json!({"type": "MultiPolygon", "coordinates": [outer.clone(), outer.clone()]}),
            Some(""),
        ),
    );
    let run = sb.cofre(&["layout", "empty.geojson"]);
    assert_eq!(run.code, 2, "{}", run.stdout);
    // A long id is cut in the parts' names.
    let long = "x".repeat(5000);
    sb.write(
        "long.geojson",
        &region_with(
            json!({"type": "MultiPolygon", "coordinates": [outer.clone(), far_part]}),
            Some(&long),
        ),
    );
    let run = sb.cofre(&["layout", "long.geojson"]);
    assert_eq!(run.code, 2);
    assert!(run.stderr.len() < 600, "{} bytes", run.stderr.len());
    // More parts than a scenario may have regions: refused at once, by feature.
    let tiny = json!([[[1.6, 48.3], [1.6001, 48.3], [1.6, 48.3001]]]);
    let many = vec![tiny; 1001];
    sb.write(
        "many.geojson",
        &region_with(json!({"type": "MultiPolygon", "coordinates": many}), None),
    );
    sb.cofre(&["layout", "many.geojson"]).assert_bad_input(&[
        "features[0] (region)",
        "1001 parts",
        "limit of 1000",
    ]);
    // An empty MultiPoint UAV is not "of several points".
    let none = field_with(|fs| {
        let uav = of_role(fs, "uav").next().unwrap();
        uav["geometry"] = json!({"type": "MultiPoint", "coordinates": []});
    });
    sb.write("none.geojson", &none);
    let run = sb.cofre(&["plan", "none.geojson"]);
    run.assert_bad_input(&["features[2] (uav \"u1\")", "MultiPoint"]);
    assert!(!run.stderr.contains("several"), "{}", run.stderr);
}

#[test]
fn the_files_a_scenario_names_are_never_overwritten() {
    // `plan mission.json -o fleet.csv` replaced the fleet with the plan
    // (found by a hostile review): the field, the fleet and a Shapefile's
    // parts are inputs, as the scenario itself is.
    let sb = Sandbox::new();
    let field: Value = serde_json::from_str(FIELD).unwrap();
    let features = field["features"].as_array().unwrap();
    let ring = |f: &Value| -> String {
        f["geometry"]["coordinates"][0]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| format!("{},{}", p[0], p[1]))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let placemark = |f: &Value| {
        format!(
            "<Placemark><name>{}</name><ExtendedData><Data name=\"role\"><value>{}</value></Data></ExtendedData><Polygon><outerBoundaryIs><LinearRing><coordinates>{}</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>",
            f["properties"]["id"].as_str().unwrap(),
            f["properties"]["role"].as_str().unwrap(),
            ring(f)
        )
    };
    sb.write(
        "field.kml",
        &format!(
            "<kml>{}{}</kml>",
            placemark(&features[0]),
            placemark(&features[1])
        ),
    );
    let mut csv = String::from("id,lon,lat\n");
    for f in features.iter().filter(|f| f["properties"]["role"] == "uav") {
        let c = &f["geometry"]["coordinates"];
        csv.push_str(&format!(
            "{},{},{}\n",
            f["properties"]["id"].as_str().unwrap(),
            c[0],
            c[1]
        ));
    }
    sb.write("fleet.csv", &csv);
    sb.write(
        "m.json",
        r#"{"field": "field.kml", "fleet": "fleet.csv", "sensing_range": 90, "layout": "steiner", "altitude": 40}"#,
    );
    let run = sb.cofre(&["plan", "m.json", "-o", "plan.json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let (kml, fleet) = (sb.read("field.kml"), sb.read("fleet.csv"));
    for args in [
        vec!["plan", "m.json", "-o", "fleet.csv"],
        vec!["plan", "m.json", "-o", "field.kml"],
        vec!["plan", "m.json", "-o", "p2.json", "--svg", "fleet.csv"],
        vec!["view", "m.json", "plan.json", "-o", "field.kml"],
        vec![
            "export",
            "m.json",
            "plan.json",
            "--format",
            "geojson",
            "-o",
            "fleet.csv",
        ],
    ] {
        let run = sb.cofre(&args);
        run.assert_bad_input(&["refusing to overwrite an input"]);
        assert_eq!(sb.read("field.kml"), kml, "{args:?}");
        assert_eq!(sb.read("fleet.csv"), fleet, "{args:?}");
        assert!(!sb.path("p2.json").exists());
    }
    // A Shapefile's parts beside it, named or not in the scenario.
    sb.write("f.dbf", "attributes");
    sb.write("f.prj", "system");
    sb.write("s.json", r#"{"field": "f.shp", "sensing_range": 90}"#);
    for out in ["f.dbf", "f.prj"] {
        let run = sb.cofre(&["plan", "s.json", "-o", out]);
        run.assert_bad_input(&["refusing to overwrite an input"]);
    }
    assert_eq!(sb.read("f.dbf"), "attributes");
}
