//! ESRI Shapefile records as GeoJSON features (see [`super`] for what is
//! read).
//!
//! The three parts are read whole (regular files only, under
//! [`super::MAX_FIELD_BYTES`], the `.prj` under [`super::MAX_PRJ_BYTES`])
//! and parsed from memory by the `shapefile` and `dbase` crates, whose
//! counts read from the file are reserved fallibly; the `.shx` index is not
//! needed (records are read in order), and the `.shp` and the `.dbf` must
//! hold as many records as each other. The `.dbf`'s text is decoded in the
//! code page its `.cpg` names, else its code page mark (`dbf_encoding`;
//! none given is UTF-8).

use super::{FieldError, Labelled, MAX_FIELD_BYTES, MAX_PRJ_BYTES, read_part, short_message};
use geojson::{Feature, Geometry, GeometryValue, JsonObject, JsonValue, Position};
use shapefile::dbase::FieldValue;
use shapefile::{PolygonRing, Shape};
use std::io::Cursor;
use std::path::{Path, PathBuf};

/// The records of the Shapefile at `path` (shown as `shown`, named by
/// `key`), named `{shown} record {i}`.
pub(super) fn features(
    key: &'static str,
    shown: &str,
    path: &Path,
) -> Result<Vec<Labelled>, FieldError> {
    let malformed = |file: &Path, what: String| FieldError::Malformed {
        path: file.display().to_string(),
        message: format!("not a Shapefile's {what}"),
    };
    let shp = read_part(key, path, MAX_FIELD_BYTES)?;
    let part = |extension: &'static str, why: &'static str| -> Result<PathBuf, FieldError> {
        // `field.shp` beside `field.dbf`, or `FIELD.SHP` beside `FIELD.DBF`.
        [extension.to_string(), extension.to_ascii_uppercase()]
            .iter()
            .map(|e| path.with_extension(e))
            .find(|p| p.exists())
            .ok_or(FieldError::MissingPart {
                path: shown.to_string(),
                part: extension,
                why,
            })
    };
    let prj_path = part("prj", "its coordinate system")?;
    let prj = read_part(key, &prj_path, MAX_PRJ_BYTES)?;
    let prj = String::from_utf8_lossy(&prj);
    if let Some(why) = wgs84_problem(&prj) {
        return Err(FieldError::Projection {
            path: prj_path.display().to_string(),
            found: system_name(&prj),
            why,
        });
    }
    let dbf_path = part("dbf", "its attributes")?;
    let dbf = read_part(key, &dbf_path, MAX_FIELD_BYTES)?;
    let mut shapes = shapefile::ShapeReader::new(Cursor::new(shp)).map_err(|e| {
        malformed(
            path,
            format!(".shp header: {}", short_message(&e.to_string())),
        )
    })?;
    let shapes: Vec<Shape> = shapes
        .iter_shapes()
        .enumerate()
        .map(|(i, r)| {
            r.map_err(|e| {
                malformed(
                    path,
                    format!("record {i}: {}", short_message(&e.to_string())),
                )
            })
        })
        .collect::<Result<_, _>>()?;
    let cpg = match part("cpg", "") {
        Ok(p) => Some((read_part(key, &p, MAX_PRJ_BYTES)?, p)),
        Err(_) => None,
    };
    let encoding = dbf_encoding(&dbf, cpg.as_ref().map(|(b, _)| b.as_slice())).map_err(|why| {
        FieldError::Malformed {
            path: cpg
                .as_ref()
                .map_or(dbf_path.display().to_string(), |(_, p)| {
                    p.display().to_string()
                }),
            message: why,
        }
    })?;
    let builder = match encoding {
        Some(e) if e == encoding_rs::UTF_8 => shapefile::dbase::ReaderBuilder::new()
            .with_encoding(shapefile::dbase::encoding::Unicode),
        Some(e) => shapefile::dbase::ReaderBuilder::new()
            .with_encoding(shapefile::dbase::encoding::EncodingRs::from(e)),
        None => shapefile::dbase::ReaderBuilder::new(),
    };
    let mut table = builder.build(Cursor::new(dbf)).map_err(|e| match e.kind() {
        shapefile::dbase::ErrorKind::UnsupportedCodePage(mark) => FieldError::Malformed {
            path: dbf_path.display().to_string(),
            message: format!(
                "its code page mark ({mark:?}) names a code page cofre does not read; give a .cpg beside it naming the code page (UTF-8, if the text is UTF-8)"
            ),
        },
        _ => malformed(&dbf_path, format!(".dbf header: {}", short_message(&e.to_string()))),
    })?;
    let records: Vec<shapefile::dbase::Record> = table
        .iter_records()
        .enumerate()
        .map(|(i, r)| {
            r.map_err(|e| {
                malformed(
                    &dbf_path,
                    format!(".dbf record {i}: {}", short_message(&e.to_string())),
                )
            })
        })
        .collect::<Result<_, _>>()?;
    if shapes.len() != records.len() {
        // Zipped, the longer one's tail would be dropped unseen.
        let written = table.header().num_records as usize;
        let deleted = if written > records.len() {
            format!(
                ", {} more marked deleted (pack the table: QGIS's Save As, or ogr2ogr, writes it without them)",
                written - records.len()
            )
        } else {
            String::new()
        };
        return Err(FieldError::Malformed {
            path: shown.to_string(),
            message: format!(
                "{} shape(s) in the .shp but {} record(s) in its .dbf ({}){deleted}; a Shapefile has one record per shape",
                shapes.len(),
                records.len(),
                dbf_path.display()
            ),
        });
    }
    let mut out = Vec::new();
    for (i, (shape, record)) in shapes.into_iter().zip(records).enumerate() {
        let geometry = geometry(shape).map_err(|m| FieldError::Malformed {
            path: shown.to_string(),
            message: format!("record {i}: {m}"),
        })?;
        let mut properties = JsonObject::new();
        for (name, value) in record {
            let name = match name.trim().to_ascii_lowercase() {
                // A .dbf keeps ten characters of a name.
                n if n == "sensing_ra" => "sensing_range".to_string(),
                n => n,
            };
            let exact = match (&value, name.as_str()) {
                // An id must read back as written: a number beyond 2^53 (or
                // with a fraction) does not, through the .dbf's f64.
                (FieldValue::Numeric(Some(f)) | FieldValue::Double(f), "id")
                    if f.fract() != 0.0 || f.abs() >= 9.0e15 =>
                {
                    Err(format!(
                        "record {i}: the numeric `id` {f} cannot be read exactly; store ids as text"
                    ))
                }
                _ => Ok(()),
            };
            exact.map_err(|message| FieldError::Malformed {
                path: shown.to_string(),
                message,
            })?;
            if properties.insert(name.clone(), json_value(value)).is_some() {
                return Err(FieldError::Malformed {
                    path: dbf_path.display().to_string(),
                    message: format!(
                        "columns `{}` given twice (names are read in any case)",
                        super::short(&name)
                    ),
                });
            }
        }
        out.push((
            format!("{shown} record {i}"),
            Feature {
                geometry: geometry.map(Geometry::new),
                properties: Some(properties),
                ..Feature::default()
            },
        ));
    }
    Ok(out)
}

