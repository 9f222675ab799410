//! One UAV's mission as MAVLink items, shared by the QGroundControl
//! ([`super::qgc`]) and `QGC WPL` ([`super::wpl`]) writers.
//!
//! | # | command | frame | parameters |
//! |---|---|---|---|
//! | 1 | `MAV_CMD_NAV_TAKEOFF` (22) | 3, relative altitude | over the start, to the formation altitude |
//! | 2 | `MAV_CMD_DO_CHANGE_SPEED` (178) | 2, mission | ground speed (1), the move's own speed, throttle unchanged (−1) |
//! | 3 | `MAV_CMD_NAV_LOITER_TIME` (19) | 3 | at the start, for the departure delay (only when there is one) |
//! | 4 | `MAV_CMD_NAV_WAYPOINT` (16) | 3 | at the position, hold time `--hold` |
//!
//! A move on a transit layer adds, before the last item, the climb and
//! descent speeds (`DO_CHANGE_SPEED` types 2 and 3) and two waypoints at
//! the layer's altitude: over the start (the climb) and over the position
//! (the leg); the last waypoint then is the descent.
//!
//! The speed is the move's own, its distance over its flight time: the
//! scenario's speed for `same-speed` plans, slower for the UAVs of a
//! `synchronized` plan that must all arrive together (flying them at the
//! scenario's speed would break the plan's timing, and with it its
//! separation).
//!
//! The delay is a loiter-time item rather than `MAV_CMD_NAV_DELAY`
//! because it is a place as well as a time: the UAV holds *at its start*,
//! where the plan has it wait, and MAVSDK's mission plugin reads it back
//! as a loiter time. Yaw is left to the vehicle (NaN, written `null` in
//! QGroundControl files). The mission ends at the position: PX4 and
//! ArduPilot hover at the last waypoint.
//!
//! The geofence is an inclusion polygon: the convex hull of the UAV's
//! region and its start, grown by the fence margin (the hull of a
//! regular octagon around each corner, circumscribing the margin's disk).
//! Not the bare region: a UAV that starts outside its region, or a
//! position on the region's boundary, would breach that fence at once.
//! The fence's sides are straight in longitude and latitude, where an
//! autopilot tests them, and so bow away from their chords in the plane
//! ([`GeoFrame::side_bow`]); the margin is therefore at least
//! [`FENCE_SLACK`] plus 1.5 times the largest bow of the fence's sides, so
//! that every waypoint lies strictly inside the fence as written, even
//! with `--fence-margin 0` (where the start and the position are corners
//! of the hull, and rounding alone put 9 of 92 of them outside).

use super::{ExportError, ExportOptions};
use crate::barrier::Terrain;
use crate::geometry::Point;
use crate::geometry::frame::GeoFrame;
use crate::plan::{Move, Plan};

/// `MAV_CMD_NAV_WAYPOINT`.
pub const NAV_WAYPOINT: u16 = 16;
/// `MAV_CMD_NAV_LOITER_TIME`.
pub const NAV_LOITER_TIME: u16 = 19;
/// `MAV_CMD_NAV_TAKEOFF`.
pub const NAV_TAKEOFF: u16 = 22;
/// `MAV_CMD_DO_CHANGE_SPEED`.
pub const DO_CHANGE_SPEED: u16 = 178;
/// `MAV_FRAME_GLOBAL` (home: altitude above mean sea level).
pub const FRAME_GLOBAL: u8 = 0;
/// `MAV_FRAME_MISSION` (commands that are not places).
pub const FRAME_MISSION: u8 = 2;
/// `MAV_FRAME_GLOBAL_RELATIVE_ALT`.
pub const FRAME_RELATIVE_ALT: u8 = 3;

/// One mission item: a command, its frame and its seven parameters
/// (`None` is NaN: "leave as is").
#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    /// `MAV_CMD`.
    pub command: u16,
    /// `MAV_FRAME`.
    pub frame: u8,
    /// `param1` … `param4`, then latitude, longitude, altitude.
    pub params: [Option<f64>; 7],
}

impl Item {
    /// True when the item is a place (latitude, longitude, altitude).
    pub fn is_place(&self) -> bool {
        self.frame == FRAME_RELATIVE_ALT
    }
}

