//! Scenarios drawn on a map: a GeoJSON FeatureCollection (RFC 7946) in,
//! a metre [`ScenarioFile`] with its [`GeoFrame`] out, and back.
//!
//! ```json
//! {"type": "FeatureCollection",
//!  "cofre": {"sensing_range": 90, "safety_distance": 3, "speed": 10},
//!  "features": [
//!   {"type": "Feature", "properties": {"role": "region", "id": "north", "layout": "steiner"},
//!    "geometry": {"type": "Polygon", "coordinates": [[[8.54, 47.39], [8.56, 47.39], [8.55, 47.40], [8.54, 47.39]]]}},
//!   {"type": "Feature", "properties": {"role": "uav", "id": "u1", "altitude": 30},
//!    "geometry": {"type": "Point", "coordinates": [8.551, 47.395]}}]}
//! ```
//! - Each feature says what it is in the property `role`: `region` (a
//!   Polygon or a MultiPolygon, optional `id` and `layout`), `area` (a
//!   Polygon or a one-part MultiPolygon, at most one: where UAVs may
//!   start) or `uav` (a Point or a one-point MultiPoint, an `id`, optional
//!   `altitude` and `sensing_range` in metres, optional `speed` in m/s). The id may also be the feature's own `id`
//!   member. Regions without an id are named `r1`, `r2`, … when there are
//!   several. A MultiPolygon region of several parts (as GIS tools write
//!   fields, QGIS and ogr2ogr's `PROMOTE_TO_MULTI` among them) is one
//!   region per part, `ID-1`, `ID-2`, … in order (named by their places
//!   when the feature has no id), each with the feature's `layout`.
//! - The collection's foreign member `cofre` holds the scenario's
//!   parameters, with the keys of the JSON scenario
//!   ([`crate::plan::scenario`]): `sensing_range`, `safety_distance`,
//!   `speed`, `layout`, `altitude`, and optionally `frame` to fix the
//!   origin. Other foreign members are ignored, as RFC 7946 allows.
//! - Positions are `[longitude, latitude]` on WGS 84; a third coordinate
//!   (ellipsoidal height) is ignored. Rings may be closed or not and run
//!   either way.
//!
//! A rectangle drawn on the map is a polygon like any other: the paper's
//! rectangle (and its two full diagonals) needs corners at exact right
//! angles, which longitude and latitude do not give, so its `diagonals`
//! layout is the general polygon's star of half-diagonals.
//!
//! # The frame
//! Without `cofre.frame`, the origin is the area-weighted centroid of the
//! regions ([`GeoFrame::centred_on`]) at height 0. Every corner and UAV
//! must lie within [`MAX_RADIUS`] (50 km) of it, where the plane's
//! distances are true to [`crate::geometry::frame::MAX_SCALE_ERROR`]; see
//! [`crate::geometry::frame`].
//!
//! # Refused, naming the feature
//! A feature without a `role` or with an unknown one, a region or area
//! that is neither a Polygon nor a MultiPolygon, an area of several parts,
//! a UAV that is neither a Point nor a one-point MultiPoint, a polygon
//! (or a part) with holes, a coordinate outside [−180, 180] ×
//! [−90, 90], a place beyond [`MAX_RADIUS`], a UAV without an id; in the
//! `cofre` member, the keys the features give (`region`, `regions`,
//! `area`, `uavs`).

use crate::geometry::Point;
use crate::geometry::frame::{FrameError, GeoFrame, MAX_RADIUS};
use crate::plan::input::JsonError;
use crate::plan::scenario::Outline;
use crate::plan::scenario::{ScenarioFile, Uav};
use geojson::{Feature, GeometryValue, JsonObject, JsonValue};

mod read;
use read::{Collection, read_collection};
pub(in crate::plan::scenario) use read::{Read, Role, read_feature};

