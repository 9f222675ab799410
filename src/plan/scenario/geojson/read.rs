//! Reading a FeatureCollection: its features one at a time, each checked
//! and turned into [`Read`]s (a region per MultiPolygon part), before the
//! frame and the metres ([`super::scenario_from_geojson`]).

use super::{FeatureProblem, GeoJsonError, shown};
use crate::barrier::layout::LayoutKind;
use crate::geometry::frame::check_lon_lat;
use crate::plan::input::JsonError;
use geojson::{Feature, GeometryValue, JsonValue};

/// The role a feature plays.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(in crate::plan::scenario) enum Role {
    Region,
    Area,
    Uav,
}

impl Role {
    pub(super) fn name(self) -> &'static str {
        match self {
            Role::Region => "region",
            Role::Area => "area",
            Role::Uav => "uav",
        }
    }
}

/// One feature as read, before conversion to metres.
#[derive(Clone)]
pub(in crate::plan::scenario) struct Read {
    /// `features[3] (uav "u7")`.
    pub(super) name: String,
    pub(in crate::plan::scenario) role: Role,
    pub(super) id: Option<String>,
    pub(super) layout: Option<LayoutKind>,
    pub(super) altitude: Option<f64>,
    /// A UAV's own `speed`, m/s.
    pub(super) speed: Option<f64>,
    /// A UAV's own `sensing_range`, m.
    pub(super) sensing_range: Option<f64>,
    /// Corners (or the one point), `[longitude, latitude]`.
    pub(super) places: Vec<[f64; 2]>,
    /// Where they sit in `geometry.coordinates`: each corner `k` at
    /// `{at}[0][k]` for a ring (`at` the part, `[2]`, in a MultiPolygon,
    /// else empty); a point at `at` itself (`[0]` in a MultiPoint).
    pub(super) at: String,
}

/// A string property, or the feature's own id for `id`.
fn string_property(
    feature: &Feature,
    name: &'static str,
) -> Result<Option<String>, FeatureProblem> {
    match feature.property(name) {
        None | Some(JsonValue::Null) => {}
        Some(JsonValue::String(s)) => return Ok(Some(s.clone())),
        Some(JsonValue::Number(n)) if name == "id" => return Ok(Some(n.to_string())),
        Some(v) => {
            return Err(FeatureProblem::Property {
                name,
                expected: "a string",
                found: shown(v),
            });
        }
    }
    if name == "id" {
        return Ok(match &feature.id {
            Some(geojson::feature::Id::String(s)) => Some(s.clone()),
            Some(geojson::feature::Id::Number(n)) => Some(n.to_string()),
            None => None,
        });
    }
    Ok(None)
}

/// Checks one position and returns it as `[longitude, latitude]`.
fn place(position: &geojson::Position, at: String) -> Result<[f64; 2], FeatureProblem> {
    let c = position.as_slice();
    let &[lon, lat, ..] = c else {
        return Err(FeatureProblem::ShortPosition { at, len: c.len() });
    };
    check_lon_lat(lon, lat).map_err(|error| FeatureProblem::Coordinate { at, error })?;
    Ok([lon, lat])
}

/// An id as a feature's name shows it: quoted, escaped, and cut at 64
/// characters as the fields' own messages cut ids (a long one stays one
/// line).
fn quoted_id(id: &str) -> String {
    if id.chars().count() > 64 {
        let head: String = id.chars().take(64).collect();
        format!("{head:?}…")
    } else {
        format!("{id:?}")
    }
}

