//! A local east-north-up frame on the WGS 84 ellipsoid: how longitude and
//! latitude become the metres everything else works in, and back.
//!
//! # The projection
//! A [`GeoFrame`] is a point on the ellipsoid (its *origin*: longitude,
//! latitude, ellipsoidal height `h₀`). A place at longitude λ and latitude
//! φ is taken at height `h₀`, converted geodetic → ECEF → ENU around the
//! origin (the exact rotation of the Earth-centred frame, by the
//! [`map_3d`] crate, not a spherical or flat-earth formula), and its up
//! component is dropped: `(x, y) = (east, north)`. This is the orthographic
//! projection of the height-`h₀` surface onto the origin's tangent plane.
//! The inverse takes `(east, north)` and finds the up component at which
//! that line along the origin's vertical meets the height-`h₀` surface
//! (Newton's method on the height; three steps reach a nanometre), then
//! converts back to geodetic.
//!
//! # How honest the plane is
//! The projection is linear in ECEF (a rotation followed by dropping one
//! axis), so a planar distance is never longer than the straight-line
//! distance between the two places: **separations hold on the Earth at
//! least as well as in the plane**. The other way, a segment of the surface
//! at tilt θ to the tangent plane shrinks by cos θ; within
//! [`MAX_RADIUS`] of the origin the surface tilts by at most
//! `MAX_RADIUS / 6,335 km` (the least radius of curvature of WGS 84, at
//! the equator's meridian), so true distances exceed planar ones by a
//! factor of at most [`MAX_SCALE_ERROR`] `= 1/cos(50 km / 6,335 km) − 1 ≈
//! 3.2·10⁻⁵` (3 mm per 100 m of sensing range). Scenarios reject any place
//! farther than [`MAX_RADIUS`] from the origin.
//!
//! # Examples
//! ```
//! use cofre::geometry::frame::GeoFrame;
//! let frame = GeoFrame::new(8.5456, 47.3977, 0.0).unwrap();
//! let p = frame.to_local(8.5556, 47.3977);
//! assert!((p.x - 754.9).abs() < 0.1 && p.y.abs() < 0.1); // 0.01° east is N·cos φ·Δλ ≈ 754.9 m here
//! let (lon, lat) = frame.to_geodetic(p);
//! assert!((lon - 8.5556).abs() < 1e-9 && (lat - 47.3977).abs() < 1e-9);
//! ```

use crate::geometry::Point;
use map_3d::Ellipsoid;
use serde::{Deserialize, Serialize};

/// The farthest a place may lie from a frame's origin, metres (50 km).
pub const MAX_RADIUS: f64 = 50_000.0;

/// The least radius of curvature of the WGS 84 ellipsoid (meridional, at
/// the equator: `a(1 − e²)`), metres.
const MIN_CURVATURE_RADIUS: f64 = 6_335_439.0;

/// Bound on `true distance / planar distance − 1` within [`MAX_RADIUS`]
/// (see the module documentation).
pub const MAX_SCALE_ERROR: f64 = 3.2e-5;

/// The largest ellipsoidal height of an origin, metres (above any summit,
/// below low orbit).
pub const MAX_HEIGHT: f64 = 100_000.0;

/// A local east-north-up frame: its origin on WGS 84.
///
/// Written in plans and scenarios as
/// `{"longitude": 8.5456, "latitude": 47.3977, "height": 0.0}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeoFrame {
    /// Longitude of the origin, degrees east, in [−180, 180].
    pub longitude: f64,
    /// Latitude of the origin, degrees north, in [−90, 90].
    pub latitude: f64,
    /// Ellipsoidal height of the origin (and of every place the frame
    /// converts), metres.
    #[serde(default)]
    pub height: f64,
}

/// A coordinate no frame can take.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FrameError {
    /// A longitude outside [−180, 180] or not finite.
    #[error("longitude {0} is outside [-180, 180]")]
    Longitude(f64),
    /// A latitude outside [−90, 90] or not finite.
    #[error("latitude {0} is outside [-90, 90]")]
    Latitude(f64),
    /// A height outside ±[`MAX_HEIGHT`] or not finite.
    #[error("height {0} is outside [-{MAX_HEIGHT}, {MAX_HEIGHT}] metres")]
    Height(f64),
}