/// Why a GeoJSON document is not a scenario.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GeoJsonError {
    /// Not JSON, not a FeatureCollection, or a malformed member.
    #[error("{0}")]
    Syntax(JsonError),
    /// The collection has no `cofre` member, or it is not an object.
    #[error(
        "the FeatureCollection needs a foreign member `cofre` holding the scenario parameters (an object such as {{\"sensing_range\": 90}})"
    )]
    NoParameters,
    /// The `cofre` member holds something the features must give.
    #[error(
        "member `cofre`: key `{0}` is given by the features (role \"region\", \"area\" or \"uav\"), not here"
    )]
    FeatureKey(String),
    /// The `cofre` member does not read as scenario parameters.
    #[error("member `cofre`: {0}")]
    Parameters(ParameterProblem),
    /// No feature has the role `region`.
    #[error("no feature has \"role\": \"region\"")]
    NoRegion,
    /// One feature is wrong.
    #[error("{feature}: {problem}")]
    Feature {
        /// `features[3]`, with the role and id when known.
        feature: String,
        /// What is wrong with it.
        problem: FeatureProblem,
    },
}

/// What is wrong with the `cofre` member's parameters.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParameterProblem {
    /// A parameter of the wrong type, missing or unknown (the frame's
    /// fields included).
    #[error(transparent)]
    Json(#[from] JsonError),
    /// `frame` is not an object.
    #[error(
        "field `frame`: expected an object {{\"longitude\", \"latitude\", \"height\"}}, got {0}"
    )]
    FrameShape(String),
    /// The frame's origin is not a place on the Earth.
    #[error("field `frame`: {0}")]
    Frame(FrameError),
    /// The sensor cone gives no sensing range.
    #[error(transparent)]
    Sensor(#[from] crate::plan::scenario::SensorError),
}

/// What is wrong with one feature.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FeatureProblem {
    /// No `role` property.
    #[error("property `role` is missing; give \"region\", \"area\" or \"uav\"")]
    NoRole,
    /// A `role` cofre does not know.
    #[error("property `role`: expected \"region\", \"area\" or \"uav\", got {0}")]
    UnknownRole(String),
    /// No geometry.
    #[error("has no geometry")]
    NoGeometry,
    /// The wrong kind of geometry.
    #[error("geometry: expected a {expected}, got a {found}{hint}")]
    Geometry {
        /// What the role needs.
        expected: &'static str,
        /// What the feature has.
        found: &'static str,
        /// Advice for the common case.
        hint: &'static str,
    },
    /// A polygon with holes.
    #[error("geometry: a Polygon with {0} holes; regions and areas cannot have holes")]
    Holes(usize),
    /// A part of a MultiPolygon with holes: the part (from 1), the holes.
    #[error("geometry: part {0} of the MultiPolygon has {1} holes; regions cannot have holes")]
    PartHoles(usize, usize),
    /// A part of a MultiPolygon with fewer than three corners: the part
    /// (from 1), its corners.
    #[error("geometry: part {0} of the MultiPolygon has {1} corners; a polygon needs at least 3")]
    PartTooFewCorners(usize, usize),
    /// A MultiPolygon of more parts than a scenario may have regions.
    #[error("geometry: a MultiPolygon of {0} parts, more than the limit of {limit} regions", limit = super::MAX_REGIONS)]
    TooManyParts(usize),
    /// A ring of fewer than three distinct corners.
    #[error("geometry: the ring has {0} corners; a polygon needs at least 3")]
    TooFewCorners(usize),
    /// A coordinate out of range.
    #[error("geometry.coordinates{at}: {error}")]
    Coordinate {
        /// Where in the coordinates (`[0][4]`).
        at: String,
        /// What is wrong.
        error: FrameError,
    },
    /// A position of fewer than two numbers.
    #[error(
        "geometry.coordinates{at}: a position needs [longitude, latitude], got {len} number(s)"
    )]
    ShortPosition {
        /// Where in the coordinates.
        at: String,
        /// How many numbers it has.
        len: usize,
    },
    /// A place too far from the frame's origin.
    #[error(
        "geometry.coordinates{at}: [{longitude}, {latitude}] lies {distance:.0} m from the frame's origin [{origin_longitude}, {origin_latitude}]; a local tangent plane represents places within {MAX_RADIUS} m of it (split the mission into scenarios of smaller extent)"
    )]
    TooFar {
        /// Where in the coordinates.
        at: String,
        /// The place.
        longitude: f64,
        /// The place.
        latitude: f64,
        /// Its straight-line distance from the origin, metres.
        distance: f64,
        /// The origin.
        origin_longitude: f64,
        /// The origin.
        origin_latitude: f64,
    },
    /// A property of the wrong type.
    #[error("property `{name}`: expected {expected}, got {found}")]
    Property {
        /// The property.
        name: &'static str,
        /// What it should be.
        expected: &'static str,
        /// What it is.
        found: String,
    },
    /// A UAV without an id.
    #[error("a UAV needs an `id` (property or feature id)")]
    NoId,
    /// A second area.
    #[error("a second feature with \"role\": \"area\"; give at most one")]
    SecondArea,
    /// A region without an id whose name by place (`r2`) another region
    /// takes explicitly.
    #[error(
        "a region without an id is named \"{id}\" by its place, but {other} names itself \"{id}\"; give this one an id"
    )]
    PlaceNameTaken {
        /// The name it would take.
        id: String,
        /// The feature that has it (`features[4] (region "r2")`).
        other: String,
    },
}

