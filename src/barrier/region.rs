//! Regions of interest: simple polygons, the paper's rectangle among them.
//!
//! A region is written in files as an *outline*
//! ([`crate::plan::scenario::Outline`]): `{"width": W, "height": H}` (the
//! rectangle `(0, 0)–(W, H)`, the paper's case) or `{"polygon": [[x, y],
//! …]}` (a simple polygon, either orientation), with an optional `"id"` and
//! `"layout"`. In code it is a validated [`Polygon`] with
//! counter-clockwise corners; a rectangle's corners are `(0, 0)`, `(W, 0)`,
//! `(W, H)`, `(0, H)`, named as in the paper's Fig. 2(c): `S2`, `T1`, `T2`,
//! `S1`.
//!
//! Sides are numbered from corner 0 counter-clockwise; in reports a
//! rectangle's sides are `bottom`, `right`, `top` and `left`, a polygon's
//! `s1`, `s2`, …

use crate::geometry::exact::Exact;
use crate::geometry::polygon::{Polygon, PolygonError};
use crate::geometry::{Point, Segment};

/// The least width or height of a rectangle region, metres.
pub const MIN_SIDE: f64 = 1e-3;

/// What a region is made from.
#[derive(Clone, Debug, PartialEq)]
enum Shape {
    /// `{"width", "height"}`.
    Rectangle { width: f64, height: f64 },
    /// `{"polygon"}`, the corners as given.
    Polygon(Vec<Point>),
}

/// A region: an id and a simple polygon.
///
/// # Examples
/// ```
/// use cofre::barrier::region::Region;
/// use cofre::geometry::Point;
/// let square = Region::new(1000.0, 1000.0);
/// assert!(square.is_rectangle() && square.contains(Point::new(0.0, 500.0)));
/// assert_eq!(square.side_name(2), "top");
/// let triangle = Region::from_corners("t", vec![
///     Point::new(0.0, 0.0), Point::new(10.0, 0.0), Point::new(0.0, 10.0)]).unwrap();
/// assert_eq!(triangle.side_name(1), "s2");
/// assert!(!triangle.contains(Point::new(6.0, 6.0)));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    /// The region's name (`region` for a scenario's single region).
    pub id: String,
    shape: Shape,
    polygon: Polygon,
}

impl Region {
    /// The rectangle `(0, 0)–(width, height)`, named `region`.
    ///
    /// # Panics
    /// When a side is not positive and finite.
    pub fn new(width: f64, height: f64) -> Region {
        Region::rectangle("region", width, height)
    }

    /// The rectangle `(0, 0)–(width, height)`.
    ///
    /// # Panics
    /// When a side is not positive and finite.
    pub fn rectangle(id: &str, width: f64, height: f64) -> Region {
        Region {
            id: id.to_string(),
            shape: Shape::Rectangle { width, height },
            polygon: Polygon::rectangle(width, height),
        }
    }

    /// A polygon region.
    ///
    /// # Errors
    /// [`PolygonError`] when the corners are not a simple polygon.
    pub fn from_corners(id: &str, corners: Vec<Point>) -> Result<Region, PolygonError> {
        Ok(Region {
            id: id.to_string(),
            polygon: Polygon::new(corners.clone())?,
            shape: Shape::Polygon(corners),
        })
    }

    /// The polygon, corners counter-clockwise.
    pub fn polygon(&self) -> &Polygon {
        &self.polygon
    }

    /// The corners, counter-clockwise.
    pub fn corners(&self) -> &[Point] {
        self.polygon.corners()
    }

    /// Side `k`, from corner `k` to corner `k + 1`.
    pub fn side(&self, k: usize) -> Segment {
        self.polygon.side(k)
    }

    /// How many sides.
    pub fn side_count(&self) -> usize {
        self.polygon.len()
    }

    /// The name reports give side `k` (see the module docs).
    pub fn side_name(&self, k: usize) -> String {
        match self.shape {
            Shape::Rectangle { .. } => ["bottom", "right", "top", "left"][k % 4].to_string(),
            Shape::Polygon(_) => format!("s{}", k + 1),
        }
    }

    /// True when `p` lies in the closed region (exact).
    pub fn contains(&self, p: Point) -> bool {
        self.polygon.contains(p)
    }

    /// The least and greatest corner coordinates.
    pub fn bounds(&self) -> (Point, Point) {
        self.polygon.bounds()
    }

    /// True for a rectangle: a `width`/`height` region, or a polygon with
    /// four corners meeting at exact right angles.
    pub fn is_rectangle(&self) -> bool {
        self.rectangle_corners().is_some()
    }

    /// A rectangle's corners `[S2, T1, T2, S1]` — counter-clockwise from
    /// the first (for `width`/`height`, `(0, 0)`, `(W, 0)`, `(W, H)`,
    /// `(0, H)`); `None` for other polygons. Right angles are decided with
    /// exact arithmetic.
    pub fn rectangle_corners(&self) -> Option<[Point; 4]> {
        let c = self.corners();
        if c.len() != 4 {
            return None;
        }
        let square = |k: usize| {
            let (a, b, d) = (c[(k + 3) % 4], c[k], c[(k + 1) % 4]);
            let e = |v: f64| Exact::from_f64(v);
            let dot = &(&(&e(a.x) - &e(b.x)) * &(&e(d.x) - &e(b.x)))
                + &(&(&e(a.y) - &e(b.y)) * &(&e(d.y) - &e(b.y)));
            dot.is_zero()
        };
        (0..4).all(square).then(|| [c[0], c[1], c[2], c[3]])
    }

    /// The width and height of a `width`/`height` region.
    pub fn extent(&self) -> Option<(f64, f64)> {
        match self.shape {
            Shape::Rectangle { width, height } => Some((width, height)),
            Shape::Polygon(_) => None,
        }
    }

    /// The length `D` of a rectangle's diagonal (`hypot`), as Algorithm 1
    /// measures it; `None` for other polygons.
    pub fn diagonal_length(&self) -> Option<f64> {
        self.rectangle_corners()
            .map(|[s2, _, t2, _]| (t2.x - s2.x).hypot(t2.y - s2.y))
    }
}
