//! Fields as GIS tools write them: a scenario that *names* a field file
//! and a fleet file, with the parameters beside them.
//!
//! A GIS round trip keeps geometries and attributes but drops everything
//! else, the GeoJSON scenario's `cofre` member among them. So the
//! parameters live in a small JSON file of their own, which names the
//! field (and, optionally, the fleet) instead of drawing them:
//!
//! ```json
//! {"field": "field.shp", "fleet": "fleet.csv",
//!  "sensing_range": 90, "safety_distance": 3, "speed": 10}
//! ```
//!
//! Such a scenario goes wherever a scenario goes (`cofre plan
//! mission.json`, `verify`, `export`, the Python package). Its keys are the
//! GeoJSON scenario's `cofre` parameters ([`super::geojson`]: `sensing_range`,
//! `safety_distance`, `speed`, `layout`, `altitude`, `sensor`, `frame`, …),
//! plus:
//! - `field`: the file the regions come from (and the launch area and UAVs,
//!   when its features say so). Relative paths are read from the
//!   scenario's folder (from the working folder for a scenario given as
//!   text).
//! - `fleet` (optional): a file of UAV positions.
//!
//! and never `region`, `regions`, `area` or `uavs`: the files give those.
//!
//! # The files
//! Chosen by their extension (any case):
//! - `.geojson`, `.json`: a FeatureCollection, as QGIS and `ogr2ogr` write
//!   it (no `cofre` member: a collection with one is a scenario itself).
//! - `.kml` (Google Earth, QGroundControl, `ogr2ogr`): every `Placemark`,
//!   in document order through `Document`s and `Folder`s. A `Polygon` (its
//!   `outerBoundaryIs`; an `innerBoundaryIs` is a hole, refused), a `Point`,
//!   or a `MultiGeometry` of polygons (one region per part) or of one
//!   point. Attributes from `ExtendedData` (`<Data name="role"><value>` or
//!   `<SchemaData><SimpleData name="role">`, as `ogr2ogr` writes them); a
//!   placemark without an `id` attribute is named by its `<name>`. Heights
//!   in coordinates are ignored; `.kmz` (zipped) is not read: unzip it.
//! - `.shp`: an ESRI Shapefile, with the `.dbf` beside it (attributes) and
//!   the `.prj` (its coordinate system), which must be geographic WGS 84
//!   ([`is_wgs84`]): a Shapefile in a projected system (UTM, Lambert) or
//!   without a `.prj` is refused, as its numbers are not longitudes and
//!   latitudes. Polygons (rings by orientation, as the format says: holes
//!   refused; several outer rings are one region per part), points,
//!   multipoints of one point. Attribute names are read in lower case, and
//!   `sensing_ra` (the ten characters a `.dbf` keeps of `sensing_range`) is
//!   `sensing_range`.
//! - `.csv` (fleet only): a header row, then one UAV per row: `id`, the
//!   longitude (`lon`, `longitude`, `lng` or `x`) and latitude (`lat`,
//!   `latitude` or `y`), and optionally `altitude`, `speed`,
//!   `sensing_range` and `role` (empty or `uav`); other columns are
//!   ignored. Comma-separated, or semicolon or tab when the header has no
//!   comma (spreadsheets in much of Europe).
//!
//! # Roles
//! Each feature's `role` attribute says what it is, as in a GeoJSON
//! scenario (`region`, `area`, `uav`). In a field file where *no* feature
//! has a `role`, every feature is a region (the usual export of a field
//! layer). Every feature of a fleet file is a UAV (a `role`, if given, must
//! be `uav`); the field's own UAVs, if any, come first.
//!
//! The frame, the checks and the messages are the GeoJSON scenario's:
//! features are named by file and place (`field.shp record 0 (region
//! "north")`, `fleet.csv line 4 (uav "u3")`; records and placemarks count
//! from 0, as GeoJSON's `features[0]` and OGR's feature ids do; CSV lines
//! from 1, as editors do).
//!
//! # Examples
//! ```
//! use cofre::plan::scenario::Loaded;
//! let dir = tempfile::tempdir().unwrap();
//! std::fs::write(dir.path().join("fleet.csv"), "id,lon,lat\nu1,10.005,50.005\n").unwrap();
//! std::fs::write(dir.path().join("field.kml"), r#"<kml xmlns="http://www.opengis.net/kml/2.2">
//!   <Placemark><name>north</name><Polygon><outerBoundaryIs><LinearRing><coordinates>
//!     10.0,50.0 10.01,50.0 10.01,50.01 10.0,50.01 10.0,50.0
//!   </coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark></kml>"#).unwrap();
//! let mission = dir.path().join("mission.json");
//! std::fs::write(&mission, r#"{"field": "field.kml", "fleet": "fleet.csv", "sensing_range": 100}"#).unwrap();
//! let scenario = Loaded::read(&mission).unwrap().validate_for_layout().unwrap();
//! assert_eq!(scenario.uavs()[0].id, "u1");
//! assert_eq!(scenario.file().region.as_ref().unwrap().id.as_deref(), Some("north"));
//! ```