/// True when `text` looks like GeoJSON: its top-level `type` member is
/// `FeatureCollection` (scenario files in cofre's own format have no
/// `type`). Reads the whole text without building it.
///
/// # Examples
/// ```
/// use cofre::plan::scenario::geojson::is_geojson;
/// assert!(is_geojson(r#"{"features": [], "type": "FeatureCollection"}"#));
/// assert!(!is_geojson(r#"{"region": {"width": 1, "height": 1}}"#));
/// ```
pub fn is_geojson(text: &str) -> bool {
    #[derive(serde::Deserialize)]
    struct Peek {
        #[serde(rename = "type")]
        kind: Option<String>,
    }
    serde_json::from_str::<Peek>(text).is_ok_and(|p| p.kind.as_deref() == Some("FeatureCollection"))
}

/// The display of a value in an error: short, one line.
fn shown(v: &JsonValue) -> String {
    let mut s = v.to_string();
    if s.len() > 60 {
        let cut = (0..=60).rev().find(|&i| s.is_char_boundary(i)).unwrap_or(0);
        s.truncate(cut);
        s.push('…');
    }
    s
}

/// A scenario read from GeoJSON, with which feature each of its regions,
/// its area and its UAVs came from.
#[derive(Clone, Debug)]
pub struct Drawn {
    /// The scenario in the metres of its frame (not yet validated).
    pub scenario: ScenarioFile,
    /// Feature names (`features[3] (uav "u7")`) of the regions, in order.
    pub region_features: Vec<String>,
    /// Feature name of the area.
    pub area_feature: Option<String>,
    /// Feature names of the UAVs, in order.
    pub uav_features: Vec<String>,
    /// Where each UAV was drawn, `[longitude, latitude]` as written, in
    /// order.
    pub uav_places: Vec<[f64; 2]>,
}

impl Drawn {
    /// The feature a scenario field path (`regions[1].polygon`,
    /// `uavs[4].x`, `area`) came from, for error messages.
    ///
    /// # Examples
    /// ```
    /// # use cofre::plan::scenario::geojson::Drawn;
    /// # use cofre::plan::scenario::ScenarioFile;
    /// let d = Drawn { scenario: ScenarioFile::rectangle(1.0, 1.0, 1.0, vec![]),
    ///     region_features: vec!["features[0] (region)".into()], area_feature: None,
    ///     uav_features: vec!["features[1] (uav \"a\")".into()], uav_places: vec![[1.0, 2.0]] };
    /// assert_eq!(d.feature_of("uavs[0].x").as_deref(), Some("features[1] (uav \"a\")"));
    /// assert_eq!(d.feature_of("region.polygon").as_deref(), Some("features[0] (region)"));
    /// ```
    pub fn feature_of(&self, field: &str) -> Option<String> {
        let index = |prefix: &str| -> Option<usize> {
            field.strip_prefix(prefix)?.split(']').next()?.parse().ok()
        };
        if let Some(i) = index("uavs[") {
            return self.uav_features.get(i).cloned();
        }
        if let Some(i) = index("regions[") {
            return self.region_features.get(i).cloned();
        }
        if field == "region" || field.starts_with("region.") {
            return self.region_features.first().cloned();
        }
        if field == "area" || field.starts_with("area.") {
            return self.area_feature.clone();
        }
        None
    }

