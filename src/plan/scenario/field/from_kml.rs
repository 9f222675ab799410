//! KML placemarks as GeoJSON features (see [`super`] for what is read).
//!
//! The `kml` crate reads nested elements by recursion (a hostile file of a
//! million nested tags would overflow the stack), waits forever for the end
//! of an element a file cut short never closes, and keeps the last of two
//! geometries where one is expected: the text is first scanned by
//! `quick-xml` without building anything, and refused in those cases
//! (`scan`).

use super::{FieldError, Labelled, typed_value};
use geojson::{Feature, Geometry, GeometryValue, JsonObject, JsonValue, Position};
use kml::Kml;
use kml::types::{Coord, Element, Geometry as KmlGeometry, Placemark};

/// The deepest nesting of elements read; real files nest a handful
/// (`kml/Document/Folder/Placemark/Polygon/outerBoundaryIs/LinearRing/coordinates`
/// is eight).
pub(super) const MAX_DEPTH: usize = 64;

/// The placemarks of a KML document, named `{shown} placemark {i}`.
pub(super) fn features(shown: &str, text: &str) -> Result<Vec<Labelled>, FieldError> {
    let fail = |message: String| FieldError::Malformed {
        path: shown.to_string(),
        message,
    };
    let text = scan(text).map_err(fail)?;
    let root: Kml<f64> = kml::KmlReader::<_, f64>::from_string(&text)
        .read()
        .map_err(|e| fail(format!("not KML: {}", super::short_message(&e.to_string()))))?;
    let mut placemarks = Vec::new();
    collect(&root, &mut placemarks);
    placemarks
        .into_iter()
        .enumerate()
        .map(|(i, p)| {
            let label = format!("{shown} placemark {i}");
            let geometry = p
                .geometry
                .as_ref()
                .map(|g| geometry(g).map_err(|m| fail(format!("placemark {i}: {m}"))))
                .transpose()?;
            let mut properties = properties(p).map_err(|m| fail(format!("placemark {i}: {m}")))?;
            if !properties.contains_key("id")
                && let Some(name) = p.name.as_deref().map(str::trim).filter(|n| !n.is_empty())
            {
                properties.insert("id".into(), name.into());
            }
            let feature = Feature {
                geometry: geometry.map(Geometry::new),
                properties: Some(properties),
                ..Feature::default()
            };
            Ok((label, feature))
        })
        .collect()
}

/// The geometry elements a placemark may hold one of.
const GEOMETRIES: [&str; 8] = [
    "Point",
    "LineString",
    "LinearRing",
    "Polygon",
    "MultiGeometry",
    "Model",
    "Track",
    "MultiTrack",
];

/// Scans the text once before the `kml` crate reads it, refusing (with the
/// byte it fails at) what that crate would loop on, overflow on, or read
/// silently wrong: XML that is not well-formed or ends inside an element
/// (the crate waits for the end forever), elements nested deeper than
/// [`MAX_DEPTH`] (it recurses), and a placemark of two geometries, a
/// polygon of two outer boundaries or a geometry of two `coordinates`
/// (it keeps the last). Returns the text the crate reads: the same
/// elements, with comments, processing instructions and the document type
/// dropped and CDATA sections written as escaped text (the crate stops at
/// a comment inside `coordinates` and drops CDATA inside `SimpleData`).
fn scan(text: &str) -> Result<String, String> {
    use quick_xml::events::{BytesText, Event};
    let mut reader = quick_xml::Reader::from_str(text);
    let mut writer = quick_xml::Writer::new(Vec::with_capacity(text.len()));
    // Open elements: each one's local name and its children's names that
    // may come once.
    let mut open: Vec<(String, Vec<&'static str>)> = Vec::new();
    let once = |parent: &str, child: &str| -> Option<&'static str> {
        match parent {
            "Placemark" => GEOMETRIES.contains(&child).then_some("geometry"),
            "Polygon" => (child == "outerBoundaryIs").then_some("outerBoundaryIs"),
            "Point" | "LineString" | "LinearRing" => {
                (child == "coordinates").then_some("coordinates")
            }
            _ => None,
        }
    };
    let written = |e: std::io::Error| format!("cannot rewrite the XML: {e}");
    loop {
        let at = reader.buffer_position();
        let event = reader.read_event().map_err(|e| {
            format!(
                "not well-formed XML at byte {}: {}",
                reader.error_position(),
                super::short_message(&e.to_string())
            )
        })?;
        let (name, empty) = match &event {
            Event::Start(e) => (e.local_name(), false),
            Event::Empty(e) => (e.local_name(), true),
            Event::End(_) => {
                open.pop();
                writer.write_event(event).map_err(written)?;
                continue;
            }
            Event::Eof => {
                return match open.last() {
                    None => String::from_utf8(writer.into_inner())
                        .map_err(|_| "not UTF-8 after rewriting".to_string()),
                    Some((name, _)) => Err(format!(
                        "the file ends inside <{}> (cut short?)",
                        super::short(name)
                    )),
                };
            }
            Event::Comment(_) | Event::PI(_) | Event::DocType(_) => continue,
            Event::CData(c) => {
                let text: BytesText<'_> = c
                    .clone()
                    .escape()
                    .map_err(|e| format!("byte {at}: a CDATA section: {e}"))?;
                writer.write_event(Event::Text(text)).map_err(written)?;
                continue;
            }
            _ => {
                writer.write_event(event).map_err(written)?;
                continue;
            }
        };
        let name = String::from_utf8_lossy(name.as_ref()).into_owned();
        if let Some((parent, seen)) = open.last_mut()
            && let Some(kind) = once(parent, &name)
        {
            if seen.contains(&kind) {
                return Err(format!(
                    "byte {at}: a <{parent}> with a second {kind} (<{}>); give one",
                    super::short(&name)
                ));
            }
            seen.push(kind);
        }
        if !empty {
            if open.len() >= MAX_DEPTH {
                return Err(format!(
                    "elements nest deeper than {MAX_DEPTH} levels (byte {at})"
                ));
            }
            open.push((name, Vec::new()));
        }
        writer.write_event(event).map_err(written)?;
    }
}