/// The code page a `.dbf`'s text is in: the one its `.cpg` names (`UTF-8`,
/// `1252`, `ISO-8859-1`, …, as GIS tools write it), else by its code page
/// mark: none (`0`) is UTF-8 (decoded strictly: bytes that are not UTF-8
/// are refused rather than replaced), `0x57` (ESRI's "ANSI") Windows-1252
/// as GDAL reads it, and any other mark is left to `dbase` (`None`; a mark
/// it does not know is refused when the table is opened). A `.cpg` naming
/// an unknown code page, or one that is not ASCII-compatible (UTF-16,
/// which would read every attribute name as something else), is refused.
fn dbf_encoding(
    dbf: &[u8],
    cpg: Option<&[u8]>,
) -> Result<Option<&'static encoding_rs::Encoding>, String> {
    if let Some(label) = cpg.map(String::from_utf8_lossy) {
        let label = label.trim();
        if !label.is_empty() {
            let found = match label.parse::<u16>() {
                Ok(n) => codepage::to_encoding_no_replacement(n),
                Err(_) => encoding_rs::Encoding::for_label_no_replacement(label.as_bytes()),
            };
            return match found {
                Some(e) if e.is_ascii_compatible() => Ok(Some(e)),
                Some(e) => Err(format!(
                    "the .cpg names {}, which is not ASCII-compatible: a .dbf's names and values are written in an ASCII-compatible code page (UTF-8, 1252, …)",
                    e.name()
                )),
                None => Err(format!(
                    "the .cpg names the code page \"{}\", which cofre does not know (give UTF-8, or a Windows or ISO code page)",
                    super::short(label)
                )),
            };
        }
    }
    Ok(match dbf.get(29) {
        Some(0) | None => Some(encoding_rs::UTF_8),
        Some(0x57) => Some(encoding_rs::WINDOWS_1252),
        Some(_) => None,
    })
}