    /// Where on the map a problem lies, in the longitude and latitude the
    /// file gives (`lon 8.5487, lat 47.3701`): a UAV's start, or the
    /// corner of a region polygon it names; `None` for other problems.
    ///
    /// # Examples
    /// ```
    /// # use cofre::plan::scenario::geojson::Drawn;
    /// # use cofre::plan::scenario::{Invalidity, ScenarioFile};
    /// let d = Drawn { scenario: ScenarioFile::rectangle(1.0, 1.0, 1.0, vec![]),
    ///     region_features: vec![], area_feature: None,
    ///     uav_features: vec!["features[1] (uav \"a\")".into()], uav_places: vec![[8.5, 47.25]] };
    /// let outside = Invalidity::OutsideRegion {
    ///     index: 0, id: "a".into(), x: 5.0, y: 5.0, place: "every region".into() };
    /// assert_eq!(d.place_of(&outside).as_deref(), Some("lon 8.5, lat 47.25"));
    /// ```
    pub fn place_of(&self, invalidity: &super::Invalidity) -> Option<String> {
        use super::Invalidity;
        use super::file::RegionError;
        use crate::geometry::polygon::PolygonError;
        let shown = |p: &[f64; 2]| format!("lon {}, lat {}", p[0], p[1]);
        match invalidity {
            Invalidity::OutsideRegion { index, .. } => self.uav_places.get(*index).map(shown),
            Invalidity::TooClose { first, .. } => {
                let index = self.scenario.uavs.iter().position(|u| &u.id == first)?;
                self.uav_places.get(index).map(shown)
            }
            Invalidity::Region {
                field,
                problem: RegionError::Polygon(problem),
            } => {
                let corner = match problem {
                    PolygonError::NonFinite(k)
                    | PolygonError::Repeated(k, _)
                    | PolygonError::Collinear(k)
                    | PolygonError::SelfIntersecting(k, _) => *k,
                    _ => return None,
                };
                let region = if field == "region" {
                    0
                } else {
                    field
                        .strip_prefix("regions[")?
                        .split(']')
                        .next()?
                        .parse()
                        .ok()?
                };
                let ring = self.scenario.drawn.as_ref()?.get(region)?;
                ring.get(corner).map(shown)
            }
            _ => None,
        }
    }
}

/// The scenario a GeoJSON document draws, in the metres of its frame
/// (not yet validated: [`crate::validation::Validation::check`] does
/// that), with the features its parts came from.
///
/// # Errors
/// The first [`GeoJsonError`], naming the feature.
///
/// # Examples
/// ```
/// use cofre::plan::scenario::geojson::scenario_from_geojson;
/// let text = r#"{"type": "FeatureCollection", "cofre": {"sensing_range": 100},
///   "features": [
///     {"type": "Feature", "properties": {"role": "region"}, "geometry": {"type": "Polygon",
///      "coordinates": [[[10.0, 50.0], [10.01, 50.0], [10.01, 50.01], [10.0, 50.01], [10.0, 50.0]]]}},
///     {"type": "Feature", "properties": {"role": "uav", "id": "u1"},
///      "geometry": {"type": "Point", "coordinates": [10.005, 50.005]}}]}"#;
/// let s = scenario_from_geojson(text).unwrap().scenario;
/// let u = &s.uavs[0];
/// assert!(u.x.abs() < 1.0 && u.y.abs() < 1.0); // the UAV stands at the centroid
/// assert!(s.frame.is_some());
/// ```
pub fn scenario_from_geojson(text: &str) -> Result<Drawn, GeoJsonError> {
    let Collection { cofre, read } = read_collection(text)?;
    // A key given twice would silently take its last value.
    crate::plan::input::no_duplicate_keys(text).map_err(GeoJsonError::Syntax)?;
    let parameters: JsonObject = match cofre {
        Some(JsonValue::Object(o)) => o,
        _ => return Err(GeoJsonError::NoParameters),
    };
    if let Some(key) = FEATURE_KEYS.iter().find(|k| parameters.contains_key(**k)) {
        return Err(GeoJsonError::FeatureKey(key.to_string()));
    }
    scenario_from_reads(parameters, read?)
}