use super::geojson::{
    Drawn, FEATURE_KEYS, GeoJsonError, ParameterProblem, Read, Role, read_feature,
    scenario_from_reads,
};
use crate::plan::input::{InputError, JsonError, into_text, read_bytes_at_most};
use geojson::{Feature, JsonObject, JsonValue};
use std::path::Path;

mod from_csv;
mod from_kml;
mod from_shapefile;

pub use from_shapefile::{is_wgs84, wgs84_problem};

/// Why a scenario that names a field is not a scenario.
#[derive(Debug, thiserror::Error)]
pub enum FieldError {
    /// Not a JSON object, or a key given twice.
    #[error("{0}")]
    Syntax(JsonError),
    /// `field` or `fleet` is not a path.
    #[error("field `{key}`: expected the path of a file, got {found}")]
    NotAPath {
        /// `field` or `fleet`.
        key: &'static str,
        /// What it holds, shown short.
        found: String,
    },
    /// A key the files give.
    #[error(
        "field `{0}`: given by the files named in `field` and `fleet` (features with \"role\": \"region\", \"area\" or \"uav\"), not here"
    )]
    FeatureKey(String),
    /// A parameter does not read.
    #[error("{0}")]
    Parameters(ParameterProblem),
    /// The scenario is larger than a scenario naming a field may be.
    #[error(
        "larger than {MAX_NAMING_BYTES} bytes: a scenario naming a field holds its parameters only"
    )]
    TooLarge,
    /// A file cannot be read.
    #[error("field `{key}`: {error}")]
    Read {
        /// `field` or `fleet`.
        key: &'static str,
        /// Why.
        error: InputError,
    },
    /// A name that is not a regular file (a folder, a device, a pipe).
    #[error("field `{key}`: {path}: {what}, not a file")]
    NotAFile {
        /// `field` or `fleet`.
        key: &'static str,
        /// The path read.
        path: String,
        /// What it is.
        what: &'static str,
    },
    /// A fleet file without a UAV.
    #[error("field `fleet`: {0}: holds no UAVs")]
    EmptyFleet(String),
    /// A file of a kind cofre does not read.
    #[error(
        "field `{key}`: {path}: not a file cofre reads as a {what} (give a .geojson, .kml or .shp{csv})",
        what = if *.key == "fleet" { "fleet" } else { "field" },
        csv = if *.key == "fleet" { ", or a .csv of id,lon,lat" } else { "" }
    )]
    Format {
        /// `field` or `fleet`.
        key: &'static str,
        /// The file, as the scenario names it.
        path: String,
    },
    /// A GeoJSON field with parameters of its own.
    #[error(
        "{0}: has a `cofre` member of its own: it is a scenario itself (use it in place of this file), not a field"
    )]
    OwnParameters(String),
    /// A file that does not read as its format.
    #[error("{path}: {message}")]
    Malformed {
        /// The file.
        path: String,
        /// What is wrong, with the place in the file when known.
        message: String,
    },
    /// A Shapefile without the part it needs beside it.
    #[error("{path}: no .{part} beside it ({why}); a Shapefile is the .shp with its .dbf and .prj")]
    MissingPart {
        /// The `.shp`.
        path: String,
        /// `dbf` or `prj`.
        part: &'static str,
        /// What that part holds.
        why: &'static str,
    },
    /// A Shapefile whose coordinates are not WGS 84 longitudes and
    /// latitudes.
    #[error(
        "{path}: the coordinate system is {found} ({why}), not WGS 84 longitude and latitude (EPSG:4326); reproject the layer (QGIS: Export > Save Features As, CRS EPSG:4326; or ogr2ogr -t_srs EPSG:4326)"
    )]
    Projection {
        /// The `.prj`.
        path: String,
        /// Its name for the system, shown short.
        found: String,
        /// What differs from WGS 84 ([`wgs84_problem`]).
        why: &'static str,
    },
    /// A feature of the fleet that is not a UAV.
    #[error("{feature}: property `role`: a fleet file holds UAVs only, got {found}")]
    FleetRole {
        /// The feature.
        feature: String,
        /// Its role.
        found: String,
    },
    /// A feature (or the set of them) is wrong, as in a GeoJSON scenario.
    #[error("{0}")]
    Features(GeoJsonError),
    /// The field has no region.
    #[error(
        "field `field`: {0}: no feature is a region (give features \"role\": \"region\", or no roles at all)"
    )]
    NoRegion(String),
}