/// Reads one feature, named `label` in messages (`features[3]`, `field.shp
/// record 3`): one [`Read`], or one per part of a several-part region
/// MultiPolygon. A feature without a `role` takes `default_role`, or is
/// refused when there is none.
pub(in crate::plan::scenario) fn read_feature(
    label: &str,
    feature: &Feature,
    default_role: Option<Role>,
) -> Result<Vec<Read>, GeoJsonError> {
    let mut name = label.to_string();
    let fail = |name: &str, problem| GeoJsonError::Feature {
        feature: name.to_string(),
        problem,
    };
    let role = match feature.property("role") {
        None | Some(JsonValue::Null) => match default_role {
            Some(role) => role,
            None => return Err(fail(&name, FeatureProblem::NoRole)),
        },
        Some(JsonValue::String(s)) if s == "region" => Role::Region,
        Some(JsonValue::String(s)) if s == "area" => Role::Area,
        Some(JsonValue::String(s)) if s == "uav" => Role::Uav,
        Some(v) => return Err(fail(&name, FeatureProblem::UnknownRole(shown(v)))),
    };
    let id = string_property(feature, "id").map_err(|p| fail(&name, p))?;
    name = match &id {
        Some(id) => format!("{name} ({} {})", role.name(), quoted_id(id)),
        None => format!("{name} ({})", role.name()),
    };
    let layout = match feature.property("layout") {
        None | Some(JsonValue::Null) => None,
        Some(v) => Some(
            serde_json::from_value::<LayoutKind>(v.clone()).map_err(|_| {
                fail(
                    &name,
                    FeatureProblem::Property {
                        name: "layout",
                        expected: "\"diagonals\", \"mst\", \"steiner\" or \"perimeter\"",
                        found: shown(v),
                    },
                )
            })?,
        ),
    };
    let number = |key: &'static str| -> Result<Option<f64>, GeoJsonError> {
        match feature.property(key) {
            None | Some(JsonValue::Null) => Ok(None),
            Some(JsonValue::Number(n)) => Ok(n.as_f64()),
            Some(v) => Err(fail(
                &name,
                FeatureProblem::Property {
                    name: key,
                    expected: if key == "speed" {
                        "a number of metres per second"
                    } else {
                        "a number of metres"
                    },
                    found: shown(v),
                },
            )),
        }
    };
    let altitude = number("altitude")?;
    let speed = number("speed")?;
    let sensing_range = number("sensing_range")?;
    let geometry = feature
        .geometry
        .as_ref()
        .ok_or_else(|| fail(&name, FeatureProblem::NoGeometry))?;
    // One ring of corners per part: a Polygon is one part, a MultiPolygon
    // (as QGIS and ogr2ogr write fields) one or several.
    // Each with its path in `coordinates`.
    let parts: Vec<(String, Vec<[f64; 2]>)> = match (role, &geometry.value) {
        (Role::Uav, GeometryValue::Point { coordinates }) => {
            vec![(
                String::new(),
                vec![place(coordinates, String::new()).map_err(|p| fail(&name, p))?],
            )]
        }
        // ogr2ogr's `-nlt PROMOTE_TO_MULTI` writes every point so.
        (Role::Uav, GeometryValue::MultiPoint { coordinates }) if coordinates.len() == 1 => {
            vec![(
                "[0]".into(),
                vec![place(&coordinates[0], "[0]".into()).map_err(|p| fail(&name, p))?],
            )]
        }
        (Role::Uav, other) => {
            return Err(fail(
                &name,
                FeatureProblem::Geometry {
                    expected: "Point",
                    found: other.type_name(),
                    hint: if matches!(other, GeometryValue::MultiPoint { coordinates } if coordinates.len() > 1)
                    {
                        " of several points (give one feature per UAV)"
                    } else {
                        ""
                    },
                },
            ));
        }
        (_, GeometryValue::Polygon { coordinates }) => {
            vec![(
                String::new(),
                ring(coordinates, "").map_err(|p| fail(&name, p))?,
            )]
        }
        (Role::Area, GeometryValue::MultiPolygon { coordinates }) if coordinates.len() > 1 => {
            return Err(fail(
                &name,
                FeatureProblem::Geometry {
                    expected: "Polygon",
                    found: "MultiPolygon",
                    hint: " of several parts (the launch area is one polygon)",
                },
            ));
        }
        (_, GeometryValue::MultiPolygon { coordinates })
            if coordinates.len() > crate::plan::scenario::MAX_REGIONS =>
        {
            return Err(fail(&name, FeatureProblem::TooManyParts(coordinates.len())));
        }
        (_, GeometryValue::MultiPolygon { coordinates }) if !coordinates.is_empty() => {
            let several = coordinates.len() > 1;
            coordinates
                .iter()
                .enumerate()
                .map(|(k, polygon)| {
                    let at = format!("[{k}]");
                    let corners = ring(polygon, &at).map_err(|p| match p {
                        // Say which part.
                        FeatureProblem::Holes(n) if several => FeatureProblem::PartHoles(k + 1, n),
                        FeatureProblem::TooFewCorners(n) if several => {
                            FeatureProblem::PartTooFewCorners(k + 1, n)
                        }
                        p => p,
                    })?;
                    Ok((at, corners))
                })
                .collect::<Result<_, _>>()
                .map_err(|p| fail(&name, p))?
        }
        (_, other) => {
            return Err(fail(
                &name,
                FeatureProblem::Geometry {
                    expected: "Polygon or MultiPolygon",
                    found: other.type_name(),
                    hint: if matches!(other, GeometryValue::MultiPolygon { .. }) {
                        " with no parts"
                    } else {
                        ""
                    },
                },
            ));
        }
    };
    let base = Read {
        name,
        role,
        id,
        layout,
        altitude,
        speed,
        sensing_range,
        places: Vec::new(),
        at: String::new(),
    };
    if parts.len() == 1 {
        let (at, places) = parts.into_iter().next().expect("one part");
        return Ok(vec![Read { places, at, ..base }]);
    }
    // A several-part region: one region per part, `ID-1`, `ID-2`, … (or
    // named by its place, as a region without an id is).
    let feature_name = label;
    Ok(parts
        .into_iter()
        .enumerate()
        .map(|(k, (at, places))| {
            // An empty id stays empty, to be refused as any empty id is.
            let id = base.id.as_ref().map(|id| {
                if id.is_empty() {
                    String::new()
                } else {
                    format!("{id}-{}", k + 1)
                }
            });
            let name = match &id {
                Some(id) => format!("{feature_name} part {} (region {})", k + 1, quoted_id(id)),
                None => format!("{feature_name} part {} (region)", k + 1),
            };
            Read {
                name,
                id,
                places,
                at,
                ..base.clone()
            }
        })
        .collect())
}

