//! Points, segments and the exact predicates everything else relies on.
//!
//! Orientation is decided by Shewchuk's adaptive-precision predicate (the
//! [`robust`] crate), so [`orient`] and [`segment_relation`] give the exact
//! answer for the floating-point inputs as written: no epsilon is involved.

pub(crate) mod closest_pair;
pub mod exact;
pub mod frame;
pub(crate) mod point_grid;
pub mod polygon;
pub(crate) mod random;
pub(crate) mod segment_grid;

use serde::{Deserialize, Serialize};

/// A point in the plane, in metres.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// East coordinate.
    pub x: f64,
    /// North coordinate.
    pub y: f64,
}

impl Point {
    /// Makes a point.
    pub const fn new(x: f64, y: f64) -> Self {
        Point { x, y }
    }

    /// Euclidean distance to `other`.
    ///
    /// # Examples
    /// ```
    /// use cofre::geometry::Point;
    /// assert_eq!(Point::new(0.0, 0.0).distance(Point::new(3.0, 4.0)), 5.0);
    /// ```
    pub fn distance(self, other: Point) -> f64 {
        self.distance_squared(other).sqrt()
    }

    /// Squared Euclidean distance to `other`.
    pub fn distance_squared(self, other: Point) -> f64 {
        let (dx, dy) = (self.x - other.x, self.y - other.y);
        dx * dx + dy * dy
    }

    /// The point `t` of the way from `self` to `other` (`t` = 0 gives `self`).
    pub fn lerp(self, other: Point, t: f64) -> Point {
        Point::new(
            self.x + (other.x - self.x) * t,
            self.y + (other.y - self.y) * t,
        )
    }
}

/// Serde helpers writing a [`Point`] as a two-element array `[x, y]`, the
/// form plan files use (`#[serde(with = "cofre::geometry::xy")]`).
pub mod xy {
    use super::Point;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Writes `[x, y]`.
    pub fn serialize<S: Serializer>(p: &Point, s: S) -> Result<S::Ok, S::Error> {
        [p.x, p.y].serialize(s)
    }

    /// Reads `[x, y]`.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Point, D::Error> {
        let [x, y] = pair(d)?;
        Ok(Point::new(x, y))
    }

    /// Reads `[x, y]` as an array, saying how many numbers a point of
    /// another length has (serde's own message for a fixed-size array is
    /// "trailing characters").
    pub fn pair<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        match v[..] {
            [x, y] => Ok([x, y]),
            _ => Err(serde::de::Error::custom(format!(
                "expected a point [x, y], got {} number(s)",
                v.len()
            ))),
        }
    }

    /// Reads an optional list of `[x, y]` points (see [`pair`]).
    pub fn optional_pairs<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Option<Vec<[f64; 2]>>, D::Error> {
        #[derive(Deserialize)]
        #[serde(transparent)]
        struct One(#[serde(deserialize_with = "pair")] [f64; 2]);
        let list: Option<Vec<One>> = Option::deserialize(d)?;
        Ok(list.map(|l| l.into_iter().map(|o| o.0).collect()))
    }
}

/// A number as messages show it: as Rust writes it, but in scientific
/// notation when that would take more than about 15 digits (`1e308`, not
/// 309 of them; `2.5e-9`).
///
/// # Examples
/// ```
/// use cofre::geometry::Num;
/// assert_eq!(Num(1e308).to_string(), "1e308");
/// assert_eq!(Num(1234.5).to_string(), "1234.5");
/// assert_eq!(Num(-3e-9).to_string(), "-3e-9");
/// assert_eq!(Num(f64::NAN).to_string(), "NaN");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v.is_finite() && v != 0.0 && !(1e-6..1e15).contains(&v.abs()) {
            write!(f, "{v:e}")
        } else {
            write!(f, "{v}")
        }
    }
}

/// An `f64` with the total order of [`f64::total_cmp`], equality
/// included, for ordered sets and heaps (where a NaN must not break the
/// order).
///
/// # Examples
/// ```
/// use cofre::geometry::Total;
/// let mut v = [Total(2.0), Total(-1.0), Total(0.5)];
/// v.sort();
/// assert_eq!(v.map(|t| t.0), [-1.0, 0.5, 2.0]);
/// assert_ne!(Total(0.0), Total(-0.0));
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Total(pub f64);

impl PartialEq for Total {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == std::cmp::Ordering::Equal
    }
}
impl Eq for Total {}
impl PartialOrd for Total {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Total {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// A closed straight segment from `a` to `b`; `a == b` is allowed (a point).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Start.
    pub a: Point,
    /// End.
    pub b: Point,
}

impl Segment {
    /// Makes a segment.
    pub const fn new(a: Point, b: Point) -> Self {
        Segment { a, b }
    }

    /// Length of the segment.
    pub fn length(&self) -> f64 {
        self.a.distance(self.b)
    }

    /// True when the segment is a single point.
    pub fn is_degenerate(&self) -> bool {
        self.a == self.b
    }

