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
    assert!(
        e.contains("\"WGS_1984_UTM_Zone_32N\" (a projected system"),
        "{e}"
    );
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
        let _ = from_shapefile::features("field", "f.shp", &dir.path().join("f.shp"));
    }
}

#[test]
fn kml_cut_short_or_with_two_of_one_thing_is_refused() {
    // Each of these hung the kml crate (it waits for the end of the
    // element) or kept the last of two rings or geometries.
    let ring = "1.60,48.30 1.61,48.30 1.61,48.31 1.60,48.30";
    let outer = format!(
        "<outerBoundaryIs><LinearRing><coordinates>{ring}</coordinates></LinearRing></outerBoundaryIs>"
    );
    for (text, expected) in [
        ("<kml><Placemark>".to_string(), "ends inside <Placemark>"),
        (
            "<kml><Document><Placemark><Polygon>".to_string(),
            "ends inside <Polygon>",
        ),
        ("<kml><Placemark><Point>".to_string(), "ends inside <Point>"),
        (
            format!("<kml><Placemark><Polygon>{outer}{outer}</Polygon></Placemark></kml>"),
            "a second outerBoundaryIs",
        ),
        (
            "<kml><Placemark><Point><coordinates>1.6,48.3</coordinates><coordinates>1.7,48.3</coordinates></Point></Placemark></kml>".to_string(),
            "a second coordinates",
        ),
        (
            format!(
                "<kml><Placemark><Polygon>{outer}</Polygon><Point><coordinates>1.6,48.3</coordinates></Point></Placemark></kml>"
            ),
            "a <Placemark> with a second geometry",
        ),
        (
            "<kml><Placemark><MultiGeometry></MultiGeometry></Placemark></kml>".to_string(),
            "an empty MultiGeometry",
        ),
    ] {
        let e = message(load(
            &[("f.kml", &text)],
            r#"{"field": "f.kml", "sensing_range": 100}"#,
        ));
        assert!(e.contains(expected), "{text}: {e}");
    }
    // A MultiGeometry nested in another is its parts.
    let square: Vec<String> = SQUARE.iter().map(|[x, y]| format!("{x},{y}")).collect();
    let poly = format!(
        "<Polygon><outerBoundaryIs><LinearRing><coordinates>{}</coordinates></LinearRing></outerBoundaryIs></Polygon>",
        square.join(" ")
    );
    let nested = kml(&format!(
        "<Placemark><name>n</name><MultiGeometry><MultiGeometry>{poly}</MultiGeometry></MultiGeometry></Placemark>"
    ));
    let l = load(
        &[("f.kml", &nested), ("fleet.csv", FLEET)],
        r#"{"field": "f.kml", "fleet": "fleet.csv", "sensing_range": 100}"#,
    )
    .unwrap();
    assert_eq!(l.file.region.unwrap().id.as_deref(), Some("n"));
}

#[test]
fn geojson_field_properties_are_read_in_any_case() {
    // `Role` was ignored, so the field read as having no roles and the
    // launch yard became a second region (found by a hostile review).
    let ring = |d: f64| -> String {
        let c: Vec<String> = SQUARE
            .iter()
            .chain(std::iter::once(&SQUARE[0]))
            .map(|[x, y]| format!("[{}, {}]", x + d, y))
            .collect();
        format!("[[{}]]", c.join(", "))
    };
    let field = format!(
        r#"{{"type": "FeatureCollection", "features": [
        {{"type": "Feature", "properties": {{"Role": "region", "ID": "f"}}, "geometry": {{"type": "Polygon", "coordinates": {}}}}},
        {{"type": "Feature", "properties": {{"ROLE": "area"}}, "geometry": {{"type": "Polygon", "coordinates": {}}}}}]}}"#,
        ring(0.0),
        ring(0.02)
    );
    let l = load(
        &[
            ("f.geojson", &field),
            ("fleet.csv", "id,lon,lat\nu1,10.025,50.005\n"),
        ],
        r#"{"field": "f.geojson", "fleet": "fleet.csv", "sensing_range": 100}"#,
    )
    .unwrap();
    assert_eq!(l.file.region.as_ref().unwrap().id.as_deref(), Some("f"));
    assert!(l.file.area.is_some() && l.file.regions.is_none());
    let twice = field.replace(r#""ID": "f""#, r#""ID": "f", "id": "g""#);
    let e = message(load(
        &[("f.geojson", &twice)],
        r#"{"field": "f.geojson", "sensing_range": 100}"#,
    ));
    assert!(e.contains("property `id` given twice"), "{e}");
}