/// Every placemark, in document order.
fn collect<'a>(kml: &'a Kml<f64>, out: &mut Vec<&'a Placemark<f64>>) {
    match kml {
        Kml::KmlDocument(d) => d.elements.iter().for_each(|e| collect(e, out)),
        Kml::Document { elements, .. } => elements.iter().for_each(|e| collect(e, out)),
        Kml::Folder(f) => f.elements.iter().for_each(|e| collect(e, out)),
        Kml::Placemark(p) => out.push(p),
        _ => {}
    }
}

/// `[longitude, latitude]` of a coordinate (a height is dropped).
fn position(c: &Coord<f64>) -> Position {
    vec![c.x, c.y].into()
}

/// A placemark's geometry as GeoJSON's; the reader judges whether its
/// kind suits the role.
fn geometry(g: &KmlGeometry<f64>) -> Result<GeometryValue, String> {
    let ring = |coords: &[Coord<f64>]| -> Vec<Position> { coords.iter().map(position).collect() };
    Ok(match g {
        KmlGeometry::Point(p) => GeometryValue::Point {
            coordinates: position(&p.coord),
        },
        KmlGeometry::LineString(l) => GeometryValue::LineString {
            coordinates: ring(&l.coords),
        },
        KmlGeometry::LinearRing(l) => GeometryValue::LineString {
            coordinates: ring(&l.coords),
        },
        KmlGeometry::Polygon(p) => GeometryValue::Polygon {
            coordinates: std::iter::once(&p.outer)
                .chain(&p.inner)
                .map(|r| ring(&r.coords))
                .collect(),
        },
        KmlGeometry::MultiGeometry(m) => {
            // Nested MultiGeometries are flattened (depth bounded by the scan).
            fn flatten<'a>(
                m: &'a kml::types::MultiGeometry<f64>,
                out: &mut Vec<&'a KmlGeometry<f64>>,
            ) {
                for g in &m.geometries {
                    match g {
                        KmlGeometry::MultiGeometry(inner) => flatten(inner, out),
                        g => out.push(g),
                    }
                }
            }
            let mut parts = Vec::new();
            flatten(m, &mut parts);
            let polygon = |p: &kml::types::Polygon<f64>| -> Vec<Vec<Position>> {
                std::iter::once(&p.outer)
                    .chain(&p.inner)
                    .map(|r| ring(&r.coords))
                    .collect()
            };
            if parts.is_empty() {
                return Err("an empty MultiGeometry".into());
            }
            if parts.iter().all(|g| matches!(g, KmlGeometry::Polygon(_))) {
                GeometryValue::MultiPolygon {
                    coordinates: parts
                        .iter()
                        .map(|g| match g {
                            KmlGeometry::Polygon(p) => polygon(p),
                            _ => unreachable!("all polygons"),
                        })
                        .collect(),
                }
            } else if parts.iter().all(|g| matches!(g, KmlGeometry::Point(_))) {
                GeometryValue::MultiPoint {
                    coordinates: parts
                        .iter()
                        .map(|g| match g {
                            KmlGeometry::Point(p) => position(&p.coord),
                            _ => unreachable!("all points"),
                        })
                        .collect(),
                }
            } else {
                return Err(
                    "a MultiGeometry mixing kinds (give polygons only, or one point)".into(),
                );
            }
        }
        KmlGeometry::Element(e) => return Err(format!("a <{}> geometry", super::short(&e.name))),
        _ => return Err("a geometry kind cofre does not read".into()),
    })
}

/// A placemark's `ExtendedData` as properties: `<Data name="k"><value>` and
/// `<SchemaData><SimpleData name="k">`, names in lower case. A name given
/// twice is refused (it would silently take one of its values).
fn properties(p: &Placemark<f64>) -> Result<JsonObject, String> {
    let mut out = JsonObject::new();
    let mut put = |name: &str, value: Option<&str>| -> Result<(), String> {
        let name = name.trim().to_ascii_lowercase();
        let value = value.map_or(JsonValue::Null, |v| typed_value(&name, v));
        if out.insert(name.clone(), value).is_some() {
            return Err(format!(
                "ExtendedData gives `{}` twice",
                super::short(&name)
            ));
        }
        Ok(())
    };
    let named = |e: &Element| e.attrs.get("name").cloned();
    for data in p.children.iter().filter(|e| e.name == "ExtendedData") {
        for child in &data.children {
            match child.name.as_str() {
                "Data" => {
                    if let Some(name) = named(child) {
                        let value = child
                            .children
                            .iter()
                            .find(|v| v.name == "value")
                            .and_then(|v| v.content.as_deref());
                        put(&name, value)?;
                    }
                }
                "SchemaData" => {
                    for simple in child.children.iter().filter(|s| s.name == "SimpleData") {
                        if let Some(name) = named(simple) {
                            put(&name, simple.content.as_deref())?;
                        }
                    }
                }
                _ => {}
            }
        }
    }
    Ok(out)
}