/// One UAV's mission.
#[derive(Clone, Debug, PartialEq)]
pub struct Mission {
    /// The UAV.
    pub uav: String,
    /// Home: `[latitude, longitude, altitude]` (the start, at the frame's
    /// height).
    pub home: [f64; 3],
    /// The move's speed, m/s (its distance over its flight time).
    pub speed: f64,
    /// The items, in order (numbered from 1; 0 is home).
    pub items: Vec<Item>,
    /// The inclusion fence, `[latitude, longitude]`, counter-clockwise,
    /// not closed.
    pub fence: Vec<[f64; 2]>,
}

/// The corners of the convex hull of `points`, counter-clockwise (geo's
/// hull over exact orientation).
fn hull(points: &[Point]) -> Vec<Point> {
    use geo::ConvexHull;
    let multi = geo::MultiPoint::from(
        points
            .iter()
            .map(|p| geo::Point::new(p.x, p.y))
            .collect::<Vec<_>>(),
    );
    let h = multi.convex_hull();
    let mut corners: Vec<Point> = h
        .exterior()
        .0
        .iter()
        .map(|c| Point::new(c.x, c.y))
        .collect();
    if corners.len() > 1 && corners.first() == corners.last() {
        corners.pop();
    }
    corners
}

/// The least distance between a waypoint and its fence, metres, beyond the
/// bow of the fence's sides.
pub const FENCE_SLACK: f64 = 0.01;

/// The fence around `corners` and `start`, at least `margin` outside, and
/// far enough that its sides drawn straight in longitude and latitude still
/// hold every one of them strictly inside (see the module documentation).
fn fence_in(frame: &GeoFrame, corners: &[Point], start: Point, margin: f64) -> Vec<Point> {
    let bow = |ring: &[Point]| {
        (0..ring.len())
            .map(|k| frame.side_bow(ring[k], ring[(k + 1) % ring.len()]))
            .fold(0.0, f64::max)
    };
    let first = fence(corners, start, margin);
    let need = FENCE_SLACK + 1.5 * bow(&first);
    if margin >= need {
        first
    } else {
        fence(corners, start, need)
    }
}

/// The fence around `corners` and `start`, `margin` outside.
fn fence(corners: &[Point], start: Point, margin: f64) -> Vec<Point> {
    let mut points: Vec<Point> = corners.iter().copied().chain([start]).collect();
    if margin > 0.0 {
        // A regular octagon of circumradius margin / cos(π/8) contains the
        // margin's disk.
        let radius = margin / (std::f64::consts::PI / 8.0).cos();
        points = points
            .iter()
            .flat_map(|p| {
                (0..8).map(move |k| {
                    let a = k as f64 * std::f64::consts::FRAC_PI_4;
                    Point::new(p.x + radius * a.cos(), p.y + radius * a.sin())
                })
            })
            .collect();
    }
    hull(&points)
}

