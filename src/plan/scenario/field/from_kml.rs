//! KML placemarks as GeoJSON features (see [`super`] for what is read).
//!
//! The `kml` crate reads nested elements by recursion, so a hostile file of
//! a million nested tags would overflow the stack: the text is first
//! scanned (by `quick-xml`, without building anything) and refused when
//! elements nest deeper than [`MAX_DEPTH`].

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
    check_depth(text).map_err(fail)?;
    let root: Kml<f64> = kml::KmlReader::<_, f64>::from_string(text)
        .read()
        .map_err(|e| fail(format!("not KML: {}", super::short(&e.to_string()))))?;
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

/// Refuses text whose elements nest deeper than [`MAX_DEPTH`] or that is
/// not well-formed XML (with the byte it fails at).
fn check_depth(text: &str) -> Result<(), String> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(text);
    let mut depth = 0usize;
    loop {
        match reader.read_event() {
            Ok(Event::Start(_)) => {
                depth += 1;
                if depth > MAX_DEPTH {
                    return Err(format!(
                        "elements nest deeper than {MAX_DEPTH} levels (byte {})",
                        reader.buffer_position()
                    ));
                }
            }
            Ok(Event::End(_)) => depth = depth.saturating_sub(1),
            Ok(Event::Eof) => return Ok(()),
            Ok(_) => {}
            Err(e) => {
                return Err(format!(
                    "not well-formed XML at byte {}: {}",
                    reader.error_position(),
                    super::short(&e.to_string())
                ));
            }
        }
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
            let polygons: Option<Vec<_>> = m
                .geometries
                .iter()
                .map(|g| match g {
                    KmlGeometry::Polygon(p) => Some(
                        std::iter::once(&p.outer)
                            .chain(&p.inner)
                            .map(|r| ring(&r.coords))
                            .collect::<Vec<_>>(),
                    ),
                    _ => None,
                })
                .collect();
            let points: Option<Vec<_>> = m
                .geometries
                .iter()
                .map(|g| match g {
                    KmlGeometry::Point(p) => Some(position(&p.coord)),
                    _ => None,
                })
                .collect();
            match (polygons, points) {
                (Some(coordinates), _) if !coordinates.is_empty() => {
                    GeometryValue::MultiPolygon { coordinates }
                }
                (_, Some(coordinates)) if !coordinates.is_empty() => {
                    GeometryValue::MultiPoint { coordinates }
                }
                _ => {
                    return Err(
                        "a MultiGeometry that is neither all polygons nor all points".into(),
                    );
                }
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