/// The scenario keys that features give, never the parameters.
pub(in crate::plan::scenario) const FEATURE_KEYS: [&str; 4] = ["region", "regions", "area", "uavs"];

/// The scenario that the parameters (the `cofre` member, or a scenario
/// naming a field, without the [`FEATURE_KEYS`]) and the features as read
/// draw, in the metres of its frame.
pub(in crate::plan::scenario) fn scenario_from_reads(
    mut parameters: JsonObject,
    read: Vec<Read>,
) -> Result<Drawn, GeoJsonError> {
    let regions: Vec<&Read> = read.iter().filter(|r| r.role == Role::Region).collect();
    if regions.is_empty() {
        return Err(GeoJsonError::NoRegion);
    }
    if let Some(second) = read.iter().filter(|r| r.role == Role::Area).nth(1) {
        return Err(GeoJsonError::Feature {
            feature: second.name.clone(),
            problem: FeatureProblem::SecondArea,
        });
    }

    // The frame: given, or at the regions' centroid.
    let frame = match parameters.remove("frame") {
        Some(v) => {
            if !v.is_object() {
                return Err(GeoJsonError::Parameters(ParameterProblem::FrameShape(
                    shown(&v),
                )));
            }
            let f: GeoFrame = serde_json::from_value(v).map_err(|e| {
                GeoJsonError::Parameters(
                    JsonError {
                        field: Some("frame".into()),
                        message: e.to_string(),
                    }
                    .into(),
                )
            })?;
            f.check()
                .map_err(|e| GeoJsonError::Parameters(ParameterProblem::Frame(e)))?;
            f
        }
        None => {
            let rings: Vec<Vec<[f64; 2]>> = regions.iter().map(|r| r.places.clone()).collect();
            GeoFrame::centred_on(&rings, 0.0).expect("at least one region with corners")
        }
    };
    let local = |r: &Read| -> Result<Vec<Point>, GeoJsonError> {
        r.places
            .iter()
            .enumerate()
            .map(|(k, &[lon, lat])| {
                let distance = frame.chord_from_origin(lon, lat);
                if distance.is_nan() || distance > MAX_RADIUS {
                    return Err(GeoJsonError::Feature {
                        feature: r.name.clone(),
                        problem: FeatureProblem::TooFar {
                            at: if r.role == Role::Uav {
                                r.at.clone()
                            } else {
                                format!("{}[0][{k}]", r.at)
                            },
                            longitude: lon,
                            latitude: lat,
                            distance,
                            origin_longitude: frame.longitude,
                            origin_latitude: frame.latitude,
                        },
                    });
                }
                Ok(frame.to_local(lon, lat))
            })
            .collect()
    };
    let outline = |r: &Read, id: Option<String>| -> Result<Outline, GeoJsonError> {
        Ok(Outline {
            id,
            layout: r.layout,
            ..Outline::polygon(&local(r)?)
        })
    };
    let several = regions.len() > 1;
    // The ids the features write, each with the first feature writing it:
    // one look-up per unnamed region, not a scan (100,000 unnamed parts
    // took minutes).
    let mut named: std::collections::HashMap<&str, &Read> = std::collections::HashMap::new();
    for r in &regions {
        if let Some(id) = r.id.as_deref() {
            named.entry(id).or_insert(*r);
        }
    }
    let mut outlines = Vec::new();
    for (k, r) in regions.iter().enumerate() {
        let id = match &r.id {
            Some(id) => Some(id.clone()),
            None if several => {
                let id = format!("r{}", k + 1);
                // The blame is this feature's: the other wrote its id.
                if let Some(other) = named.get(id.as_str()) {
                    return Err(GeoJsonError::Feature {
                        feature: r.name.clone(),
                        problem: FeatureProblem::PlaceNameTaken {
                            id,
                            other: other.name.clone(),
                        },
                    });
                }
                Some(id)
            }
            None => None,
        };
        outlines.push(outline(r, id)?);
    }
    let area = read
        .iter()
        .find(|r| r.role == Role::Area)
        .map(|r| outline(r, r.id.clone()))
        .transpose()?;
    let mut uavs = Vec::new();
    for r in read.iter().filter(|r| r.role == Role::Uav) {
        let id = r.id.clone().ok_or_else(|| GeoJsonError::Feature {
            feature: r.name.clone(),
            problem: FeatureProblem::NoId,
        })?;
        let p = local(r)?[0];
        uavs.push(Uav {
            id,
            x: p.x,
            y: p.y,
            altitude: r.altitude,
            speed: r.speed,
            sensing_range: r.sensing_range,
        });
    }

    // The parameters, read as the JSON scenario reads them; the fleet,
    // plain data already, goes in after (a JSON tree of it would take
    // several times its memory).
    parameters.insert("uavs".into(), JsonValue::Array(Vec::new()));
    if several {
        parameters.insert(
            "regions".into(),
            serde_json::to_value(&outlines).expect("plain data"),
        );
    } else {
        parameters.insert(
            "region".into(),
            serde_json::to_value(&outlines[0]).expect("plain data"),
        );
    }
    if let Some(area) = area {
        parameters.insert(
            "area".into(),
            serde_json::to_value(&area).expect("plain data"),
        );
    }
    let mut scenario: ScenarioFile =
        serde_path_to_error::deserialize(JsonValue::Object(parameters)).map_err(|e| {
            let path = e.path().to_string();
            GeoJsonError::Parameters(
                JsonError {
                    field: (!(path == "." || path.is_empty())).then_some(path),
                    message: e.inner().to_string(),
                }
                .into(),
            )
        })?;
    scenario.frame = Some(frame);
    scenario.drawn = Some(regions.iter().map(|r| r.places.clone()).collect());
    scenario.uavs = uavs;
    scenario
        .resolve_sensor()
        .map_err(|e| GeoJsonError::Parameters(e.into()))?;
    let names = |role: Role| -> Vec<String> {
        read.iter()
            .filter(|r| r.role == role)
            .map(|r| r.name.clone())
            .collect()
    };
    Ok(Drawn {
        scenario,
        region_features: names(Role::Region),
        area_feature: names(Role::Area).into_iter().next(),
        uav_features: names(Role::Uav),
        uav_places: read
            .iter()
            .filter(|r| r.role == Role::Uav)
            .map(|r| r.places[0])
            .collect(),
    })
}