/// An attribute as JSON: numbers as numbers (whole ones as integers, so
/// that a numeric `id` of 7 reads `"7"`), text as text, empty as null.
fn json_value(value: FieldValue) -> JsonValue {
    let number = |f: f64| {
        if f.fract() == 0.0 && f.abs() < 9.0e15 {
            JsonValue::from(f as i64)
        } else {
            serde_json::Number::from_f64(f).map_or(JsonValue::Null, JsonValue::Number)
        }
    };
    match value {
        FieldValue::Character(Some(s)) | FieldValue::Memo(s) => JsonValue::String(s),
        FieldValue::Numeric(Some(f)) | FieldValue::Double(f) | FieldValue::Currency(f) => number(f),
        FieldValue::Float(Some(f)) => number(f64::from(f)),
        FieldValue::Integer(i) => JsonValue::from(i),
        FieldValue::Logical(Some(b)) => JsonValue::Bool(b),
        FieldValue::Date(Some(d)) => {
            JsonValue::String(format!("{:04}-{:02}-{:02}", d.year(), d.month(), d.day()))
        }
        FieldValue::DateTime(_) => JsonValue::String("a date and time".into()),
        _ => JsonValue::Null,
    }
}

/// A shape as GeoJSON's (`None` for the null shape); the reader judges
/// whether its kind suits the role.
pub(super) fn geometry(shape: Shape) -> Result<Option<GeometryValue>, String> {
    fn xy<P: shapefile::record::traits::HasXY>(p: &P) -> Position {
        vec![p.x(), p.y()].into()
    }
    fn polygon<P: shapefile::record::traits::HasXY>(rings: &[PolygonRing<P>]) -> GeometryValue {
        // The format winds outer rings clockwise; read reversed, they run
        // counter-clockwise from the same first corner, as RFC 7946 (and
        // cofre's own GeoJSON) writes them: a field exported from a
        // GeoJSON scenario reads back corner for corner.
        let line = |r: &PolygonRing<P>| -> Vec<Position> {
            // Reversed from the same first corner, closed or not.
            let p: Vec<Position> = r.points().iter().map(xy).collect();
            if p.len() > 1 && p.first() == p.last() {
                p.into_iter().rev().collect()
            } else {
                p.iter()
                    .take(1)
                    .chain(p.iter().skip(1).rev())
                    .cloned()
                    .collect()
            }
        };
        let mut outers: Vec<Vec<Vec<Position>>> = rings
            .iter()
            .filter(|r| matches!(r, PolygonRing::Outer(_)))
            .map(|r| vec![line(r)])
            .collect();
        let inners: Vec<Vec<Position>> = rings
            .iter()
            .filter(|r| matches!(r, PolygonRing::Inner(_)))
            .map(line)
            .collect();
        if outers.is_empty() {
            // Every ring wound as a hole: a writer that ignored the
            // format's orientation; each ring is then a part.
            outers = inners.into_iter().map(|r| vec![r]).collect();
        } else {
            // A hole goes with the first part whose box holds its first
            // corner: enough to refuse it, naming the part.
            for hole in inners {
                let k = hole
                    .first()
                    .and_then(|p| outers.iter().position(|o| in_box(&o[0], p)))
                    .unwrap_or(0);
                outers[k].push(hole);
            }
        }
        if outers.len() == 1 {
            GeometryValue::Polygon {
                coordinates: outers.pop().expect("one part"),
            }
        } else {
            GeometryValue::MultiPolygon {
                coordinates: outers,
            }
        }
    }
    fn points<P: shapefile::record::traits::HasXY>(points: &[P]) -> GeometryValue {
        GeometryValue::MultiPoint {
            coordinates: points.iter().map(xy).collect(),
        }
    }
    fn line<P: shapefile::record::traits::HasXY>(parts: &[Vec<P>]) -> GeometryValue {
        GeometryValue::MultiLineString {
            coordinates: parts.iter().map(|p| p.iter().map(xy).collect()).collect(),
        }
    }
    Ok(Some(match shape {
        Shape::NullShape => return Ok(None),
        Shape::Point(p) => GeometryValue::Point {
            coordinates: xy(&p),
        },
        Shape::PointM(p) => GeometryValue::Point {
            coordinates: xy(&p),
        },
        Shape::PointZ(p) => GeometryValue::Point {
            coordinates: xy(&p),
        },
        Shape::Multipoint(m) => points(m.points()),
        Shape::MultipointM(m) => points(m.points()),
        Shape::MultipointZ(m) => points(m.points()),
        Shape::Polygon(p) => polygon(p.rings()),
        Shape::PolygonM(p) => polygon(p.rings()),
        Shape::PolygonZ(p) => polygon(p.rings()),
        Shape::Polyline(l) => line(l.parts()),
        Shape::PolylineM(l) => line(l.parts()),
        Shape::PolylineZ(l) => line(l.parts()),
        Shape::Multipatch(_) => return Err("a Multipatch shape (3-D surfaces)".into()),
    }))
}