/// Checks a longitude and latitude, in degrees.
///
/// # Errors
/// [`FrameError::Longitude`] or [`FrameError::Latitude`] for a value out of
/// range or not finite.
///
/// # Examples
/// ```
/// use cofre::geometry::frame::check_lon_lat;
/// assert!(check_lon_lat(180.0, -90.0).is_ok());
/// assert!(check_lon_lat(180.5, 0.0).is_err());
/// ```
pub fn check_lon_lat(longitude: f64, latitude: f64) -> Result<(), FrameError> {
    if !(-180.0..=180.0).contains(&longitude) {
        return Err(FrameError::Longitude(longitude));
    }
    if !(-90.0..=90.0).contains(&latitude) {
        return Err(FrameError::Latitude(latitude));
    }
    Ok(())
}

impl GeoFrame {
    /// A frame at `longitude`, `latitude` (degrees) and ellipsoidal
    /// `height` (metres).
    ///
    /// # Errors
    /// A [`FrameError`] for a coordinate out of range or not finite.
    ///
    /// # Examples
    /// ```
    /// use cofre::geometry::frame::GeoFrame;
    /// assert!(GeoFrame::new(0.0, 91.0, 0.0).is_err());
    /// ```
    pub fn new(longitude: f64, latitude: f64, height: f64) -> Result<GeoFrame, FrameError> {
        let frame = GeoFrame {
            longitude,
            latitude,
            height,
        };
        frame.check()?;
        Ok(frame)
    }

    /// Checks the origin (for frames read from files).
    ///
    /// # Errors
    /// As [`GeoFrame::new`].
    pub fn check(&self) -> Result<(), FrameError> {
        check_lon_lat(self.longitude, self.latitude)?;
        if !(-MAX_HEIGHT..=MAX_HEIGHT).contains(&self.height) {
            return Err(FrameError::Height(self.height));
        }
        Ok(())
    }

    /// East, north and up of a place at `longitude`, `latitude` and the
    /// frame's height, metres.
    fn enu(&self, longitude: f64, latitude: f64) -> (f64, f64, f64) {
        map_3d::geodetic2enu(
            latitude.to_radians(),
            longitude.to_radians(),
            self.height,
            self.latitude.to_radians(),
            self.longitude.to_radians(),
            self.height,
            Ellipsoid::WGS84,
        )
    }

    /// The place at `longitude`, `latitude` (degrees) in the frame's plane:
    /// `x` east, `y` north, metres.
    ///
    /// # Examples
    /// ```
    /// use cofre::geometry::frame::GeoFrame;
    /// let f = GeoFrame::new(0.0, 0.0, 0.0).unwrap();
    /// let p = f.to_local(0.0, 0.001);
    /// assert!((p.y - 110.574).abs() < 0.01 && p.x.abs() < 1e-9);
    /// ```
    pub fn to_local(&self, longitude: f64, latitude: f64) -> Point {
        let (e, n, _) = self.enu(longitude, latitude);
        Point::new(e, n)
    }

    /// How far the place at `longitude`, `latitude` is from the origin in
    /// a straight line, metres (what [`MAX_RADIUS`] bounds: unlike the
    /// planar distance, it also grows for places on the far side of the
    /// Earth, which project onto the plane near the origin).
    pub fn chord_from_origin(&self, longitude: f64, latitude: f64) -> f64 {
        let (e, n, u) = self.enu(longitude, latitude);
        (e * e + n * n + u * u).sqrt()
    }