/// The largest field or fleet file read, 128 MiB: a polygon's corners and a
/// fleet's points take about ten times their text in memory while read,
/// and a million UAVs are 40 MB of CSV.
pub const MAX_FIELD_BYTES: u64 = 128 << 20;

/// The largest scenario naming a field, 1 MiB (it holds parameters only):
/// small enough that the command line reads every input scenario to learn
/// the files it names, which it must never overwrite ([`files_named_by`]).
pub const MAX_NAMING_BYTES: u64 = 1 << 20;

/// The largest `.prj` read, 64 KiB (a coordinate system's text is a few
/// hundred bytes).
pub const MAX_PRJ_BYTES: u64 = 64 << 10;

/// True when `text` is a scenario that names a field: a JSON object with a
/// top-level key `field` (or `fleet`, to be refused without a `field`).
/// Reads the text up to its end or its first syntax error, building
/// nothing.
///
/// # Examples
/// ```
/// use cofre::plan::scenario::field::names_a_field;
/// assert!(names_a_field(r#"{"field": "f.kml", "sensing_range": 90}"#));
/// assert!(!names_a_field(r#"{"region": {"width": 1, "height": 1}}"#));
/// ```
pub fn names_a_field(text: &str) -> bool {
    // The top-level keys as they are read (values skipped), kept even when
    // the text fails further on: a mission with a syntax error is still a
    // mission, and its own reader names the error; a key given twice still
    // names a field, to be refused as such.
    use serde::de::{Deserializer, IgnoredAny, MapAccess, Visitor};
    struct Keys<'a>(&'a mut bool);
    impl<'de> Visitor<'de> for Keys<'_> {
        type Value = ();
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("an object")
        }
        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
            while let Some(key) = map.next_key::<std::borrow::Cow<'de, str>>()? {
                if key == "field" || key == "fleet" {
                    *self.0 = true;
                }
                map.next_value::<IgnoredAny>()?;
            }
            Ok(())
        }
    }
    let mut named = false;
    let _ = serde_json::Deserializer::from_str(text).deserialize_map(Keys(&mut named));
    named
}

/// The files a scenario at `path` names, when it names a field: the field,
/// the fleet and, for a Shapefile, its `.dbf`, `.prj`, `.shx` and `.cpg`
/// (in either case of extension), as they would be read; empty for any
/// other file, or one that is not a regular file of at most
/// [`MAX_NAMING_BYTES`]. For the command line's list of inputs it must not
/// overwrite.
///
/// # Examples
/// ```
/// use cofre::plan::scenario::field::files_named_by;
/// let dir = tempfile::tempdir().unwrap();
/// let m = dir.path().join("m.json");
/// std::fs::write(&m, r#"{"field": "f.shp", "fleet": "u.csv", "sensing_range": 9}"#).unwrap();
/// let files = files_named_by(&m);
/// assert!(files.contains(&dir.path().join("u.csv")));
/// assert!(files.contains(&dir.path().join("f.dbf")));
/// assert!(files_named_by(&dir.path().join("u.csv")).is_empty());
/// ```
pub fn files_named_by(path: &Path) -> Vec<std::path::PathBuf> {
    let small = std::fs::metadata(path).is_ok_and(|m| m.is_file() && m.len() <= MAX_NAMING_BYTES);
    let Some(text) = small
        .then(|| crate::plan::input::read_bytes_at_most(path, MAX_NAMING_BYTES).ok())
        .flatten()
        .and_then(|b| String::from_utf8(b).ok())
    else {
        return Vec::new();
    };
    // A scenario that does not parse is refused before anything is written.
    let Ok(keys) = serde_json::from_str::<std::collections::HashMap<String, JsonValue>>(&text)
    else {
        return Vec::new();
    };
    let folder = path.parent().unwrap_or(Path::new(""));
    let mut files = Vec::new();
    for key in ["field", "fleet"] {
        if let Some(JsonValue::String(name)) = keys.get(key) {
            let file = folder.join(name);
            // The parts beside the name, and beside the file it links to.
            let real = std::fs::canonicalize(&file).ok();
            for base in std::iter::once(&file).chain(real.as_ref()) {
                for part in ["dbf", "prj", "shx", "cpg"] {
                    for e in [part.to_string(), part.to_ascii_uppercase()] {
                        files.push(base.with_extension(e));
                    }
                }
            }
            files.push(file);
        }
    }
    files
}