/// True when `corner` lies in the bounding box of `ring`.
fn in_box(ring: &[Position], corner: &Position) -> bool {
    let (x, y) = (corner.as_slice()[0], corner.as_slice()[1]);
    let xs = ring.iter().map(|p| p.as_slice()[0]);
    let ys = ring.iter().map(|p| p.as_slice()[1]);
    let (lo_x, hi_x) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let (lo_y, hi_y) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    (lo_x..=hi_x).contains(&x) && (lo_y..=hi_y).contains(&y)
}

/// True when a `.prj`'s well-known text is geographic WGS 84 in degrees
/// from Greenwich: it starts with `GEOGCS[` (WKT 1, OGC's and ESRI's
/// dialects) or `GEOGCRS[`/`GEODCRS[` (WKT 2), its datum (or datum
/// ensemble) is WGS 84 by any of its usual names (`WGS_1984`,
/// `D_WGS_1984`, `WGS 84`, `World Geodetic System 1984`, with or without
/// `ensemble`), its prime meridian is Greenwich and its angle unit the
/// degree. A projected system (`PROJCS[`, UTM, Lambert) or another datum
/// is not.
///
/// # Examples
/// ```
/// use cofre::plan::scenario::field::is_wgs84;
/// // What GDAL writes for EPSG:4326.
/// assert!(is_wgs84(r#"GEOGCS["GCS_WGS_1984",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137.0,298.257223563]],PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]]"#));
/// assert!(!is_wgs84(r#"PROJCS["WGS_1984_UTM_Zone_31N",GEOGCS["GCS_WGS_1984",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137.0,298.257223563]],PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]],PROJECTION["Transverse_Mercator"],UNIT["Meter",1.0]]"#));
/// assert!(!is_wgs84(r#"GEOGCS["GCS_ETRS_1989",DATUM["D_ETRS_1989",SPHEROID["GRS_1980",6378137.0,298.257222101]],PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]]"#));
/// ```
pub fn is_wgs84(wkt: &str) -> bool {
    wgs84_problem(wkt).is_none()
}

/// What keeps a `.prj`'s well-known text from being geographic WGS 84 in
/// degrees ([`is_wgs84`]), or `None` when it is.
///
/// # Examples
/// ```
/// use cofre::plan::scenario::field::wgs84_problem;
/// let paris = r#"GEOGCS["x",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137.0,298.257223563]],PRIMEM["Paris",2.337229167],UNIT["Degree",0.0174532925199433]]"#;
/// assert_eq!(wgs84_problem(paris), Some("its prime meridian is not Greenwich"));
/// ```
pub fn wgs84_problem(wkt: &str) -> Option<&'static str> {
    let upper = wkt.trim().to_ascii_uppercase();
    if ["PROJCS[", "PROJCRS["].iter().any(|k| upper.starts_with(k)) {
        return Some("a projected system: its numbers are metres or feet, not degrees");
    }
    if !["GEOGCS[", "GEOGCRS[", "GEODCRS["]
        .iter()
        .any(|k| upper.starts_with(k))
    {
        return Some("not a geographic system's well-known text");
    }
    // The first quoted name after a keyword, letters and digits only.
    let name_after = |keyword: &str| -> Option<String> {
        let rest = &upper[upper.find(keyword)? + keyword.len()..];
        let rest = rest.trim_start().strip_prefix('"')?;
        let name = &rest[..rest.find('"')?];
        Some(name.chars().filter(char::is_ascii_alphanumeric).collect())
    };
    let datum = name_after("DATUM[").or_else(|| name_after("ENSEMBLE["));
    let wgs84 = datum.is_some_and(|d| {
        matches!(
            d.as_str(),
            "WGS84"
                | "WGS1984"
                | "DWGS1984"
                | "WORLDGEODETICSYSTEM1984"
                | "WORLDGEODETICSYSTEM1984ENSEMBLE"
        )
    });
    if !wgs84 {
        return Some("its datum is not WGS 84");
    }
    if name_after("PRIMEM[").is_some_and(|p| p != "GREENWICH") {
        return Some("its prime meridian is not Greenwich");
    }
    let degree = name_after("UNIT[")
        .or_else(|| name_after("ANGLEUNIT["))
        .is_some_and(|u| u == "DEGREE");
    if !degree {
        return Some("its angle unit is not the degree");
    }
    None
}

/// The name a `.prj` gives its system (its first quoted string), shown
/// short, for the message that refuses it.
fn system_name(wkt: &str) -> String {
    let name = wkt
        .split('"')
        .nth(1)
        .filter(|n| !n.trim().is_empty())
        .map(|n| format!("\"{}\"", super::short(n)));
    match name {
        Some(n) => n,
        None if wkt.trim().is_empty() => "not given (the .prj is empty)".into(),
        None => format!("unreadable ({})", super::short(wkt.trim())),
    }
}