    /// The place whose projection is `p`, as `(longitude, latitude)` in
    /// degrees (longitude in [−180, 180]), at the frame's height.
    ///
    /// Accurate to well under a millimetre within [`MAX_RADIUS`] (tested
    /// over a 20 km region at several latitudes); `p` must lie within the
    /// Earth's radius of the origin.
    ///
    /// # Examples
    /// ```
    /// use cofre::geometry::{Point, frame::GeoFrame};
    /// let f = GeoFrame::new(-179.99, 10.0, 0.0).unwrap();
    /// let (lon, lat) = f.to_geodetic(Point::new(5000.0, 0.0));
    /// assert!(lon < -179.0 || lon > 179.0); // across the antimeridian
    /// ```
    pub fn to_geodetic(&self, p: Point) -> (f64, f64) {
        let (lat0, lon0) = (self.latitude.to_radians(), self.longitude.to_radians());
        // Along the origin's vertical: height grows with `up` at a rate of
        // cos(tilt) ≈ 1, so Newton's step is the height error.
        let mut up = -(p.x * p.x + p.y * p.y) / (2.0 * MIN_CURVATURE_RADIUS);
        let mut place = (lat0, lon0, self.height);
        for _ in 0..4 {
            place = map_3d::enu2geodetic(p.x, p.y, up, lat0, lon0, self.height, Ellipsoid::WGS84);
            let error = place.2 - self.height;
            up -= error;
            if error.abs() < 1e-9 {
                break;
            }
        }
        let (lat, lon, _) = place;
        let mut lon = lon.to_degrees();
        if lon > 180.0 {
            lon -= 360.0;
        } else if lon < -180.0 {
            lon += 360.0;
        }
        (lon, lat.to_degrees().clamp(-90.0, 90.0))
    }

    /// How far a side drawn straight in longitude and latitude (as GeoJSON
    /// draws every side, RFC 7946 §3.1.1) between the places at `p` and `q`
    /// bows away from the chord `pq` in this frame's plane: the largest
    /// distance from the chord of the side's places at a quarter, half and
    /// three quarters of the way (the bow of so short an arc is a parabola
    /// to well under a millimetre, largest at the middle). A side along a
    /// meridian does not bow; one along a parallel bows by about
    /// `L² tan φ / 8R` (0.4 m for 4.5 km at 47°N). Two fields a GIS snapped
    /// together along a parallel, with corners in different places, share
    /// the parallel but not their chords: this is how far they may overlap.
    ///
    /// # Examples
    /// ```
    /// use cofre::geometry::frame::GeoFrame;
    /// let f = GeoFrame::new(8.53, 47.39, 0.0).unwrap();
    /// let (p, q) = (f.to_local(8.50, 47.40), f.to_local(8.56, 47.40));
    /// let bow = f.side_bow(p, q);
    /// assert!(bow > 0.3 && bow < 0.6, "{bow}"); // 4.5 km along 47.4°N
    /// let (p, q) = (f.to_local(8.50, 47.38), f.to_local(8.50, 47.40));
    /// assert!(f.side_bow(p, q) < 1e-3); // a meridian
    /// ```
    pub fn side_bow(&self, p: Point, q: Point) -> f64 {
        let (a, b) = (self.to_geodetic(p), self.to_geodetic(q));
        // The short way round across the antimeridian.
        let mut dlon = b.0 - a.0;
        if dlon > 180.0 {
            dlon -= 360.0;
        } else if dlon < -180.0 {
            dlon += 360.0;
        }
        let chord = crate::geometry::Segment::new(p, q);
        [0.25, 0.5, 0.75]
            .iter()
            .map(|t| {
                let place = self.to_local(a.0 + t * dlon, a.1 + t * (b.1 - a.1));
                chord.distance_to(place)
            })
            .fold(0.0, f64::max)
    }

