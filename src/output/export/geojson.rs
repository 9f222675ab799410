//! A plan as one GeoJSON FeatureCollection, for a GIS or a web map.
//!
//! Features, each with a `kind` property:
//! - `region`: a Polygon per region (`id`, `layout`);
//! - `layout-edge`: a LineString per layout edge (`region`, `edge`, from 1);
//! - `position`: a Point per potential position (`id`, `region`, `edge`,
//!   `uav`: who fills it, or `null`);
//! - `move`: a LineString from start to position per move (`uav`,
//!   `position`, `depart`, `arrive`, `distance`, `delay`, `layer`: the
//!   transit layer's height above the formation, 0 in the plane).
//!
//! With a frame, coordinates are `[longitude, latitude]` (WGS 84, as RFC
//! 7946 requires) and the collection's `cofre` member holds the frame.
//! Without one, they are the plan's metres (x east, y north), which is not
//! RFC 7946 GeoJSON, and the `cofre` member says so in `crs_note`.

use super::Place;
use crate::barrier::Terrain;
use crate::geometry::Point;
use crate::plan::Plan;
use geojson::{Feature, GeometryValue, JsonObject, JsonValue};
use std::collections::HashMap;

fn feature(value: GeometryValue, properties: JsonObject) -> Feature {
    Feature {
        geometry: Some(geojson::Geometry::new(value)),
        properties: Some(properties),
        ..Feature::default()
    }
}

fn properties(pairs: Vec<(&str, JsonValue)>) -> JsonObject {
    pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
}

/// The collection's bytes.
pub(super) fn write(plan: &Plan, terrain: &Terrain, place: Place) -> Vec<u8> {
    let at = |p: Point| -> geojson::Position { place.of(p).to_vec().into() };
    let mut features = Vec::new();
    for site in &terrain.sites {
        let mut ring: Vec<geojson::Position> = site
            .region
            .polygon()
            .corners()
            .iter()
            .map(|&p| at(p))
            .collect();
        ring.push(ring[0].clone());
        features.push(feature(
            GeometryValue::Polygon {
                coordinates: vec![ring],
            },
            properties(vec![
                ("kind", "region".into()),
                ("id", site.region.id.clone().into()),
                ("layout", site.layout.kind.name().into()),
            ]),
        ));
        for (k, e) in site.layout.edges.iter().enumerate() {
            features.push(feature(
                GeometryValue::LineString {
                    coordinates: vec![at(e.from), at(e.to)],
                },
                properties(vec![
                    ("kind", "layout-edge".into()),
                    ("region", site.region.id.clone().into()),
                    ("edge", (k + 1).into()),
                ]),
            ));
        }
    }
    let host: HashMap<&str, &str> = plan
        .moves
        .iter()
        .map(|m| (m.position.as_str(), m.uav.as_str()))
        .collect();
    for p in &plan.positions {
        features.push(feature(
            GeometryValue::Point {
                coordinates: at(Point::new(p.x, p.y)),
            },
            properties(vec![
                ("kind", "position".into()),
                ("id", p.id.clone().into()),
                ("region", p.region.clone().into()),
                ("edge", p.edge.into()),
                ("uav", host.get(p.id.as_str()).map(|s| s.to_string()).into()),
            ]),
        ));
    }
    for m in &plan.moves {
        features.push(feature(
            GeometryValue::LineString {
                coordinates: vec![at(m.from), at(m.to)],
            },
            properties(vec![
                ("kind", "move".into()),
                ("uav", m.uav.clone().into()),
                ("position", m.position.clone().into()),
                ("depart", m.depart.into()),
                ("arrive", m.arrive.into()),
                ("distance", m.distance.into()),
                ("delay", m.delay.into()),
                ("layer", m.trajectory().layer.into()),
            ]),
        ));
    }
    let mut member = JsonObject::new();
    member.insert("solver".into(), plan.solver.name().into());
    member.insert("sensing_range".into(), plan.sensing_range.into());
    member.insert("safety_distance".into(), plan.safety_distance.into());
    member.insert("speed".into(), plan.speed.into());
    match place.0 {
        Some(frame) => {
            member.insert(
                "frame".into(),
                serde_json::to_value(frame).expect("plain data"),
            );
        }
        None => {
            member.insert(
                "crs_note".into(),
                "coordinates are the plan's local metres (x east, y north), not longitude and latitude: the plan has no geographic frame".into(),
            );
        }
    }
    crate::plan::scenario::geojson::collection_text(&JsonValue::Object(member), &features)
        .into_bytes()
}
