//! The field sources, each against what it must read and refuse. Files
//! written by a real GIS tool (`ogr2ogr`) are tested in `tests/it/gis.rs`.

use super::*;
use crate::plan::scenario::{Loaded, ScenarioError};
use std::convert::TryInto;

/// A square field near (10°E, 50°N), as lon/lat corners.
const SQUARE: [[f64; 2]; 4] = [[10.0, 50.0], [10.01, 50.0], [10.01, 50.01], [10.0, 50.01]];

fn kml_polygon(name: &str, data: &str) -> String {
    let ring: Vec<String> = SQUARE
        .iter()
        .chain(std::iter::once(&SQUARE[0]))
        .map(|[x, y]| format!("{x},{y},0"))
        .collect();
    format!(
        "<Placemark><name>{name}</name>{data}<Polygon><outerBoundaryIs><LinearRing><coordinates>{}</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>",
        ring.join(" ")
    )
}

fn kml(body: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?><kml xmlns="http://www.opengis.net/kml/2.2"><Document><Folder>{body}</Folder></Document></kml>"#
    )
}

/// Writes `files` into a fresh folder and loads `mission` from it.
fn load(files: &[(&str, &str)], mission: &str) -> Result<Loaded, ScenarioError> {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    let path = dir.path().join("mission.json");
    std::fs::write(&path, mission).unwrap();
    Loaded::read(&path)
}

fn message(r: Result<Loaded, ScenarioError>) -> String {
    match r {
        Ok(l) => panic!("expected an error, got {:?}", l.file.uavs),
        Err(e) => e.to_string(),
    }
}

const FLEET: &str = "id,lon,lat\nu1,10.005,50.005\nu2,10.006,50.005\n";

#[test]
fn kml_placemarks_read_with_names_data_and_roles() {
    let body = kml_polygon("north", "")
        + r#"<Placemark><ExtendedData><Data name="role"><value>uav</value></Data><SchemaData><SimpleData name="id">u9</SimpleData><SimpleData name="speed">7.5</SimpleData></SchemaData></ExtendedData><Point><coordinates>10.005,50.005</coordinates></Point></Placemark>"#;
    // One feature has a role: every feature needs one.
    let e = message(load(
        &[("f.kml", &kml(&body))],
        r#"{"field": "f.kml", "sensing_range": 100}"#,
    ));
    assert!(e.contains("f.kml placemark 0: "), "{e}");
    assert!(e.contains("`role` is missing"), "{e}");

    let body = kml_polygon(
        "north",
        r#"<ExtendedData><Data name="role"><value>region</value></Data><Data name="layout"><value>steiner</value></Data></ExtendedData>"#,
    ) + r#"<Placemark><ExtendedData><Data name="role"><value>uav</value></Data><SchemaData><SimpleData name="id">u9</SimpleData><SimpleData name="speed">7.5</SimpleData></SchemaData></ExtendedData><Point><coordinates>10.005,50.005,12</coordinates></Point></Placemark>"#;
    let loaded = load(
        &[("f.kml", &kml(&body))],
        r#"{"field": "f.kml", "sensing_range": 100}"#,
    )
    .unwrap();
    let region = loaded.file.region.as_ref().unwrap();
    assert_eq!(region.id.as_deref(), Some("north"));
    assert_eq!(
        region.layout,
        Some(crate::barrier::layout::LayoutKind::Steiner)
    );
    assert_eq!(loaded.file.uavs.len(), 1);
    assert_eq!(loaded.file.uavs[0].id, "u9");
    assert_eq!(loaded.file.uavs[0].speed, Some(7.5));
}

#[test]
fn a_field_without_roles_is_all_regions_and_a_fleet_all_uavs() {
    let body = kml_polygon("a", "");
    let loaded = load(
        &[("f.kml", &kml(&body)), ("fleet.csv", FLEET)],
        r#"{"field": "f.kml", "fleet": "fleet.csv", "sensing_range": 100}"#,
    )
    .unwrap();
    assert_eq!(loaded.file.uavs.len(), 2);
    let s = loaded.validate_for_layout().unwrap();
    assert_eq!(s.uavs()[1].id, "u2");
    // A fleet feature of another role is refused, naming it.
    let e = message(load(
        &[
            ("f.kml", &kml(&body)),
            ("fleet.csv", "id,lon,lat,role\nu1,10.005,50.005,region\n"),
        ],
        r#"{"field": "f.kml", "fleet": "fleet.csv", "sensing_range": 100}"#,
    ));
    assert!(
        e.contains("fleet.csv line 2") && e.contains("UAVs only"),
        "{e}"
    );
}