    /// The frame at the centroid of `polygons` (each a ring of `[longitude,
    /// latitude]` corners), at `height`: the area-weighted centroid of their
    /// projections in a first frame at the first corner, taken back to
    /// longitude and latitude. `None` when there is no corner.
    ///
    /// # Examples
    /// ```
    /// use cofre::geometry::frame::GeoFrame;
    /// let square = vec![[10.0, 50.0], [10.01, 50.0], [10.01, 50.01], [10.0, 50.01]];
    /// let f = GeoFrame::centred_on(&[square], 0.0).unwrap();
    /// assert!((f.longitude - 10.005).abs() < 1e-6 && (f.latitude - 50.005).abs() < 1e-5);
    /// ```
    pub fn centred_on(polygons: &[Vec<[f64; 2]>], height: f64) -> Option<GeoFrame> {
        let first = polygons.iter().flatten().next()?;
        let provisional = GeoFrame {
            longitude: first[0],
            latitude: first[1],
            height,
        };
        let rings: Vec<Vec<Point>> = polygons
            .iter()
            .map(|ring| {
                ring.iter()
                    .map(|c| provisional.to_local(c[0], c[1]))
                    .collect()
            })
            .collect();
        let (mut area, mut cx, mut cy, mut magnitude) = (0.0, 0.0, 0.0, 0.0);
        let (mut sx, mut sy, mut count) = (0.0, 0.0, 0.0);
        for ring in &rings {
            for (i, a) in ring.iter().enumerate() {
                let b = ring[(i + 1) % ring.len()];
                let cross = a.x * b.y - b.x * a.y;
                area += cross;
                magnitude += cross.abs();
                cx += (a.x + b.x) * cross;
                cy += (a.y + b.y) * cross;
                sx += a.x;
                sy += a.y;
                count += 1.0;
            }
        }
        // Shoelace centroid; the corners' mean when the area vanishes, to
        // rounding (a bow-tie's two lobes cancel: dividing by what is left
        // of them would put the origin anywhere, the antipode included).
        let centre = if area.abs() > 1e-9 * magnitude {
            Point::new(cx / (3.0 * area), cy / (3.0 * area))
        } else {
            Point::new(sx / count, sy / count)
        };
        let (longitude, latitude) = provisional.to_geodetic(centre);
        Some(GeoFrame {
            longitude,
            latitude,
            height,
        })
    }
}

/// Why a ring of `[longitude, latitude]` corners cannot be written as
/// plain longitude and latitude.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum RingProblem {
    /// A side crosses the ±180° meridian (RFC 7946 would split the ring; a
    /// QGroundControl fence cannot be split).
    #[error("crosses the antimeridian (±180° longitude)")]
    Antimeridian,
    /// The ring goes around a pole.
    #[error("goes around a pole")]
    Pole,
}