/// A feature of a source file with the name messages give it.
pub(super) type Labelled = (String, Feature);

/// The scenario a text naming a field gives (see the module docs), its
/// relative paths read from `folder`; not yet validated.
///
/// # Errors
/// The first [`FieldError`].
pub(super) fn scenario_from_field(text: &str, folder: &Path) -> Result<Drawn, FieldError> {
    if text.len() as u64 > MAX_NAMING_BYTES {
        return Err(FieldError::TooLarge);
    }
    crate::plan::input::no_duplicate_keys(text).map_err(FieldError::Syntax)?;
    let mut parameters: JsonObject =
        crate::plan::input::parse_json(text).map_err(FieldError::Syntax)?;
    let mut path_of = |key: &'static str| -> Result<Option<String>, FieldError> {
        match parameters.remove(key) {
            None => Ok(None),
            Some(JsonValue::String(s)) if !s.is_empty() => Ok(Some(s)),
            Some(v) => Err(FieldError::NotAPath {
                key,
                found: short(&v.to_string()),
            }),
        }
    };
    let field = path_of("field")?.ok_or(FieldError::NotAPath {
        key: "field",
        found: "nothing".into(),
    })?;
    let fleet = path_of("fleet")?;
    if let Some(key) = FEATURE_KEYS.iter().find(|k| parameters.contains_key(**k)) {
        return Err(FieldError::FeatureKey(key.to_string()));
    }

    let features = read_source("field", &field, &folder.join(&field))?;
    let any_role = features
        .iter()
        .any(|(_, f)| !matches!(f.property("role"), None | Some(JsonValue::Null)));
    let default_role = (!any_role).then_some(Role::Region);
    let mut read: Vec<Read> = Vec::new();
    for (label, feature) in &features {
        read.extend(read_feature(label, feature, default_role).map_err(FieldError::Features)?);
    }
    drop(features);
    if !read.iter().any(|r| r.role == Role::Region) {
        return Err(FieldError::NoRegion(field));
    }
    if let Some(fleet) = fleet {
        let features = read_source("fleet", &fleet, &folder.join(&fleet))?;
        if features.is_empty() {
            return Err(FieldError::EmptyFleet(fleet));
        }
        for (label, feature) in features {
            match feature.property("role") {
                None | Some(JsonValue::Null) => {}
                Some(JsonValue::String(s)) if s == "uav" => {}
                Some(v) => {
                    return Err(FieldError::FleetRole {
                        feature: label,
                        found: short(&v.to_string()),
                    });
                }
            }
            read.extend(
                read_feature(&label, &feature, Some(Role::Uav)).map_err(FieldError::Features)?,
            );
        }
    }
    scenario_from_reads(parameters, read).map_err(|e| match e {
        GeoJsonError::Parameters(p) => FieldError::Parameters(mission_keys(p)),
        e => FieldError::Features(e),
    })
}

/// An unknown key's message with the keys a scenario naming a field takes:
/// serde lists the JSON scenario's, `region` and `uavs` among them (refused
/// here) and not `field` or `fleet`.
fn mission_keys(problem: ParameterProblem) -> ParameterProblem {
    let ParameterProblem::Json(JsonError { field, message }) = &problem else {
        return problem;
    };
    let Some((head, list)) = message.split_once(", expected one of ") else {
        return problem;
    };
    if !head.starts_with("unknown field") {
        return problem;
    }
    let mut keys = vec!["`field`".to_string(), "`fleet`".to_string()];
    keys.extend(
        list.split(", ")
            .map(|k| k.split(" at line").next().unwrap_or(k).trim().to_string())
            .filter(|k| !FEATURE_KEYS.iter().any(|f| *k == format!("`{f}`"))),
    );
    ParameterProblem::Json(JsonError {
        field: field.clone(),
        message: format!("{head}, expected one of {}", keys.join(", ")),
    })
}

/// The features of one file (`key` says which: `field` or `fleet`), named
/// as `shown` (the path as the scenario writes it) and read from `path`.
fn read_source(key: &'static str, shown: &str, path: &Path) -> Result<Vec<Labelled>, FieldError> {
    let mut features = read_format(key, shown, path)?;
    // Role values in any case, as a GIS user types them (`Region`, `UAV`).
    for (_, f) in &mut features {
        if let Some(JsonValue::String(role)) = f.properties.as_mut().and_then(|p| p.get_mut("role"))
        {
            *role = role.to_lowercase();
        }
    }
    Ok(features)
}