#[test]
fn kml_that_nests_too_deep_or_is_not_xml_is_refused() {
    let deep = format!("{}{}", "<a>".repeat(100_000), "</a>".repeat(100_000));
    let e = message(load(
        &[("f.kml", &deep)],
        r#"{"field": "f.kml", "sensing_range": 100}"#,
    ));
    assert!(e.contains("nest deeper than 64"), "{e}");
    let e = message(load(
        &[("f.kml", "<kml><Placemark></kml>")],
        r#"{"field": "f.kml", "sensing_range": 100}"#,
    ));
    assert!(
        e.contains("f.kml: not KML") || e.contains("f.kml: not well-formed"),
        "{e}"
    );
    // A name given twice.
    let body = kml_polygon(
        "a",
        r#"<ExtendedData><Data name="role"><value>region</value></Data><Data name="ROLE"><value>uav</value></Data></ExtendedData>"#,
    );
    let e = message(load(
        &[("f.kml", &kml(&body))],
        r#"{"field": "f.kml", "sensing_range": 100}"#,
    ));
    assert!(e.contains("gives `role` twice"), "{e}");
}

#[test]
fn csv_fleets_read_their_columns_and_refuse_bad_rows_by_line() {
    let field = kml(&kml_polygon("a", ""));
    let mission = r#"{"field": "f.kml", "fleet": "fleet.csv", "sensing_range": 100}"#;
    let with = |csv: &str| load(&[("f.kml", &field), ("fleet.csv", csv)], mission);
    // Semicolons, other case, extra columns, a blank line, optional values.
    let l = with(
        "ID;Longitude;Latitude;battery;altitude\nu1;10.005;50.005;80;12\n\nu2;10.006;50.005;75;\n",
    )
    .unwrap();
    assert_eq!(l.file.uavs.len(), 2);
    assert_eq!(l.file.uavs[0].altitude, Some(12.0));
    assert_eq!(l.file.uavs[1].altitude, None);
    for (csv, expected) in [
        ("id,lon\nu1,10\n", "no column for the latitude"),
        (
            "id,lon,x,lat\nu1,10,10,50\n",
            "columns `lon` and `x` both give the longitude",
        ),
        (
            "id,lon,lat\nu1,10.005,abc\n",
            "line 2: column `lat`: expected a number of degrees, got \"abc\"",
        ),
        ("id,lon,lat\nu1,10.005,50.005\nu2,10.006\n", "line 3"),
        ("id,lon,lat\nu1,10.005,NaN\n", "latitude"),
        ("id,lon,lat\nu1,10.005,50.005,\n", "line 2"),
        (
            "id,lon,lat,speed\nu1,10.005,50.005,fast\n",
            "property `speed`: expected a number of metres per second, got \"fast\"",
        ),
        (
            "id,lon,lat\nu1,10.005,95\n",
            "fleet.csv line 2 (uav \"u1\")",
        ),
    ] {
        let e = message(with(csv));
        assert!(e.contains(expected), "{csv:?}: {e}");
        assert!(!e.contains('\n'), "{e}");
    }
}

#[test]
fn mission_keys_are_checked() {
    let field = kml(&kml_polygon("a", ""));
    let files = [("f.kml", field.as_str()), ("fleet.csv", FLEET)];
    for (mission, expected) in [
        (
            r#"{"field": 3, "sensing_range": 100}"#,
            "field `field`: expected the path of a file, got 3",
        ),
        (
            r#"{"field": "", "sensing_range": 100}"#,
            "expected the path of a file",
        ),
        (
            r#"{"field": "f.kml", "fleet": ["a"], "sensing_range": 100}"#,
            "field `fleet`",
        ),
        (
            r#"{"field": "f.kml", "uavs": [], "sensing_range": 100}"#,
            "field `uavs`: given by the files",
        ),
        (
            r#"{"field": "f.kml", "field": "g.kml", "sensing_range": 100}"#,
            "twice",
        ),
        (
            r#"{"field": "f.kml", "fleet": "fleet.csv"}"#,
            "sensing_range",
        ),
        (
            r#"{"field": "f.kml", "fleet": "fleet.csv", "sensing_range": "x"}"#,
            "field `sensing_range`",
        ),
        (
            r#"{"field": "f.kml", "fleet": "fleet.csv", "sensing_range": 100, "colour": 1}"#,
            "colour",
        ),
        (
            r#"{"field": "fleet.csv", "sensing_range": 100}"#,
            "not a file cofre reads as a field",
        ),
        (
            r#"{"field": "f.kml", "fleet": "f.txt", "sensing_range": 100}"#,
            "or a .csv of id,lon,lat",
        ),
        (
            r#"{"field": "missing.kml", "sensing_range": 100}"#,
            "missing.kml: cannot read",
        ),
    ] {
        let e = message(load(&files, mission));
        assert!(e.contains(expected), "{mission}: {e}");
        assert!(e.contains("mission.json: "), "names the scenario: {e}");
    }
}