/// Checks that a ring (not closed) can be drawn in plain longitude and
/// latitude: no side crosses the antimeridian (taking each side the short
/// way round) and the ring does not wind around a pole.
///
/// # Examples
/// ```
/// use cofre::geometry::frame::{ring_is_plain, RingProblem};
/// assert_eq!(ring_is_plain(&[[10.0, 50.0], [10.1, 50.0], [10.1, 50.1]]), Ok(()));
/// assert_eq!(ring_is_plain(&[[179.9, 0.0], [-179.9, 0.0], [-179.9, 0.1]]), Err(RingProblem::Antimeridian));
/// let around: Vec<[f64; 2]> = (0..8).map(|k| [k as f64 * 45.0 - 180.0, 89.9]).collect();
/// assert_eq!(ring_is_plain(&around), Err(RingProblem::Pole));
/// ```
pub fn ring_is_plain(ring: &[[f64; 2]]) -> Result<(), RingProblem> {
    // Each side the short way round; a ring around a pole winds 360°.
    let mut winding = 0.0;
    let mut crossing = false;
    for (i, a) in ring.iter().enumerate() {
        let b = ring[(i + 1) % ring.len()];
        let raw = b[0] - a[0];
        let short = raw - 360.0 * (raw / 360.0).round();
        crossing |= (raw - short).abs() > 1e-9;
        winding += short;
    }
    if winding.abs() > 180.0 {
        Err(RingProblem::Pole)
    } else if crossing {
        Err(RingProblem::Antimeridian)
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ECEF of a geodetic place, metres.
    fn ecef(lon: f64, lat: f64, h: f64) -> (f64, f64, f64) {
        map_3d::geodetic2ecef(lat.to_radians(), lon.to_radians(), h, Ellipsoid::WGS84)
    }

    fn apart(a: (f64, f64, f64), b: (f64, f64, f64)) -> f64 {
        ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2) + (a.2 - b.2).powi(2)).sqrt()
    }

    #[test]
    fn a_bow_tie_is_centred_among_its_corners() {
        // Its two lobes cancel to rounding; the shoelace centroid put the
        // origin at the antipode (found by a hostile review).
        let tie = vec![[1.60, 48.30], [1.62, 48.32], [1.62, 48.30], [1.60, 48.32]];
        let f = GeoFrame::centred_on(&[tie], 0.0).unwrap();
        assert!((f.longitude - 1.61).abs() < 1e-3, "{f:?}");
        assert!((f.latitude - 48.31).abs() < 1e-3, "{f:?}");
    }

    #[test]
    fn round_trip_within_a_millimetre_over_20_km() {
        // Origins at the equator, mid-latitudes, the antimeridian, high
        // latitudes and near the pole; places on a 21 × 21 grid spanning
        // ±10 km, taken lon/lat → ENU → lon/lat, compared in ECEF.
        for &(lon0, lat0) in &[
            (0.0, 0.0),
            (8.5456, 47.3977),
            (-122.4, 37.8),
            (179.95, -16.5),
            (-179.99, 65.0),
            (25.0, 89.9),
        ] {
            let frame = GeoFrame::new(lon0, lat0, 350.0).unwrap();
            let mut worst: f64 = 0.0;
            for i in -10..=10 {
                for j in -10..=10 {
                    let p = Point::new(i as f64 * 1000.0, j as f64 * 1000.0);
                    let (lon, lat) = frame.to_geodetic(p);
                    assert!((-180.0..=180.0).contains(&lon), "{lon}");
                    let q = frame.to_local(lon, lat);
                    assert!(p.distance(q) < 1e-3, "{p:?} → {q:?} at {lon0},{lat0}");
                    // And the geodetic place itself: through the plane and back.
                    let (lon2, lat2) = frame.to_geodetic(frame.to_local(lon, lat));
                    worst = worst.max(apart(ecef(lon, lat, 350.0), ecef(lon2, lat2, 350.0)));
                }
            }
            assert!(worst < 1e-3, "{worst} m at {lon0},{lat0}");
        }
    }

    #[test]
    fn planar_distances_never_exceed_true_ones_and_stay_within_the_bound() {
        let frame = GeoFrame::new(-3.7, 40.4, 600.0).unwrap();
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * MAX_RADIUS / 2f64.sqrt()
        };
        for _ in 0..2000 {
            let (a, b) = (Point::new(next(), next()), Point::new(next(), next()));
            let (la, pa) = frame.to_geodetic(a);
            let (lb, pb) = frame.to_geodetic(b);
            let chord = apart(ecef(la, pa, 600.0), ecef(lb, pb, 600.0));
            let planar = a.distance(b);
            assert!(planar <= chord * (1.0 + 1e-12) + 1e-6, "{planar} > {chord}");
            assert!(
                chord <= planar * (1.0 + MAX_SCALE_ERROR) + 1e-6,
                "{chord} vs {planar}"
            );
        }
    }

    #[test]
    fn the_scale_bound_follows_from_the_radius() {
        let tilt = MAX_RADIUS / MIN_CURVATURE_RADIUS;
        assert!(1.0 / tilt.cos() - 1.0 <= MAX_SCALE_ERROR);
    }

    #[test]
    fn far_side_places_are_far_by_chord() {
        let frame = GeoFrame::new(0.0, 0.0, 0.0).unwrap();
        let p = frame.to_local(180.0, 0.0);
        assert!(
            p.x.abs() < 1.0 && p.y.abs() < 1.0,
            "projects near the origin"
        );
        assert!(frame.chord_from_origin(180.0, 0.0) > 1.2e7);
    }

    #[test]
    fn out_of_range_origins_are_refused() {
        assert!(GeoFrame::new(f64::NAN, 0.0, 0.0).is_err());
        assert!(GeoFrame::new(0.0, -90.5, 0.0).is_err());
        assert!(GeoFrame::new(0.0, 0.0, 1e6).is_err());
        assert!(GeoFrame::new(-180.0, 90.0, -100.0).is_ok());
    }
}