/// [`read_source`] by format.
fn read_format(key: &'static str, shown: &str, path: &Path) -> Result<Vec<Labelled>, FieldError> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let text = || -> Result<String, FieldError> {
        into_text(path, read_part(key, path, MAX_FIELD_BYTES)?)
            .map_err(|error| FieldError::Read { key, error })
    };
    match extension.as_deref() {
        Some("geojson" | "json") => geojson_features(shown, &text()?),
        Some("kml") => from_kml::features(shown, &text()?),
        Some("shp") => from_shapefile::features(key, shown, path),
        Some("csv") if key == "fleet" => from_csv::features(shown, &text()?),
        _ => Err(FieldError::Format {
            key,
            path: shown.to_string(),
        }),
    }
}

/// The bytes of a file named by `key`, at most `limit` of them: a regular
/// file only (a pipe would block, a device never end), read under the
/// limit (checked first, and again while reading).
fn read_part(key: &'static str, path: &Path, limit: u64) -> Result<Vec<u8>, FieldError> {
    let shown = || path.display().to_string();
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => {}
        Ok(m) => {
            return Err(FieldError::NotAFile {
                key,
                path: shown(),
                what: if m.is_dir() {
                    "a folder"
                } else {
                    "a device, a pipe or a socket"
                },
            });
        }
        Err(error) => {
            return Err(FieldError::Read {
                key,
                error: InputError::Io {
                    path: shown(),
                    error,
                },
            });
        }
    }
    read_bytes_at_most(path, limit).map_err(|error| FieldError::Read { key, error })
}

/// The features of a GeoJSON FeatureCollection without parameters.
fn geojson_features(shown: &str, text: &str) -> Result<Vec<Labelled>, FieldError> {
    let syntax = |e: JsonError| FieldError::Malformed {
        path: shown.to_string(),
        message: format!(
            "not a GeoJSON FeatureCollection: {}",
            short_message(&e.to_string())
        ),
    };
    crate::plan::input::no_duplicate_keys(text).map_err(syntax)?;
    let collection: geojson::FeatureCollection =
        crate::plan::input::parse_json(text).map_err(syntax)?;
    if collection
        .foreign_members
        .as_ref()
        .is_some_and(|m| m.contains_key("cofre"))
    {
        return Err(FieldError::OwnParameters(shown.to_string()));
    }
    collection
        .features
        .into_iter()
        .enumerate()
        .map(|(i, mut f)| {
            let label = format!("{shown} features[{i}]");
            // Names in lower case, as the Shapefile and KML readers take
            // them (a GIS may write `Role` or `ROLE`).
            if let Some(properties) = f.properties.take() {
                let mut lower = JsonObject::new();
                for (name, value) in properties {
                    let name = name.to_lowercase();
                    if lower.insert(name.clone(), value).is_some() {
                        return Err(FieldError::Malformed {
                            path: shown.to_string(),
                            message: format!(
                                "features[{i}]: property `{}` given twice (names are read in any case)",
                                short(&name)
                            ),
                        });
                    }
                }
                f.properties = Some(lower);
            }
            Ok((label, f))
        })
        .collect()
}

/// A value shown in a message: one line, at most 60 characters.
fn short(s: &str) -> String {
    let line: String = s.chars().filter(|c| !c.is_control()).collect();
    if line.chars().count() > 60 {
        let head: String = line.chars().take(60).collect();
        format!("{head}…")
    } else {
        line
    }
}

/// A library's message shown in ours: one line, at most 200 characters.
fn short_message(s: &str) -> String {
    let line: String = s
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    if line.chars().count() > 200 {
        let head: String = line.chars().take(200).collect();
        format!("{head}…")
    } else {
        line
    }
}

/// A property value for an attribute read as text (KML, CSV): a number
/// for the numeric properties when it reads as a finite one, else the
/// text (so that the reader's message shows it).
fn typed_value(name: &str, text: &str) -> JsonValue {
    let text = text.trim();
    if matches!(name, "altitude" | "speed" | "sensing_range")
        && let Some(n) = text
            .parse::<f64>()
            .ok()
            .and_then(serde_json::Number::from_f64)
    {
        return JsonValue::Number(n);
    }
    JsonValue::String(text.to_string())
}

#[cfg(test)]
mod tests;
