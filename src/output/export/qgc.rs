//! QGroundControl `.plan` files (JSON), as QGroundControl saves them and
//! as MAVSDK's `import_qgroundcontrol_mission` reads them.
//!
//! ```json
//! {"fileType": "Plan", "version": 1, "groundStation": "cofre",
//!  "mission": {"version": 2, "firmwareType": 12, "vehicleType": 2,
//!              "cruiseSpeed": 10, "hoverSpeed": 10, "globalPlanAltitudeMode": 1,
//!              "plannedHomePosition": [48.30, 1.62, 0.0],
//!              "items": [{"type": "SimpleItem", "autoContinue": true, "command": 22,
//!                         "doJumpId": 1, "frame": 3,
//!                         "params": [0, 0, 0, null, 48.30, 1.62, 40],
//!                         "AMSLAltAboveTerrain": null, "Altitude": 40, "AltitudeMode": 1}]},
//!  "geoFence": {"version": 2, "circles": [],
//!               "polygons": [{"version": 1, "inclusion": true, "polygon": [[48.30, 1.62], …]}]},
//!  "rallyPoints": {"version": 2, "points": []}}
//! ```
//! Facts from QGroundControl's `PlanMasterController`, `MissionController`
//! (mission version 2: `firmwareType` and `plannedHomePosition` required,
//! home `[lat, lon, alt AMSL]`), `GeoFenceController` (fence version 2,
//! `circles` and `polygons` required, vertices `[lat, lon]`, not closed,
//! polygon version 1), `RallyPointController` (version 2: MAVSDK reads no
//! other), and MAVSDK's `mission_import.cpp` (integer versions, `geoFence`
//! and `rallyPoints` both required). `firmwareType` 12 is PX4 and
//! `vehicleType` 2 a quadrotor; `AltitudeMode` 1 is QGroundControl's
//! "relative to home", matching frame 3.

use super::mission::Mission;
use serde::{Deserialize, Serialize};

/// A `.plan` file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct PlanFile {
    /// Always `"Plan"`.
    pub file_type: String,
    /// Always 1.
    pub version: u32,
    /// Who wrote it.
    pub ground_station: String,
    /// The mission.
    pub mission: MissionBlock,
    /// The geofence.
    pub geo_fence: GeoFence,
    /// Rally points (none).
    pub rally_points: RallyPoints,
}

/// The `mission` object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct MissionBlock {
    /// Always 2.
    pub version: u32,
    /// `MAV_AUTOPILOT` (12: PX4).
    pub firmware_type: u32,
    /// `MAV_TYPE` (2: quadrotor).
    pub vehicle_type: u32,
    /// m/s.
    pub cruise_speed: f64,
    /// m/s.
    pub hover_speed: f64,
    /// QGroundControl's altitude mode (1: relative to home).
    pub global_plan_altitude_mode: u32,
    /// `[latitude, longitude, altitude AMSL]`.
    pub planned_home_position: [f64; 3],
    /// The items.
    pub items: Vec<SimpleItem>,
}

/// One `SimpleItem`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimpleItem {
    /// Always `"SimpleItem"`.
    #[serde(rename = "type")]
    pub kind: String,
    /// Continue to the next item.
    #[serde(rename = "autoContinue")]
    pub auto_continue: bool,
    /// `MAV_CMD`.
    pub command: u16,
    /// The item's number (1, 2, …).
    #[serde(rename = "doJumpId")]
    pub do_jump_id: u32,
    /// `MAV_FRAME`.
    pub frame: u8,
    /// Seven parameters; `null` is NaN.
    pub params: [Option<f64>; 7],
    /// QGroundControl's altitude keys, on places only.
    #[serde(flatten, default, skip_serializing_if = "Option::is_none")]
    pub altitude: Option<AltitudeKeys>,
}

/// The three altitude keys QGroundControl writes together.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AltitudeKeys {
    /// Unknown terrain height: `null`.
    #[serde(rename = "AMSLAltAboveTerrain")]
    pub amsl_above_terrain: Option<f64>,
    /// Metres, in `AltitudeMode`.
    #[serde(rename = "Altitude")]
    pub altitude: f64,
    /// 1: relative to home.
    #[serde(rename = "AltitudeMode")]
    pub altitude_mode: u32,
}

/// The `geoFence` object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GeoFence {
    /// Always 2.
    pub version: u32,
    /// None.
    pub circles: Vec<serde_json::Value>,
    /// The fence polygons.
    pub polygons: Vec<FencePolygon>,
}

/// One fence polygon.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FencePolygon {
    /// Always 1.
    pub version: u32,
    /// Inside is allowed.
    pub inclusion: bool,
    /// `[latitude, longitude]` corners, not closed.
    pub polygon: Vec<[f64; 2]>,
}

/// The `rallyPoints` object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RallyPoints {
    /// Always 2.
    pub version: u32,
    /// `[latitude, longitude, altitude]` (none).
    pub points: Vec<[f64; 3]>,
}

/// The `.plan` file of `mission`.
///
/// # Examples
/// ```
/// use cofre::output::export::mission::{Item, Mission, NAV_WAYPOINT};
/// use cofre::output::export::qgc::{file, write};
/// let m = Mission { uav: "u1".into(), home: [48.3, 1.6, 0.0], speed: 10.0,
///     items: vec![Item { command: NAV_WAYPOINT, frame: 3,
///         params: [Some(0.0), Some(0.0), Some(0.0), None, Some(48.31), Some(1.61), Some(40.0)] }],
///     fence: vec![[48.2, 1.5], [48.2, 1.7], [48.4, 1.7]] };
/// let text = String::from_utf8(write(&m)).unwrap();
/// assert!(text.contains("\"fileType\": \"Plan\"") && text.contains("null"));
/// assert_eq!(file(&m).mission.items[0].do_jump_id, 1);
/// ```
pub fn file(mission: &Mission) -> PlanFile {
    PlanFile {
        file_type: "Plan".into(),
        version: 1,
        ground_station: "cofre".into(),
        mission: MissionBlock {
            version: 2,
            firmware_type: 12,
            vehicle_type: 2,
            cruise_speed: mission.speed,
            hover_speed: mission.speed,
            global_plan_altitude_mode: 1,
            planned_home_position: mission.home,
            items: mission
                .items
                .iter()
                .enumerate()
                .map(|(i, item)| SimpleItem {
                    kind: "SimpleItem".into(),
                    auto_continue: true,
                    command: item.command,
                    do_jump_id: i as u32 + 1,
                    frame: item.frame,
                    params: item.params,
                    altitude: item.is_place().then(|| AltitudeKeys {
                        amsl_above_terrain: None,
                        altitude: item.params[6].unwrap_or(0.0),
                        altitude_mode: 1,
                    }),
                })
                .collect(),
        },
        geo_fence: GeoFence {
            version: 2,
            circles: Vec::new(),
            polygons: vec![FencePolygon {
                version: 1,
                inclusion: true,
                polygon: mission.fence.clone(),
            }],
        },
        rally_points: RallyPoints {
            version: 2,
            points: Vec::new(),
        },
    }
}

/// The `.plan` file's bytes.
pub fn write(mission: &Mission) -> Vec<u8> {
    let mut text = serde_json::to_string_pretty(&file(mission)).expect("plain data");
    text.push('\n');
    text.into_bytes()
}
