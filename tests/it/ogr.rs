//! Fields written by a real GIS tool (issue 26): Debian's `ogr2ogr` (GDAL)
//! converts the project's GeoJSON scenarios to KML, ESRI Shapefiles, CSV
//! and MultiPolygon GeoJSON, and every form plans the same positions and
//! the same flights as the plain GeoJSON, to the millimetre.
//!
//! Without `ogr2ogr` on the `PATH` these tests say so and pass, so that
//! `cargo test` holds on a machine without GDAL; `.ci/run` installs
//! `gdal-bin` and sets `COFRE_REQUIRE_OGR2OGR=1`, which makes a missing
//! `ogr2ogr` a failure.

use crate::common::{FIELD, Sandbox, read_json};
use serde_json::{Value, json};
use std::process::Command;

/// True when `ogr2ogr` runs; a failure when it does not and CI asks for it.
fn have_ogr2ogr() -> bool {
    let runs = Command::new("ogr2ogr")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !runs {
        assert!(
            std::env::var_os("COFRE_REQUIRE_OGR2OGR").is_none(),
            "COFRE_REQUIRE_OGR2OGR is set but ogr2ogr does not run (apt-get install gdal-bin)"
        );
        eprintln!("ogr2ogr not found: GIS conversion tests skipped (apt-get install gdal-bin)");
    }
    runs
}

