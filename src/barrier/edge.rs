//! A layout's edge: a straight stretch walked from one end to the other,
//! as Algorithm 1 walks a diagonal, and the tolerance on arc lengths along
//! it. Apart from the layouts that make edges and the algorithms that
//! place positions and measure coverage along them.
//!
//! An edge is a [`Segment`] with a direction and a job: its `from` end is
//! never a position of the edge, its `to` end always is, and its length is
//! measured with `hypot`, as the paper's diagonal length `D` is (a
//! segment's own length is `√(dx² + dy²)`, which may differ in the last
//! bit).

use crate::geometry::{Point, Segment};

/// Relative tolerance on arc lengths along an edge: an edge whose length
/// is within `ARC_TOLERANCE` of a multiple of the spacing ends on a
/// position, so that rounding makes no extra one.
pub const ARC_TOLERANCE: f64 = 1e-9;

/// One straight edge of a layout, walked from `from` to `to`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    /// Where the walk starts (never a position of this edge).
    pub from: Point,
    /// Where it ends (always a position).
    pub to: Point,
}

impl Edge {
    /// Its length (`hypot`, as the paper's diagonal length is computed).
    pub fn length(&self) -> f64 {
        (self.to.x - self.from.x).hypot(self.to.y - self.from.y)
    }

    /// The edge as a segment.
    pub fn segment(&self) -> Segment {
        Segment::new(self.from, self.to)
    }

    /// The point at arc length `arc` from `from` (`to` on an edge of no
    /// length).
    ///
    /// # Examples
    /// ```
    /// use cofre::barrier::edge::Edge;
    /// use cofre::geometry::Point;
    /// let e = Edge { from: Point::new(0.0, 0.0), to: Point::new(300.0, 400.0) };
    /// assert_eq!(e.point_at(250.0), Point::new(150.0, 200.0));
    /// ```
    pub fn point_at(&self, arc: f64) -> Point {
        let length = self.length();
        if length > 0.0 {
            self.from.lerp(self.to, arc / length)
        } else {
            self.to
        }
    }
}