    /// Euclidean distance from `c` to the nearest point of the segment
    /// (floating point, `hypot` of the offset from the clamped projection).
    ///
    /// # Examples
    /// ```
    /// use cofre::geometry::{Point, Segment};
    /// let s = Segment::new(Point::new(0.0, 0.0), Point::new(2.0, 0.0));
    /// assert_eq!(s.distance_to(Point::new(1.0, 1.0)), 1.0);
    /// assert_eq!(s.distance_to(Point::new(5.0, 4.0)), 5.0);
    /// ```
    pub fn distance_to(&self, c: Point) -> f64 {
        let (a, b) = (self.a, self.b);
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 {
            (((c.x - a.x) * dx + (c.y - a.y) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (c.x - (a.x + t * dx)).hypot(c.y - (a.y + t * dy))
    }
}

/// Which way three points turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Orientation {
    /// `c` lies to the left of the directed line `a → b`.
    CounterClockwise,
    /// `c` lies to the right of the directed line `a → b`.
    Clockwise,
    /// The three points lie on one line.
    Collinear,
}

/// The exact orientation of `c` relative to the directed line `a → b`.
///
/// # Examples
/// ```
/// use cofre::geometry::{orient, Orientation, Point};
/// let (a, b) = (Point::new(0.0, 0.0), Point::new(1.0, 1.0));
/// assert_eq!(orient(a, b, Point::new(0.0, 1.0)), Orientation::CounterClockwise);
/// assert_eq!(orient(a, b, Point::new(0.1, 0.1)), Orientation::Collinear);
/// ```
pub fn orient(a: Point, b: Point, c: Point) -> Orientation {
    let det = robust::orient2d(
        robust::Coord { x: a.x, y: a.y },
        robust::Coord { x: b.x, y: b.y },
        robust::Coord { x: c.x, y: c.y },
    );
    if det > 0.0 {
        Orientation::CounterClockwise
    } else if det < 0.0 {
        Orientation::Clockwise
    } else {
        Orientation::Collinear
    }
}

/// How two closed segments meet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SegmentRelation {
    /// No common point.
    Disjoint,
    /// The interiors cross at exactly one point (a "proper" crossing).
    ProperCrossing,
    /// Exactly one common point, at an endpoint of at least one of them
    /// (this includes a degenerate segment lying on the other).
    Touching,
    /// Collinear, sharing a stretch of positive length.
    CollinearOverlap,
}

impl SegmentRelation {
    /// True unless the segments are disjoint.
    pub fn intersects(self) -> bool {
        self != SegmentRelation::Disjoint
    }
}

/// True when `p`, already known to be collinear with `s`, lies within `s`.
fn within_box(s: &Segment, p: Point) -> bool {
    p.x >= s.a.x.min(s.b.x)
        && p.x <= s.a.x.max(s.b.x)
        && p.y >= s.a.y.min(s.b.y)
        && p.y <= s.a.y.max(s.b.y)
}

/// True when the point `p` lies on the closed segment `s` (exactly).
pub fn point_on_segment(p: Point, s: &Segment) -> bool {
    orient(s.a, s.b, p) == Orientation::Collinear && within_box(s, p)
}

/// The exact relation between two closed segments.
///
/// Handles every degenerate case: touching at an endpoint, an endpoint on the
/// other's interior, collinear overlap, collinear segments that only share an
/// endpoint, parallel segments and zero-length segments.
///
/// # Examples
/// ```
/// use cofre::geometry::{segment_relation, Point, Segment, SegmentRelation};
/// let s = Segment::new(Point::new(0.0, 0.0), Point::new(2.0, 2.0));
/// let t = Segment::new(Point::new(0.0, 2.0), Point::new(2.0, 0.0));
/// assert_eq!(segment_relation(&s, &t), SegmentRelation::ProperCrossing);
/// let u = Segment::new(Point::new(2.0, 2.0), Point::new(3.0, 0.0));
/// assert_eq!(segment_relation(&s, &u), SegmentRelation::Touching);
/// ```
pub fn segment_relation(s: &Segment, t: &Segment) -> SegmentRelation {
    use Orientation::Collinear;
    match (s.is_degenerate(), t.is_degenerate()) {
        (true, true) => {
            return if s.a == t.a {
                SegmentRelation::Touching
            } else {
                SegmentRelation::Disjoint
            };
        }
        (true, false) => return touching_if(point_on_segment(s.a, t)),
        (false, true) => return touching_if(point_on_segment(t.a, s)),
        (false, false) => {}
    }
    let o1 = orient(s.a, s.b, t.a);
    let o2 = orient(s.a, s.b, t.b);
    if o1 == Collinear && o2 == Collinear {
        return collinear_relation(s, t);
    }
    let o3 = orient(t.a, t.b, s.a);
    let o4 = orient(t.a, t.b, s.b);
    let strictly_opposite =
        |p: Orientation, q: Orientation| p != Collinear && q != Collinear && p != q;
    if strictly_opposite(o1, o2) && strictly_opposite(o3, o4) {
        return SegmentRelation::ProperCrossing;
    }
    let touches = (o1 == Collinear && within_box(s, t.a))
        || (o2 == Collinear && within_box(s, t.b))
        || (o3 == Collinear && within_box(t, s.a))
        || (o4 == Collinear && within_box(t, s.b));
    touching_if(touches)
}

fn touching_if(touches: bool) -> SegmentRelation {
    if touches {
        SegmentRelation::Touching
    } else {
        SegmentRelation::Disjoint
    }
}

/// Two non-degenerate segments on one line: compare their extents along the
/// line's dominant axis (exact, since projection onto an axis keeps order).
fn collinear_relation(s: &Segment, t: &Segment) -> SegmentRelation {
    let along_x = (s.b.x - s.a.x).abs() >= (s.b.y - s.a.y).abs();
    let key = |p: Point| if along_x { p.x } else { p.y };
    let (s0, s1) = min_max(key(s.a), key(s.b));
    let (t0, t1) = min_max(key(t.a), key(t.b));
    let lo = s0.max(t0);
    let hi = s1.min(t1);
    if lo < hi {
        SegmentRelation::CollinearOverlap
    } else if lo == hi {
        SegmentRelation::Touching
    } else {
        SegmentRelation::Disjoint
    }
}

fn min_max(a: f64, b: f64) -> (f64, f64) {
    if a <= b { (a, b) } else { (b, a) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(ax: f64, ay: f64, bx: f64, by: f64) -> Segment {
        Segment::new(Point::new(ax, ay), Point::new(bx, by))
    }

    fn rel(s: Segment, t: Segment) -> SegmentRelation {
        let forward = segment_relation(&s, &t);
        // The relation is symmetric, and does not depend on direction.
        assert_eq!(forward, segment_relation(&t, &s));
        assert_eq!(forward, segment_relation(&Segment::new(s.b, s.a), &t));
        forward
    }

    #[test]
    fn proper_crossing() {
        assert_eq!(
            rel(seg(0., 0., 4., 4.), seg(0., 4., 4., 0.)),
            SegmentRelation::ProperCrossing
        );
    }

    #[test]
    fn shared_endpoint_is_touching() {
        assert_eq!(
            rel(seg(0., 0., 1., 1.), seg(1., 1., 2., 0.)),
            SegmentRelation::Touching
        );
    }

    #[test]
    fn endpoint_on_interior_is_touching() {
        assert_eq!(
            rel(seg(0., 0., 2., 0.), seg(1., 0., 1., 5.)),
            SegmentRelation::Touching
        );
    }

    #[test]
    fn collinear_overlap() {
        assert_eq!(
            rel(seg(0., 0., 2., 2.), seg(1., 1., 3., 3.)),
            SegmentRelation::CollinearOverlap
        );
        // one inside the other, vertical
        assert_eq!(
            rel(seg(5., 0., 5., 10.), seg(5., 2., 5., 3.)),
            SegmentRelation::CollinearOverlap
        );
    }

    #[test]
    fn collinear_end_to_end_is_touching() {
        assert_eq!(
            rel(seg(0., 0., 1., 1.), seg(1., 1., 2., 2.)),
            SegmentRelation::Touching
        );
    }

    #[test]
    fn collinear_apart_is_disjoint() {
        assert_eq!(
            rel(seg(0., 0., 1., 1.), seg(2., 2., 3., 3.)),
            SegmentRelation::Disjoint
        );
    }

    #[test]
    fn parallel_is_disjoint() {
        assert_eq!(
            rel(seg(0., 0., 4., 0.), seg(0., 1., 4., 1.)),
            SegmentRelation::Disjoint
        );
    }

    #[test]
    fn near_miss_is_disjoint() {
        // t stops just short of s: an epsilon test would call this touching.
        let s = seg(0., 0., 1., 1.);
        let t = seg(0.5, 0.0, 0.5, 0.5 - 1e-15);
        assert_eq!(rel(s, t), SegmentRelation::Disjoint);
        let t = seg(0.5, 0.0, 0.5, 0.5);
        assert_eq!(rel(s, t), SegmentRelation::Touching);
    }

    #[test]
    fn zero_length_segments() {
        let p = seg(1., 1., 1., 1.);
        assert_eq!(rel(p, seg(0., 0., 2., 2.)), SegmentRelation::Touching);
        assert_eq!(rel(p, seg(0., 0., 2., 2.1)), SegmentRelation::Disjoint);
        assert_eq!(rel(p, p), SegmentRelation::Touching);
        assert_eq!(rel(p, seg(1., 2., 1., 2.)), SegmentRelation::Disjoint);
        // On the line but outside the segment.
        assert_eq!(rel(p, seg(2., 2., 3., 3.)), SegmentRelation::Disjoint);
    }

    #[test]
    fn inexact_decimal_coordinates_are_decided_exactly() {
        // 0.1, 0.2, 0.3 are not collinear in binary floating point; the
        // answer must agree with the exact orientation, whatever it is.
        let a = Point::new(0.1, 0.1);
        let b = Point::new(0.3, 0.3);
        let c = Point::new(0.2, 0.2);
        let o = orient(a, b, c);
        let s = Segment::new(a, b);
        let on = point_on_segment(c, &s);
        assert_eq!(on, o == Orientation::Collinear);
    }
}