/// Runs `ogr2ogr ARGS` in the sandbox.
fn ogr2ogr(sb: &Sandbox, args: &[&str]) {
    let out = Command::new("ogr2ogr")
        .args(args)
        .current_dir(sb.path(""))
        .output()
        .expect("run ogr2ogr");
    assert!(
        out.status.success(),
        "ogr2ogr {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A scenario naming `field` (and `fleet`) with the parameters of the
/// GeoJSON scenario `geojson`, written as `name`.
fn mission(sb: &Sandbox, name: &str, geojson: &Value, field: &str, fleet: Option<&str>) {
    let mut m = geojson["cofre"].as_object().unwrap().clone();
    m.insert("field".into(), json!(field));
    if let Some(fleet) = fleet {
        m.insert("fleet".into(), json!(fleet));
    }
    sb.write(name, &Value::Object(m).to_string());
}

/// Asserts two JSON values equal, numbers to within 1 mm (what `ogr2ogr`'s
/// decimal text may round), everything else exactly.
fn assert_same(a: &Value, b: &Value, at: &str) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!((x - y).abs() <= 1e-3, "{at}: {x} vs {y}");
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}: lengths");
            for (k, (x, y)) in x.iter().zip(y).enumerate() {
                assert_same(x, y, &format!("{at}[{k}]"));
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            let (kx, ky): (Vec<_>, Vec<_>) = (x.keys().collect(), y.keys().collect());
            assert_eq!(kx, ky, "{at}: keys");
            for (k, v) in x {
                // Timings are the machine's.
                if k.ends_with("_seconds") || k == "solve_seconds" {
                    continue;
                }
                assert_same(v, &y[k], &format!("{at}.{k}"));
            }
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

/// `positions` and `plan` of `scenario` in the sandbox.
fn planned(sb: &Sandbox, scenario: &str) -> (Value, Value) {
    let run = sb.cofre(&["positions", scenario]);
    assert_eq!(run.code, 0, "{scenario}: {}", run.stderr);
    let positions = serde_json::from_str(&run.stdout).unwrap();
    let out = format!("{scenario}.plan.json");
    let run = sb.cofre(&["plan", scenario, "-o", &out]);
    assert_eq!(run.code, 0, "{scenario}: {}", run.stderr);
    (positions, read_json(sb, &out))
}

/// Converts `text` (a GeoJSON scenario with regions, an area and UAVs) by
/// `ogr2ogr` into every form and checks each plans as the GeoJSON does.
fn every_form_plans_as(text: &str) {
    let sb = Sandbox::new();
    sb.write("plain.geojson", text);
    let geojson: Value = serde_json::from_str(text).unwrap();
    let reference = planned(&sb, "plain.geojson");
    let not_uavs = "role <> 'uav'";
    let uavs = "role = 'uav'";

    // KML: one file, roles in its ExtendedData.
    ogr2ogr(&sb, &["-f", "KML", "field.kml", "plain.geojson"]);
    mission(&sb, "kml.json", &geojson, "field.kml", None);
    // Shapefiles: one geometry type per file, so the fleet apart.
    ogr2ogr(
        &sb,
        &[
            "-f",
            "ESRI Shapefile",
            "field.shp",
            "plain.geojson",
            "-where",
            not_uavs,
        ],
    );
    ogr2ogr(
        &sb,
        &[
            "-f",
            "ESRI Shapefile",
            "fleet.shp",
            "plain.geojson",
            "-where",
            uavs,
        ],
    );
    mission(&sb, "shp.json", &geojson, "field.shp", Some("fleet.shp"));
    // The fleet as a CSV of positions, as fleet tools export it.
    ogr2ogr(
        &sb,
        &[
            "-f",
            "CSV",
            "fleet.csv",
            "plain.geojson",
            "-where",
            uavs,
            "-lco",
            "GEOMETRY=AS_XY",
        ],
    );
    assert!(
        sb.read("fleet.csv").starts_with("X,Y,"),
        "{}",
        sb.read("fleet.csv")
    );
    mission(&sb, "csv.json", &geojson, "field.shp", Some("fleet.csv"));
    // Every geometry promoted to a Multi type: ogr2ogr keeps the `cofre`
    // member of a GeoJSON, so this one is a scenario itself.
    ogr2ogr(
        &sb,
        &[
            "-f",
            "GeoJSON",
            "-nlt",
            "PROMOTE_TO_MULTI",
            "multi.geojson",
            "plain.geojson",
        ],
    );
    assert!(sb.read("multi.geojson").contains("\"MultiPolygon\""));
    assert!(sb.read("multi.geojson").contains("\"MultiPoint\""));
    // A GeoJSON layer back from the Shapefiles (no `cofre` member): a field.
    // RFC 7946 winds outer rings counter-clockwise, as the plain file does
    // (GDAL's default keeps the Shapefile's clockwise rings, which cofre
    // reads as drawn: the same positions, a plan recording the other
    // winding).
    ogr2ogr(
        &sb,
        &[
            "-f",
            "GeoJSON",
            "-nlt",
            "PROMOTE_TO_MULTI",
            "-lco",
            "RFC7946=YES",
            "-lco",
            "COORDINATE_PRECISION=15",
            "from-shp.geojson",
            "field.shp",
        ],
    );
    assert!(!sb.read("from-shp.geojson").contains("\"cofre\""));
    mission(
        &sb,
        "layer.json",
        &geojson,
        "from-shp.geojson",
        Some("fleet.csv"),
    );

    for scenario in [
        "kml.json",
        "shp.json",
        "csv.json",
        "multi.geojson",
        "layer.json",
    ] {
        let (positions, plan) = planned(&sb, scenario);
        assert_same(&reference.0, &positions, &format!("{scenario} positions"));
        assert_same(&reference.1, &plan, &format!("{scenario} plan"));
    }
    // The GeoJSON's plan verifies against the Shapefile form: one scenario.
    let run = sb.cofre(&["verify", "shp.json", "plain.geojson.plan.json"]);
    assert_eq!(run.code, 0, "{}{}", run.stdout, run.stderr);
}

#[test]
fn the_shipped_field_plans_alike_in_every_gis_form() {
    if have_ogr2ogr() {
        every_form_plans_as(FIELD);
    }
}

#[test]
fn several_regions_plan_alike_in_every_gis_form() {
    if !have_ogr2ogr() {
        return;
    }
    let sb = Sandbox::new();
    let run = sb.cofre(&[
        "generate",
        "--width",
        "2000",
        "--height",
        "1500",
        "--range",
        "60",
        "--shape",
        "regions",
        "--geojson",
        "--origin",
        "1.6,48.3",
        "--seed",
        "1",
        "--uavs",
        "120",
        "-o",
        "regions.geojson",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    every_form_plans_as(&sb.read("regions.geojson"));
}

#[test]
fn a_field_layer_without_roles_is_its_regions() {
    if !have_ogr2ogr() {
        return;
    }
    let sb = Sandbox::new();
    sb.write("plain.geojson", FIELD);
    // Only the field's polygon, only its id and layout: no `role`.
    ogr2ogr(
        &sb,
        &[
            "-f",
            "ESRI Shapefile",
            "field.shp",
            "plain.geojson",
            "-where",
            "role = 'region'",
            "-select",
            "id,layout",
        ],
    );
    ogr2ogr(&sb, &["-f", "KML", "field.kml", "field.shp"]);
    let geojson: Value = serde_json::from_str(FIELD).unwrap();
    mission(&sb, "shp.json", &geojson, "field.shp", None);
    mission(&sb, "kml.json", &geojson, "field.kml", None);
    let reference = sb.cofre(&["positions", "plain.geojson"]);
    for scenario in ["shp.json", "kml.json"] {
        let run = sb.cofre(&["positions", scenario]);
        assert_eq!(run.code, 0, "{scenario}: {}", run.stderr);
        assert_same(
            &serde_json::from_str(&reference.stdout).unwrap(),
            &serde_json::from_str(&run.stdout).unwrap(),
            scenario,
        );
    }
    // Planning needs a fleet: the message says where UAVs come from.
    let run = sb.cofre(&["plan", "shp.json", "-o", "p.json"]);
    run.assert_bad_input(&["shp.json", "uavs"]);
    assert!(!sb.path("p.json").exists());
}

#[test]
fn a_projected_shapefile_is_refused_naming_its_system() {
    if !have_ogr2ogr() {
        return;
    }
    let sb = Sandbox::new();
    sb.write("plain.geojson", FIELD);
    ogr2ogr(
        &sb,
        &[
            "-f",
            "ESRI Shapefile",
            "utm.shp",
            "plain.geojson",
            "-where",
            "role = 'region'",
            "-t_srs",
            "EPSG:32631",
        ],
    );
    let geojson: Value = serde_json::from_str(FIELD).unwrap();
    mission(&sb, "utm.json", &geojson, "utm.shp", None);
    let run = sb.cofre(&["positions", "utm.json"]);
    run.assert_bad_input(&["utm.json", "utm.prj", "UTM", "not WGS 84", "EPSG:4326"]);
}