/// The scenario as a GeoJSON FeatureCollection in longitude and latitude
/// (what `cofre generate --geojson` writes): one Polygon feature per region
/// and for the area, one Point per UAV, the parameters and the frame in
/// the `cofre` member (every parameter the file has: what the reader
/// reads, the writer writes). `None` when the scenario has no frame.
///
/// Reading the result back with [`scenario_from_geojson`] gives the same
/// scenario to within the frame's round trip (well under a millimetre),
/// with rectangles become polygons.
///
/// # Examples
/// ```
/// use cofre::geometry::frame::GeoFrame;
/// use cofre::plan::scenario::geojson::{scenario_from_geojson, scenario_to_geojson};
/// use cofre::plan::scenario::{ScenarioFile, Uav};
/// let mut s = ScenarioFile::rectangle(500.0, 300.0, 60.0, vec![Uav::new("u1", 10.0, 20.0)]);
/// s.frame = Some(GeoFrame::new(2.35, 48.85, 0.0).unwrap());
/// let back = scenario_from_geojson(&scenario_to_geojson(&s).unwrap()).unwrap().scenario;
/// assert!((back.uavs[0].x - 10.0).abs() < 1e-6 && (back.uavs[0].y - 20.0).abs() < 1e-6);
/// ```
pub fn scenario_to_geojson(scenario: &ScenarioFile) -> Option<String> {
    let frame = scenario.frame?;
    let lon_lat = |p: Point| -> Vec<f64> {
        let (lon, lat) = frame.to_geodetic(p);
        vec![lon, lat]
    };
    // Exterior rings counter-clockwise, as RFC 7946 asks (east and north
    // keep the plane's orientation).
    let ring = |corners: &[Point]| -> Vec<Vec<geojson::Position>> {
        let mut ring: Vec<geojson::Position> = corners.iter().map(|&p| lon_lat(p).into()).collect();
        if crate::geometry::polygon::signed_area(corners) < 0.0 {
            ring.reverse();
        }
        ring.push(ring[0].clone());
        vec![ring]
    };
    let feature = |value: GeometryValue, properties: JsonObject| Feature {
        geometry: Some(geojson::Geometry::new(value)),
        properties: Some(properties),
        ..Feature::default()
    };
    let mut features = Vec::new();
    let outlines: Vec<(&Outline, &str)> = scenario
        .region
        .iter()
        .chain(scenario.regions.iter().flatten())
        .map(|o| (o, "region"))
        .chain(scenario.area.iter().map(|o| (o, "area")))
        .collect();
    for (outline, role) in outlines {
        let corners: Vec<Point> = match (&outline.polygon, outline.width, outline.height) {
            (Some(c), _, _) => c.iter().map(|&[x, y]| Point::new(x, y)).collect(),
            (None, Some(w), Some(h)) => vec![
                Point::new(0.0, 0.0),
                Point::new(w, 0.0),
                Point::new(w, h),
                Point::new(0.0, h),
            ],
            _ => continue,
        };
        let mut properties = JsonObject::new();
        properties.insert("role".into(), role.into());
        if let Some(id) = &outline.id {
            properties.insert("id".into(), id.clone().into());
        }
        if let Some(layout) = outline.layout {
            properties.insert("layout".into(), layout.name().into());
        }
        features.push(feature(
            GeometryValue::Polygon {
                coordinates: ring(&corners),
            },
            properties,
        ));
    }
    for uav in &scenario.uavs {
        let mut properties = JsonObject::new();
        properties.insert("role".into(), "uav".into());
        properties.insert("id".into(), uav.id.clone().into());
        if let Some(v) = uav.speed {
            properties.insert("speed".into(), v.into());
        }
        if let Some(v) = uav.sensing_range {
            properties.insert("sensing_range".into(), v.into());
        }
        if let Some(a) = uav.altitude {
            properties.insert("altitude".into(), a.into());
        }
        features.push(feature(
            GeometryValue::Point {
                coordinates: lon_lat(uav.start()).into(),
            },
            properties,
        ));
    }
    // Every parameter as the JSON scenario writes it, but for what the
    // features carry.
    let mut parameters = match serde_json::to_value(scenario).expect("plain data") {
        JsonValue::Object(map) => map,
        _ => unreachable!("a scenario serializes as an object"),
    };
    for key in ["region", "regions", "area", "uavs"] {
        parameters.remove(key);
    }
    Some(collection_text(&JsonValue::Object(parameters), &features))
}

/// A FeatureCollection with the `cofre` member `parameters`, written one
/// feature per line (small diffs, readable heads).
pub(crate) fn collection_text(parameters: &JsonValue, features: &[Feature]) -> String {
    let mut text = format!(
        "{{\"type\": \"FeatureCollection\",\n \"cofre\": {},\n \"features\": [",
        serde_json::to_string(parameters).expect("plain data")
    );
    for (i, f) in features.iter().enumerate() {
        text.push_str(if i == 0 { "\n  " } else { ",\n  " });
        text.push_str(&serde_json::to_string(f).expect("plain data"));
    }
    text.push_str("\n]}\n");
    text
}