/// The corners of a Polygon's coordinates (`at`: the part's index in a
/// MultiPolygon, for messages): its one ring, closed or not; holes and
/// rings of fewer than three corners are refused.
fn ring(coordinates: &[Vec<geojson::Position>], at: &str) -> Result<Vec<[f64; 2]>, FeatureProblem> {
    if coordinates.len() > 1 {
        return Err(FeatureProblem::Holes(coordinates.len() - 1));
    }
    let ring = coordinates.first().map(Vec::as_slice).unwrap_or_default();
    let mut corners = ring
        .iter()
        .enumerate()
        .map(|(k, p)| place(p, format!("{at}[0][{k}]")))
        .collect::<Result<Vec<_>, _>>()?;
    if corners.len() > 1 && corners.first() == corners.last() {
        corners.pop();
    }
    if corners.len() < 3 {
        return Err(FeatureProblem::TooFewCorners(corners.len()));
    }
    Ok(corners)
}

/// The collection as read: its `cofre` member, and its features read one
/// at a time (each [`Feature`] dropped once read, so that a fleet's
/// features never sit in memory together), or the first feature's problem.
pub(super) struct Collection {
    pub(super) cofre: Option<JsonValue>,
    pub(super) read: Result<Vec<Read>, GeoJsonError>,
}

/// Reads a FeatureCollection's text into a [`Collection`]: `type` must be
/// `FeatureCollection` and `features` an array of Features (as the
/// `geojson` crate reads each); other members are ignored. A syntax error
/// anywhere comes before a feature's problem, as when the whole collection
/// was built first.
pub(super) fn read_collection(text: &str) -> Result<Collection, GeoJsonError> {
    use serde::de::{DeserializeSeed, Error, IgnoredAny, MapAccess, SeqAccess, Visitor};
    struct Top;
    impl<'de> DeserializeSeed<'de> for Top {
        type Value = Collection;
        fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<Collection, D::Error> {
            d.deserialize_map(self)
        }
    }
    impl<'de> Visitor<'de> for Top {
        type Value = Collection;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("a GeoJSON FeatureCollection object")
        }
        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Collection, A::Error> {
            /// The one `type` a scenario has.
            #[derive(serde::Deserialize)]
            enum Kind {
                FeatureCollection,
            }
            let (mut kind, mut cofre, mut read) = (None, None, None);
            while let Some(key) = map.next_key::<String>()? {
                match key.as_str() {
                    "type" => kind = Some(map.next_value::<Kind>()?),
                    "cofre" => cofre = Some(map.next_value::<JsonValue>()?),
                    "features" => read = Some(map.next_value_seed(Features)?),
                    _ => {
                        map.next_value::<IgnoredAny>()?;
                    }
                }
            }
            let Some(Kind::FeatureCollection) = kind else {
                return Err(A::Error::missing_field("type"));
            };
            let read = read.ok_or_else(|| A::Error::missing_field("features"))?;
            Ok(Collection { cofre, read })
        }
    }
    struct Features;
    impl<'de> DeserializeSeed<'de> for Features {
        type Value = Result<Vec<Read>, GeoJsonError>;
        fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
            d.deserialize_seq(self)
        }
    }
    impl<'de> Visitor<'de> for Features {
        type Value = Result<Vec<Read>, GeoJsonError>;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("a sequence")
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
            let mut read = Ok(Vec::new());
            let mut index = 0;
            while let Some(feature) = seq.next_element::<Feature>()? {
                // After a problem, the rest is still parsed (a syntax error
                // comes first) but not read.
                if let Ok(list) = &mut read {
                    match read_feature(&format!("features[{index}]"), &feature, None) {
                        Ok(r) => list.extend(r),
                        Err(e) => read = Err(e),
                    }
                }
                index += 1;
            }
            Ok(read)
        }
    }
    let mut de = serde_json::Deserializer::from_str(text);
    let mut track = serde_path_to_error::Track::new();
    let collection = Top
        .deserialize(serde_path_to_error::Deserializer::new(&mut de, &mut track))
        .and_then(|c| de.end().map(|()| c));
    collection.map_err(|e| {
        let path = track.path().to_string();
        GeoJsonError::Syntax(JsonError {
            field: (!(path == "." || path == "?" || path.is_empty())).then_some(path),
            message: e.to_string(),
        })
    })
}