impl Mission {
    /// The mission of move `m` of `plan` (its regions drawn from `field`),
    /// with its geofence when `fenced` (QGroundControl files carry one,
    /// WPL files do not).
    ///
    /// # Errors
    /// [`ExportError::Plan`] when the move's position names no region of
    /// the plan, or a fence cannot be written in plain longitude and
    /// latitude.
    pub fn of(
        plan: &Plan,
        m: &Move,
        terrain: &Terrain,
        frame: GeoFrame,
        options: &ExportOptions,
        fenced: bool,
    ) -> Result<Mission, ExportError> {
        let lat_lon = |p: Point| {
            let (lon, lat) = frame.to_geodetic(p);
            (lat, lon)
        };
        let alt = options.altitude;
        let trajectory = m.trajectory();
        // The leg's own time: the flight less the climb and the descent.
        let flight = m.arrive - m.depart - 2.0 * trajectory.climb;
        let speed = if flight > 0.0 && m.distance > 0.0 {
            // Its own speed (a mixed fleet flies several), bounded for a
            // plan exported unverified.
            (m.distance / flight).min(crate::plan::scenario::MAX_SPEED)
        } else {
            plan.speed
        };
        let place_at = |command: u16, first: [Option<f64>; 4], p: Point, z: f64| {
            let (lat, lon) = lat_lon(p);
            Item {
                command,
                frame: FRAME_RELATIVE_ALT,
                params: [
                    first[0],
                    first[1],
                    first[2],
                    first[3],
                    Some(lat),
                    Some(lon),
                    Some(z),
                ],
            }
        };
        let place =
            |command: u16, first: [Option<f64>; 4], p: Point| place_at(command, first, p, alt);
        let mut items = vec![
            place(NAV_TAKEOFF, [Some(0.0), Some(0.0), Some(0.0), None], m.from),
            Item {
                command: DO_CHANGE_SPEED,
                frame: FRAME_MISSION,
                params: [
                    Some(1.0),
                    Some(speed),
                    Some(-1.0),
                    Some(0.0),
                    Some(0.0),
                    Some(0.0),
                    Some(0.0),
                ],
            },
        ];
        if m.depart > 0.0 {
            items.push(place(
                NAV_LOITER_TIME,
                [Some(m.depart), Some(0.0), Some(0.0), Some(0.0)],
                m.from,
            ));
        }
        if trajectory.layer != 0.0 {
            // Up over the start at the plan's vertical speed, the leg on the
            // layer, down over the position.
            let vertical = trajectory.layer.abs() / trajectory.climb;
            for kind in [2.0, 3.0] {
                items.push(Item {
                    command: DO_CHANGE_SPEED,
                    frame: FRAME_MISSION,
                    params: [
                        Some(kind),
                        Some(vertical),
                        Some(-1.0),
                        Some(0.0),
                        Some(0.0),
                        Some(0.0),
                        Some(0.0),
                    ],
                });
            }
            let top = alt + trajectory.layer;
            let pass = [Some(0.0), Some(0.0), Some(0.0), None];
            items.push(place_at(NAV_WAYPOINT, pass, m.from, top));
            items.push(place_at(NAV_WAYPOINT, pass, m.to, top));
        }
        items.push(place(
            NAV_WAYPOINT,
            [Some(options.hold), Some(0.0), Some(0.0), None],
            m.to,
        ));
        let fence = if fenced {
            // The fence: the region of the move's position (else every region).
            let region = plan
                .positions
                .iter()
                .find(|p| p.id == m.position)
                .and_then(|p| p.region.as_deref());
            let sites: Vec<_> = terrain
                .sites
                .iter()
                .filter(|s| region.is_none_or(|id| s.region.id == id))
                .collect();
            if sites.is_empty() {
                return Err(ExportError::Plan(format!(
                    "move of {}: position {} names region {:?}, which the plan does not have",
                    m.uav,
                    m.position,
                    region.unwrap_or_default()
                )));
            }
            let corners: Vec<Point> = sites
                .iter()
                .flat_map(|s| s.region.polygon().corners().iter().copied())
                .chain([m.to])
                .collect();
            let fence: Vec<[f64; 2]> = fence_in(&frame, &corners, m.from, options.fence_margin)
                .into_iter()
                .map(|p| {
                    let (lat, lon) = lat_lon(p);
                    [lat, lon]
                })
                .collect();
            let lon_lat: Vec<[f64; 2]> = fence.iter().map(|&[lat, lon]| [lon, lat]).collect();
            crate::geometry::frame::ring_is_plain(&lon_lat).map_err(|e| {
                ExportError::Plan(format!(
                    "move of {}: the geofence {e}; QGroundControl fences are plain longitude and latitude",
                    m.uav
                ))
            })?;
            fence
        } else {
            Vec::new()
        };
        let (lat, lon) = lat_lon(m.from);
        Ok(Mission {
            uav: m.uav.clone(),
            home: [lat, lon, frame.height],
            speed,
            items,
            fence,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fence_holds_the_region_and_start_with_the_margin() {
        let square = [
            Point::new(0.0, 0.0),
            Point::new(100.0, 0.0),
            Point::new(100.0, 100.0),
            Point::new(0.0, 100.0),
        ];
        let f = fence(&square, Point::new(50.0, -40.0), 10.0);
        let poly = crate::geometry::polygon::Polygon::new(f.clone()).unwrap();
        // Every point within 10 m of a corner or the start is inside.
        for c in square.iter().chain([&Point::new(50.0, -40.0)]) {
            for k in 0..64 {
                let a = k as f64 / 64.0 * std::f64::consts::TAU;
                let p = Point::new(c.x + 9.999 * a.cos(), c.y + 9.999 * a.sin());
                assert!(poly.contains(p), "{p:?}");
            }
        }
        // And nothing much farther: the hull of the octagons.
        assert!(!poly.contains(Point::new(50.0, -51.0)));
        assert!(!poly.contains(Point::new(-11.0, 50.0)));
        // No margin: exactly the hull.
        assert_eq!(fence(&square, Point::new(50.0, 50.0), 0.0).len(), 4);
    }
}