#[test]
fn a_geojson_field_with_its_own_parameters_is_refused() {
    let own = r#"{"type": "FeatureCollection", "cofre": {"sensing_range": 9}, "features": []}"#;
    let e = message(load(
        &[("f.geojson", own)],
        r#"{"field": "f.geojson", "sensing_range": 100}"#,
    ));
    assert!(e.contains("is a scenario itself"), "{e}");
    let none = r#"{"type": "FeatureCollection", "features": []}"#;
    let e = message(load(
        &[("f.geojson", none)],
        r#"{"field": "f.geojson", "sensing_range": 100}"#,
    ));
    assert!(e.contains("no feature is a region"), "{e}");
}

#[test]
fn field_files_alone_say_how_to_give_parameters() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["f.kml", "f.SHP", "u.csv"] {
        let p = dir.path().join(name);
        std::fs::write(&p, "x").unwrap();
        let e = Loaded::read(&p).unwrap_err().to_string();
        assert!(e.contains("name it in a scenario"), "{e}");
    }
}

/// Writes a one-record polygon Shapefile `name` (with its `.dbf`) of the
/// square, wound as `clockwise` says, and a `.prj` when given.
fn write_shapefile(dir: &Path, name: &str, clockwise: bool, prj: Option<&str>) {
    use shapefile::dbase::{FieldValue, Record, TableWriterBuilder};
    let mut ring: Vec<shapefile::Point> = SQUARE
        .iter()
        .chain(std::iter::once(&SQUARE[0]))
        .map(|&[x, y]| shapefile::Point::new(x, y))
        .collect();
    if clockwise {
        ring.reverse();
    }
    let polygon = shapefile::Polygon::new(PolygonRing::Outer(ring));
    let table = TableWriterBuilder::new()
        .add_character_field("ID".try_into().unwrap(), 20)
        .add_numeric_field("SENSING_RA".try_into().unwrap(), 10, 2);
    let mut writer = shapefile::Writer::from_path(dir.join(name), table).unwrap();
    let mut record = Record::default();
    record.insert("ID".into(), FieldValue::Character(Some("north".into())));
    record.insert("SENSING_RA".into(), FieldValue::Numeric(None));
    writer.write_shape_and_record(&polygon, &record).unwrap();
    drop(writer);
    if let Some(prj) = prj {
        std::fs::write(dir.join(name).with_extension("prj"), prj).unwrap();
    }
}

use shapefile::PolygonRing;

const WGS84: &str = r#"GEOGCS["GCS_WGS_1984",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137.0,298.257223563]],PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]]"#;