#[test]
fn special_files_and_oversized_ones_are_refused_before_reading() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("f.kml");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    let mission = dir.path().join("m.json");
    if made.is_ok_and(|s| s.success()) {
        // Opening a pipe with no writer blocked for ever.
        std::fs::write(&mission, r#"{"field": "f.kml", "sensing_range": 100}"#).unwrap();
        let e = Loaded::read(&mission).unwrap_err().to_string();
        assert!(
            e.contains("a device, a pipe or a socket, not a file"),
            "{e}"
        );
    }
    std::fs::write(&mission, r#"{"field": "/dev/zero", "sensing_range": 100}"#).unwrap();
    let e = Loaded::read(&mission).unwrap_err().to_string();
    assert!(
        e.contains("field `field`") && e.contains("not a file cofre reads"),
        "{e}"
    );
    std::fs::write(dir.path().join("g.kml"), kml(&kml_polygon("a", ""))).unwrap();
    std::fs::write(
        &mission,
        r#"{"field": "g.kml", "fleet": "/dev/zero.csv", "sensing_range": 100}"#,
    )
    .unwrap();
    let e = Loaded::read(&mission).unwrap_err().to_string();
    assert!(
        e.contains("field `fleet`") && e.contains("cannot read"),
        "{e}"
    );
    let zero = dir.path().join("zero.csv");
    std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    std::fs::write(
        &mission,
        r#"{"field": "g.kml", "fleet": "zero.csv", "sensing_range": 100}"#,
    )
    .unwrap();
    let e = Loaded::read(&mission).unwrap_err().to_string();
    assert!(
        e.contains("a device, a pipe or a socket, not a file"),
        "{e}"
    );
    // A sparse file over the limit: refused by its size, unread.
    let big = std::fs::File::create(dir.path().join("big.kml")).unwrap();
    big.set_len(MAX_FIELD_BYTES + 1).unwrap();
    std::fs::write(&mission, r#"{"field": "big.kml", "sensing_range": 100}"#).unwrap();
    let e = Loaded::read(&mission).unwrap_err().to_string();
    assert!(
        e.contains("larger than the limit of 134217728 bytes"),
        "{e}"
    );
    // A scenario naming a field holds parameters only.
    let padded = format!(
        r#"{{"field": "g.kml", "sensing_range": 100{}}}"#,
        " ".repeat(1 << 20)
    );
    std::fs::write(&mission, padded).unwrap();
    let e = Loaded::read(&mission).unwrap_err().to_string();
    assert!(e.contains("holds its parameters only"), "{e}");
}

#[test]
fn a_fleet_must_hold_uavs_and_needs_a_field() {
    let field = kml(&kml_polygon("a", ""));
    let e = message(load(
        &[("f.kml", &field), ("fleet.csv", "id,lon,lat\n")],
        r#"{"field": "f.kml", "fleet": "fleet.csv", "sensing_range": 100}"#,
    ));
    assert!(e.contains("field `fleet`: fleet.csv: holds no UAVs"), "{e}");
    let e = message(load(
        &[("fleet.csv", FLEET)],
        r#"{"fleet": "fleet.csv", "sensing_range": 100}"#,
    ));
    assert!(
        e.contains("field `field`: expected the path of a file, got nothing"),
        "{e}"
    );
}

/// Sets the record count in the header of a `.dbf` (bytes 4–7).
fn set_dbf_records(path: &Path, count: u32) {
    let mut dbf = std::fs::read(path).unwrap();
    dbf[4..8].copy_from_slice(&count.to_le_bytes());
    std::fs::write(path, dbf).unwrap();
}

#[test]
fn a_shp_and_dbf_of_different_counts_are_refused() {
    // The longer one's tail was dropped: a region missing from the plan,
    // which then verified (found by a hostile review).
    let dir = tempfile::tempdir().unwrap();
    write_shapefile(dir.path(), "f.shp", true, Some(WGS84));
    set_dbf_records(&dir.path().join("f.dbf"), 0);
    let e = from_shapefile::features("field", "f.shp", &dir.path().join("f.shp"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("1 shape(s) in the .shp but 0 record(s) in its .dbf"),
        "{e}"
    );
}

#[test]
fn a_dbf_is_decoded_by_its_code_page() {
    // LDID 0x57 (Windows ANSI): `é` is one byte, 0xE9, which was decoded
    // as UTF-8 and replaced.
    let dir = tempfile::tempdir().unwrap();
    write_shapefile(dir.path(), "f.shp", true, Some(WGS84));
    let path = dir.path().join("f.dbf");
    let mut dbf = std::fs::read(&path).unwrap();
    let at = dbf.windows(5).position(|w| w == b"north").unwrap();
    dbf[at..at + 5].copy_from_slice(b"n\xe9rth");
    dbf[29] = 0x57;
    std::fs::write(&path, dbf).unwrap();
    let id = || {
        let f = from_shapefile::features("field", "f.shp", &dir.path().join("f.shp")).unwrap();
        f[0].1.property("id").unwrap().as_str().unwrap().to_string()
    };
    assert_eq!(id(), "nérth");
    // A .cpg names the code page instead (here one where 0xE9 is `й`).
    std::fs::write(dir.path().join("f.cpg"), "1251\n").unwrap();
    assert_eq!(id(), "nйrth");
}

#[test]
fn a_cpg_must_name_a_known_ascii_compatible_code_page() {
    // UTF-16 read every attribute name as something else, silently: the
    // field lost its roles and ids and still planned (second review).
    let dir = tempfile::tempdir().unwrap();
    write_shapefile(dir.path(), "f.shp", true, Some(WGS84));
    let read = || from_shapefile::features("field", "f.shp", &dir.path().join("f.shp"));
    for (cpg, expected) in [
        ("UTF-16", "not ASCII-compatible"),
        ("UTF-16LE", "not ASCII-compatible"),
        (
            "klingon",
            "the code page \"klingon\", which cofre does not know",
        ),
        ("65535", "which cofre does not know"),
    ] {
        std::fs::write(dir.path().join("f.cpg"), cpg).unwrap();
        let e = read().unwrap_err().to_string();
        assert!(e.contains(expected) && e.contains("f.cpg"), "{cpg}: {e}");
    }
    std::fs::write(dir.path().join("f.cpg"), "932").unwrap();
    assert!(read().is_ok(), "Shift_JIS, by its Windows number");
    // Without a .cpg and with no mark, text that is not UTF-8 is refused,
    // not replaced (two ids differing in one Latin-1 letter became one).
    std::fs::remove_file(dir.path().join("f.cpg")).unwrap();
    let path = dir.path().join("f.dbf");
    let mut dbf = std::fs::read(&path).unwrap();
    let at = dbf.windows(5).position(|w| w == b"north").unwrap();
    dbf[at..at + 5].copy_from_slice(b"n\xe9rth");
    dbf[29] = 0;
    std::fs::write(&path, dbf).unwrap();
    let e = read().unwrap_err().to_string();
    assert!(e.contains("f.dbf") && e.contains("record 0"), "{e}");
}

/// Writes a one-point Shapefile whose `.dbf` has the given numeric `ID`
/// and a `ROLE` column, plus a `role` column when `twice`.
fn write_point_shapefile(dir: &Path, id: f64, twice: bool) {
    use shapefile::dbase::{FieldValue, Record, TableWriterBuilder};
    let mut table = TableWriterBuilder::new()
        .add_numeric_field("ID".try_into().unwrap(), 20, 0)
        .add_character_field("ROLE".try_into().unwrap(), 10);
    if twice {
        table = table.add_character_field("role".try_into().unwrap(), 10);
    }
    let mut writer = shapefile::Writer::from_path(dir.join("u.shp"), table).unwrap();
    let mut record = Record::default();
    record.insert("ID".into(), FieldValue::Numeric(Some(id)));
    record.insert("ROLE".into(), FieldValue::Character(Some("uav".into())));
    if twice {
        record.insert("role".into(), FieldValue::Character(Some("region".into())));
    }
    writer
        .write_shape_and_record(&shapefile::Point::new(10.005, 50.005), &record)
        .unwrap();
    drop(writer);
    std::fs::write(dir.join("u.prj"), WGS84).unwrap();
}

#[test]
fn numeric_ids_read_exactly_or_not_at_all_and_columns_once() {
    let dir = tempfile::tempdir().unwrap();
    let read = || from_shapefile::features("fleet", "u.shp", &dir.path().join("u.shp"));
    write_point_shapefile(dir.path(), 7.0, false);
    let f = read().unwrap();
    assert_eq!(f[0].1.property("id"), Some(&serde_json::json!(7)));
    // Beyond 2^53 the .dbf's f64 no longer holds the id written.
    write_point_shapefile(dir.path(), 12345678901234567.0, false);
    let e = read().unwrap_err().to_string();
    assert!(
        e.contains("cannot be read exactly; store ids as text"),
        "{e}"
    );
    // `ROLE` and `role`: one would have won silently.
    write_point_shapefile(dir.path(), 7.0, true);
    let e = read().unwrap_err().to_string();
    assert!(e.contains("columns `role` given twice"), "{e}");
}

#[test]
fn an_unclosed_shapefile_ring_reads_as_the_closed_one() {
    // Reversed whole, the unclosed ring started at its last corner and the
    // layout's positions moved (second review).
    let points: Vec<shapefile::Point> = SQUARE
        .iter()
        .rev()
        .map(|&[x, y]| shapefile::Point::new(x, y))
        .collect();
    let mut closed = points.clone();
    closed.push(points[0]);
    let read = |ring: Vec<shapefile::Point>| -> Vec<[f64; 2]> {
        let polygon = shapefile::Polygon::from(shapefile::Polyline::new(ring));
        match from_shapefile::geometry(shapefile::Shape::Polygon(polygon)).unwrap() {
            Some(geojson::GeometryValue::Polygon { coordinates }) => coordinates[0]
                .iter()
                .map(|p| [p.as_slice()[0], p.as_slice()[1]])
                .collect(),
            other => panic!("{other:?}"),
        }
    };
    let (open, shut) = (read(points.clone()), read(closed));
    assert_eq!(open[0], shut[0], "the same first corner");
    assert_eq!(open[..], shut[..open.len()]);
    assert_eq!(open[0], [points[0].x, points[0].y]);
}

#[test]
fn kml_comments_and_cdata_read_as_text_and_role_values_in_any_case() {
    let square: Vec<String> = SQUARE.iter().map(|[x, y]| format!("{x},{y}")).collect();
    let text = kml(&format!(
        "<Placemark><ExtendedData><SchemaData><SimpleData name=\"role\"><![CDATA[Region]]></SimpleData><SimpleData name=\"id\">a</SimpleData></SchemaData></ExtendedData><Polygon><outerBoundaryIs><LinearRing><coordinates>{} <!-- the yard's corner --> {}</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>",
        square[..2].join(" "),
        square[2..].join(" ")
    ));
    let l = load(
        &[
            ("f.kml", &text),
            ("fleet.csv", "id,lon,lat,role\nu1,10.005,50.005,UAV\n"),
        ],
        r#"{"field": "f.kml", "fleet": "fleet.csv", "sensing_range": 100}"#,
    )
    .unwrap();
    let region = l.file.region.unwrap();
    assert_eq!(region.id.as_deref(), Some("a"));
    assert_eq!(region.polygon.unwrap().len(), 4);
    assert_eq!(l.file.uavs.len(), 1);
}

#[test]
fn a_mission_with_a_syntax_error_says_so() {
    // It was read as a plain scenario: "unknown field `field`".
    for text in [
        r#"{"field": "f.kml", "sensing_range": 90,}"#,
        r#"{"field": "f.kml" "sensing_range": 90}"#,
        r#"{"field": "f.kml", "sensing_range": 90"#,
    ] {
        assert!(names_a_field(text), "{text}");
        let e = message(load(&[], text));
        assert!(!e.contains("unknown field"), "{text}: {e}");
        assert!(e.contains("line 1"), "{text}: {e}");
    }
}

#[test]
fn an_unknown_key_lists_the_keys_a_mission_takes() {
    // serde's list named `region` and `uavs` (refused here) and not
    // `field` or `fleet` (second review).
    let field = kml(&kml_polygon("a", ""));
    let e = message(load(
        &[("f.kml", &field)],
        r#"{"field": "f.kml", "sensing_range": 100, "colour": 1}"#,
    ));
    assert!(
        e.contains("unknown field `colour`, expected one of `field`, `fleet`, `layout`"),
        "{e}"
    );
    assert!(
        !e.contains("`region`") && !e.contains("`uavs`") && e.contains("`sensor`"),
        "{e}"
    );
}
