//! The `diagonals` layout: the paper's two diagonals on a rectangle, a
//! star from the corners' centroid on other polygons.

use super::LayoutError;
use crate::barrier::edge::Edge;
use crate::barrier::region::Region;

/// The edges of the `diagonals` layout of `region`.
///
/// On a rectangle, `L1` from `S1` (top left) to `T1` (bottom right), then
/// `L2` from `S2` (bottom left) to `T2` (top right): Algorithm 1 exactly.
/// Otherwise one spoke per corner, from the corner to the corners'
/// centroid (so that the centroid is one shared position).
///
/// # Errors
/// [`LayoutError::SpokeOutside`] when a spoke leaves the polygon.
///
/// # Examples
/// ```
/// use cofre::barrier::{layout::diagonals::edges, region::Region};
/// use cofre::geometry::Point;
/// let e = edges(&Region::new(4.0, 2.0)).unwrap();
/// assert_eq!((e[0].from, e[0].to), (Point::new(0.0, 2.0), Point::new(4.0, 0.0)));
/// let hexagon = Region::from_corners("h", (0..6).map(|k| {
///     let a = k as f64 * std::f64::consts::PI / 3.0;
///     Point::new(a.cos(), a.sin())
/// }).collect()).unwrap();
/// assert_eq!(edges(&hexagon).unwrap().len(), 6);
/// ```
pub fn edges(region: &Region) -> Result<Vec<Edge>, LayoutError> {
    if let Some([s2, t1, t2, s1]) = region.rectangle_corners() {
        return Ok(vec![Edge { from: s1, to: t1 }, Edge { from: s2, to: t2 }]);
    }
    let polygon = region.polygon();
    let centre = polygon.corner_centroid();
    polygon
        .corners()
        .iter()
        .enumerate()
        .map(|(corner, &c)| {
            if polygon.contains_segment(c, centre) {
                Ok(Edge {
                    from: c,
                    to: centre,
                })
            } else {
                Err(LayoutError::SpokeOutside { corner })
            }
        })
        .collect()
}