#[test]
fn shapefiles_read_with_their_parts_and_refuse_other_systems() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("fleet.csv"), FLEET).unwrap();
    let mission = dir.path().join("mission.json");
    std::fs::write(
        &mission,
        r#"{"field": "f.shp", "fleet": "fleet.csv", "sensing_range": 100}"#,
    )
    .unwrap();
    write_shapefile(dir.path(), "f.shp", true, Some(WGS84));
    let l = Loaded::read(&mission).unwrap();
    let region = l.file.region.clone().unwrap();
    assert_eq!(region.id.as_deref(), Some("north"));
    // Read counter-clockwise, from the same first corner.
    let corners = region.polygon.unwrap();
    let area = crate::geometry::polygon::signed_area(
        &corners
            .iter()
            .map(|&[x, y]| crate::geometry::Point::new(x, y))
            .collect::<Vec<_>>(),
    );
    assert!(area > 0.0, "{corners:?}");
    // The same square drawn the other way round reads the same, but for
    // its winding: a shapefile's is fixed by the format.
    let kml_mission = dir.path().join("k.json");
    std::fs::write(dir.path().join("f.kml"), kml(&kml_polygon("north", ""))).unwrap();
    std::fs::write(
        &kml_mission,
        r#"{"field": "f.kml", "fleet": "fleet.csv", "sensing_range": 100}"#,
    )
    .unwrap();
    let k = Loaded::read(&kml_mission).unwrap();
    let kc = k.file.region.clone().unwrap().polygon.unwrap();
    for (a, b) in corners.iter().zip(&kc) {
        assert!(
            (a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6,
            "{a:?} {b:?}"
        );
    }

    let utm = r#"PROJCS["WGS_1984_UTM_Zone_32N",GEOGCS["GCS_WGS_1984",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137.0,298.257223563]],PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]],PROJECTION["Transverse_Mercator"],UNIT["Meter",1.0]]"#;
    std::fs::write(dir.path().join("f.prj"), utm).unwrap();
    let e = Loaded::read(&mission).unwrap_err().to_string();
    assert!(e.contains("\"WGS_1984_UTM_Zone_32N\", not WGS 84"), "{e}");
    std::fs::remove_file(dir.path().join("f.prj")).unwrap();
    let e = Loaded::read(&mission).unwrap_err().to_string();
    assert!(e.contains("no .prj beside it"), "{e}");
    std::fs::write(dir.path().join("f.prj"), WGS84).unwrap();
    std::fs::remove_file(dir.path().join("f.dbf")).unwrap();
    let e = Loaded::read(&mission).unwrap_err().to_string();
    assert!(e.contains("no .dbf beside it"), "{e}");
}

#[test]
fn wgs84_is_told_from_other_systems() {
    // OGC WKT 1 (EPSG:4326) and WKT 2 with the datum ensemble.
    assert!(is_wgs84(
        r#"GEOGCS["WGS 84",DATUM["WGS_1984",SPHEROID["WGS 84",6378137,298.257223563,AUTHORITY["EPSG","7030"]],AUTHORITY["EPSG","6326"]],PRIMEM["Greenwich",0,AUTHORITY["EPSG","8901"]],UNIT["degree",0.0174532925199433,AUTHORITY["EPSG","9122"]],AUTHORITY["EPSG","4326"]]"#
    ));
    assert!(is_wgs84(
        r#"GEOGCRS["WGS 84",ENSEMBLE["World Geodetic System 1984 ensemble",MEMBER["World Geodetic System 1984 (Transit)"],ELLIPSOID["WGS 84",6378137,298.257223563]],PRIMEM["Greenwich",0,ANGLEUNIT["degree",0.0174532925199433]],CS[ellipsoidal,2],AXIS["geodetic latitude (Lat)",north],AXIS["geodetic longitude (Lon)",east],ANGLEUNIT["degree",0.0174532925199433]]"#
    ));
    // Grads, Paris, nothing, garbage.
    assert!(!is_wgs84(
        r#"GEOGCS["x",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137.0,298.257223563]],PRIMEM["Greenwich",0.0],UNIT["Grad",0.0157079632679489]]"#
    ));
    assert!(!is_wgs84(
        r#"GEOGCS["x",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137.0,298.257223563]],PRIMEM["Paris",2.337229167],UNIT["Degree",0.0174532925199433]]"#
    ));
    assert!(!is_wgs84(""));
    assert!(!is_wgs84("GEOGCS[\"unterminated"));
    assert!(!is_wgs84("GEOGCS[DATUM[\"é"));
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(200))]
    /// Any bytes as a .shp and .dbf: an error or a reading, never a panic.
    #[test]
    fn hostile_shapefiles_never_panic(
        shp in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..400),
        dbf in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..400),
        keep_header in proptest::prelude::any::<bool>(),
    ) {
        let dir = tempfile::tempdir().unwrap();
        write_shapefile(dir.path(), "f.shp", true, Some(WGS84));
        let mut real = std::fs::read(dir.path().join("f.shp")).unwrap();
        // A true header and random records reach deeper than random bytes.
        if keep_header {
            real.truncate(100);
            real.extend_from_slice(&shp);
        } else {
            real = shp;
        }
        std::fs::write(dir.path().join("f.shp"), real).unwrap();
        if !dbf.is_empty() {
            std::fs::write(dir.path().join("f.dbf"), dbf).unwrap();
        }
        let _ = from_shapefile::features("f.shp", &dir.path().join("f.shp"));
    }
}
