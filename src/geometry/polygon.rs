//! Simple polygons: validation, exact containment of points and segments,
//! and a decomposition into convex pieces.
//!
//! Every decision here is made with the exact predicates of
//! [`crate::geometry`] (orientation, segment relation): a point on the
//! boundary is inside (polygons are closed), a segment along a side is
//! inside, and no epsilon is involved. Lengths, areas and centroids are
//! floating point and used for reports and pictures only.

use crate::geometry::{
    Orientation, Point, Segment, SegmentRelation, orient, point_on_segment, segment_relation,
};

/// The most corners a polygon may have (the visibility graph of a concave
/// polygon costs `O(n³)`).
pub const MAX_CORNERS: usize = 1000;

/// A simple polygon: corners counter-clockwise, no repeated corner, no
/// three consecutive corners on a line, sides meeting only at shared
/// corners, non-zero area.
///
/// # Examples
/// ```
/// use cofre::geometry::{Point, polygon::Polygon};
/// // Given clockwise, kept counter-clockwise with the first corner first.
/// let l = Polygon::new(vec![
///     Point::new(0.0, 0.0), Point::new(0.0, 2.0), Point::new(1.0, 2.0),
///     Point::new(1.0, 1.0), Point::new(2.0, 1.0), Point::new(2.0, 0.0),
/// ]).unwrap();
/// assert_eq!(l.corners()[1], Point::new(2.0, 0.0));
/// assert!(l.contains(Point::new(0.5, 1.5)) && !l.contains(Point::new(1.5, 1.5)));
/// assert!(!l.contains_segment(Point::new(0.5, 1.5), Point::new(1.5, 0.9))); // across the notch
/// assert!(l.contains_segment(Point::new(0.5, 1.5), Point::new(1.5, 0.5))); // through the reflex corner
/// assert!(l.contains_segment(Point::new(0.0, 0.0), Point::new(1.0, 1.0)));
/// assert!(!l.is_convex());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    corners: Vec<Point>,
    /// True when the input was clockwise and was reversed.
    reversed: bool,
}

/// Why corners do not make a simple polygon. Corner and side numbers are
/// 0-based indices into the list as given.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PolygonError {
    /// Fewer than three corners.
    #[error("{0} corners: a polygon needs at least 3")]
    TooFew(usize),
    /// More than [`MAX_CORNERS`].
    #[error("{0} corners: more than the limit of {MAX_CORNERS}")]
    TooMany(usize),
    /// A coordinate is not finite.
    #[error("corner {0}: not a finite point")]
    NonFinite(usize),
    /// Two consecutive corners coincide.
    #[error("corner {0} repeats corner {1}")]
    Repeated(usize, usize),
    /// Three consecutive corners lie on one line.
    #[error(
        "corner {0} lies on the line through its neighbours (a straight or folded-back corner)"
    )]
    Collinear(usize),
    /// Two sides cross or touch away from a shared corner.
    #[error(
        "side {0} (from corner {0}) meets side {1} (from corner {1}): the polygon is not simple"
    )]
    SelfIntersecting(usize, usize),
    /// The area is zero.
    #[error("the polygon has no area (or less than 1e-9 of its extent squared: a line)")]
    NoArea,
}

impl Polygon {
    /// Validates `corners` as a simple polygon and orders them
    /// counter-clockwise (keeping the first corner first).
    ///
    /// # Errors
    /// [`PolygonError`] naming the first offending corner or sides.
    /// Complexity `O(n²)`.
    pub fn new(corners: Vec<Point>) -> Result<Polygon, PolygonError> {
        let n = corners.len();
        if n < 3 {
            return Err(PolygonError::TooFew(n));
        }
        if n > MAX_CORNERS {
            return Err(PolygonError::TooMany(n));
        }
        if let Some(i) = corners
            .iter()
            .position(|p| !(p.x.is_finite() && p.y.is_finite()))
        {
            return Err(PolygonError::NonFinite(i));
        }
        for i in 0..n {
            let j = (i + 1) % n;
            if corners[i] == corners[j] {
                return Err(PolygonError::Repeated(j, i));
            }
        }
        for i in 0..n {
            let (a, b, c) = (corners[(i + n - 1) % n], corners[i], corners[(i + 1) % n]);
            if orient(a, b, c) == Orientation::Collinear {
                return Err(PolygonError::Collinear(i));
            }
        }
        let side = |i: usize| Segment::new(corners[i], corners[(i + 1) % n]);
        for i in 0..n {
            for j in i + 1..n {
                let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                let relation = segment_relation(&side(i), &side(j));
                let bad = if adjacent {
                    // Adjacent sides share one corner; anything more is a fold.
                    relation != SegmentRelation::Touching
                } else {
                    relation != SegmentRelation::Disjoint
                };
                if bad {
                    return Err(PolygonError::SelfIntersecting(i, j));
                }
            }
        }
        // No area, or so little against its extent (below 10⁻⁹ of the
        // square of its bounding box's diagonal) that it is a line drawn
        // with rounding noise: three corners on one meridian, projected.
        let area = signed_area(&corners);
        let (lo, hi) = corners
            .iter()
            .fold((corners[0], corners[0]), |(lo, hi), p| {
                (
                    Point::new(lo.x.min(p.x), lo.y.min(p.y)),
                    Point::new(hi.x.max(p.x), hi.y.max(p.y)),
                )
            });
        if !area.is_finite() || area.abs() <= 1e-9 * lo.distance_squared(hi) {
            return Err(PolygonError::NoArea);
        }
        let mut corners = corners;
        let reversed = area < 0.0;
        if reversed {
            corners[1..].reverse();
        }
        Ok(Polygon { corners, reversed })
    }

    /// The axis-aligned rectangle `[0, w] × [0, h]`, corners from `(0, 0)`
    /// counter-clockwise.
    ///
    /// # Panics
    /// When `w` or `h` is not positive and finite.
    pub fn rectangle(w: f64, h: f64) -> Polygon {
        assert!(
            w.is_finite() && h.is_finite() && w > 0.0 && h > 0.0,
            "rectangle sides must be positive"
        );
        Polygon {
            corners: vec![
                Point::new(0.0, 0.0),
                Point::new(w, 0.0),
                Point::new(w, h),
                Point::new(0.0, h),
            ],
            reversed: false,
        }
    }

    /// The corners, counter-clockwise.
    pub fn corners(&self) -> &[Point] {
        &self.corners
    }

    /// How many corners (and sides).
    pub fn len(&self) -> usize {
        self.corners.len()
    }

    /// Never true: a polygon has at least three corners.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// True when the corners were given clockwise and have been reversed
    /// (corner `k > 0` of the polygon is then corner `n − k` of the input).
    pub fn was_reversed(&self) -> bool {
        self.reversed
    }

    /// Side `k`: from corner `k` to corner `k + 1` (cyclically).
    pub fn side(&self, k: usize) -> Segment {
        let n = self.corners.len();
        Segment::new(self.corners[k % n], self.corners[(k + 1) % n])
    }

    /// Every side, in order.
    pub fn sides(&self) -> impl Iterator<Item = Segment> + '_ {
        (0..self.corners.len()).map(|k| self.side(k))
    }

    /// The area (floating point).
    pub fn area(&self) -> f64 {
        signed_area(&self.corners).abs()
    }

    /// The length of the boundary (floating point).
    pub fn perimeter(&self) -> f64 {
        self.sides().map(|s| s.length()).sum()
    }

    /// The least and greatest corner coordinates.
    pub fn bounds(&self) -> (Point, Point) {
        let mut lo = self.corners[0];
        let mut hi = self.corners[0];
        for p in &self.corners {
            lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        (lo, hi)
    }

    /// The mean of the corners.
    pub fn corner_centroid(&self) -> Point {
        let n = self.corners.len() as f64;
        let (sx, sy) = self
            .corners
            .iter()
            .fold((0.0, 0.0), |(x, y), p| (x + p.x, y + p.y));
        Point::new(sx / n, sy / n)
    }

    /// True when every corner turns left (exact).
    pub fn is_convex(&self) -> bool {
        let n = self.corners.len();
        (0..n).all(|i| {
            orient(
                self.corners[(i + n - 1) % n],
                self.corners[i],
                self.corners[(i + 1) % n],
            ) == Orientation::CounterClockwise
        })
    }

    /// True when corner `k` is reflex (the interior angle exceeds 180°).
    pub fn is_reflex(&self, k: usize) -> bool {
        let n = self.corners.len();
        orient(
            self.corners[(k + n - 1) % n],
            self.corners[k % n],
            self.corners[(k + 1) % n],
        ) == Orientation::Clockwise
    }

    /// True when `p` lies in the closed polygon (exact: winding number with
    /// exact orientation tests, boundary included).
    pub fn contains(&self, p: Point) -> bool {
        ring_contains(&self.corners, p)
    }

    /// True when `p` lies in the open interior (exact).
    pub fn contains_strictly(&self, p: Point) -> bool {
        self.contains(p) && !self.sides().any(|s| point_on_segment(p, &s))
    }

    /// True when the closed segment `a b` lies in the closed polygon.
    ///
    /// Both ends must be inside and no side may cross the segment's
    /// interior. The segment is then cut at every corner lying on it; a
    /// piece whose two ends lie on one side runs along that side (inside,
    /// exactly); any other piece touches the boundary nowhere between its
    /// ends, so it lies wholly inside or wholly outside, decided at its
    /// midpoint (the one floating-point step: it errs only for a piece
    /// within rounding of a side it does not touch). `O(n)`.
    pub fn contains_segment(&self, a: Point, b: Point) -> bool {
        if !(self.contains(a) && self.contains(b)) {
            return false;
        }
        if a == b {
            return true;
        }
        let ab = Segment::new(a, b);
        if self
            .sides()
            .any(|s| segment_relation(&ab, &s) == SegmentRelation::ProperCrossing)
        {
            return false;
        }
        // Order along the dominant axis (exact for points on one line).
        let along_x = (b.x - a.x).abs() >= (b.y - a.y).abs();
        let key = |p: &Point| if along_x { p.x } else { p.y };
        let mut cuts: Vec<Point> = vec![a, b];
        cuts.extend(
            self.corners
                .iter()
                .filter(|&&c| c != a && c != b && point_on_segment(c, &ab)),
        );
        cuts.sort_by(|p, q| key(p).total_cmp(&key(q)));
        cuts.windows(2).all(|w| {
            let (p, q) = (w[0], w[1]);
            self.sides()
                .any(|s| point_on_segment(p, &s) && point_on_segment(q, &s))
                || self.contains(Point::new((p.x + q.x) / 2.0, (p.y + q.y) / 2.0))
        })
    }

    /// Splits the polygon into convex pieces along diagonals: ear clipping
    /// (exact predicates) into triangles, then Hertel–Mehlhorn merging
    /// (dropping each diagonal whose removal keeps both neighbours convex),
    /// at most four times the optimal number of pieces. Returns each piece
    /// as corner indices, counter-clockwise. A convex polygon is one piece.
    /// `O(n²)`.
    pub fn convex_pieces(&self) -> Vec<Vec<usize>> {
        let n = self.corners.len();
        if self.is_convex() {
            return vec![(0..n).collect()];
        }
        let mut pieces: Vec<Vec<usize>> = self.triangles();
        // Merge across shared diagonals while convex.
        loop {
            let mut merged = false;
            'search: for i in 0..pieces.len() {
                for j in i + 1..pieces.len() {
                    if let Some(joined) = join_if_convex(&self.corners, &pieces[i], &pieces[j]) {
                        pieces[i] = joined;
                        pieces.swap_remove(j);
                        merged = true;
                        break 'search;
                    }
                }
            }
            if !merged {
                return pieces;
            }
        }
    }

    /// Ear clipping: triangles as corner indices, counter-clockwise.
    fn triangles(&self) -> Vec<Vec<usize>> {
        let c = &self.corners;
        let mut ring: Vec<usize> = (0..c.len()).collect();
        let mut out = Vec::new();
        while ring.len() > 3 {
            let m = ring.len();
            let ear = (0..m).find(|&k| {
                let (a, b, d) = (ring[(k + m - 1) % m], ring[k], ring[(k + 1) % m]);
                orient(c[a], c[b], c[d]) == Orientation::CounterClockwise
                    && ring.iter().all(|&q| {
                        q == a || q == b || q == d || !in_closed_triangle(c[a], c[b], c[d], c[q])
                    })
            });
            let Some(k) = ear else {
                // A simple polygon always has an ear; collinear leftovers
                // (impossible after validation) end the clipping.
                break;
            };
            let m = ring.len();
            out.push(vec![ring[(k + m - 1) % m], ring[k], ring[(k + 1) % m]]);
            ring.remove(k);
        }
        out.push(ring);
        out
    }
}

/// True when `p` lies in the closed region a ring of points bounds, or on
/// the ring (exact: winding number with exact orientation tests). The ring
/// may be degenerate (no area): then only its points are inside.
///
/// # Examples
/// ```
/// use cofre::geometry::{Point, polygon::ring_contains};
/// let triangle = [Point::new(0.0, 0.0), Point::new(4.0, 0.0), Point::new(0.0, 4.0)];
/// assert!(ring_contains(&triangle, Point::new(1.0, 1.0)));
/// assert!(ring_contains(&triangle, Point::new(2.0, 2.0))); // on the hypotenuse
/// assert!(!ring_contains(&triangle, Point::new(2.0, 2.0000001)));
/// ```
pub fn ring_contains(ring: &[Point], p: Point) -> bool {
    let n = ring.len();
    let mut winding = 0i32;
    for i in 0..n {
        let s = Segment::new(ring[i], ring[(i + 1) % n]);
        if point_on_segment(p, &s) {
            return true;
        }
        if s.a.y <= p.y {
            if s.b.y > p.y && orient(s.a, s.b, p) == Orientation::CounterClockwise {
                winding += 1;
            }
        } else if s.b.y <= p.y && orient(s.a, s.b, p) == Orientation::Clockwise {
            winding -= 1;
        }
    }
    winding != 0
}

/// True when the interiors of two polygons meet (they overlap in an area,
/// however small); polygons that only touch along sides or at corners do
/// not. Exact: each polygon is cut into convex pieces
/// ([`Polygon::convex_pieces`]), and two convex pieces have disjoint
/// interiors iff the line of some side of one of them has the whole other
/// piece on its closed outer side (the separating axis theorem), decided by
/// exact orientation tests. `O(p·q·(n + m))` for `p` and `q` pieces after a
/// bounding-box test.
///
/// # Examples
/// ```
/// use cofre::geometry::{Point, polygon::{Polygon, interiors_meet}};
/// let square = |x: f64, y: f64, s: f64| Polygon::new(vec![Point::new(x, y), Point::new(x + s, y),
///     Point::new(x + s, y + s), Point::new(x, y + s)]).unwrap();
/// assert!(!interiors_meet(&square(0.0, 0.0, 1.0), &square(1.0, 0.0, 1.0))); // a shared side
/// assert!(interiors_meet(&square(0.0, 0.0, 1e7), &square(5e6, 5e6, 0.005))); // 5 mm inside 10,000 km
/// ```
pub fn interiors_meet(a: &Polygon, b: &Polygon) -> bool {
    let (alo, ahi) = a.bounds();
    let (blo, bhi) = b.bounds();
    if ahi.x <= blo.x || bhi.x <= alo.x || ahi.y <= blo.y || bhi.y <= alo.y {
        return false;
    }
    let pieces = |p: &Polygon| -> Vec<Vec<Point>> {
        p.convex_pieces()
            .into_iter()
            .map(|piece| piece.into_iter().map(|k| p.corners()[k]).collect())
            .collect()
    };
    // Some side of `p` leaves all of `q` on its closed outer (right) side.
    let separates = |p: &[Point], q: &[Point]| {
        (0..p.len()).any(|i| {
            let (u, v) = (p[i], p[(i + 1) % p.len()]);
            q.iter()
                .all(|&w| orient(u, v, w) != Orientation::CounterClockwise)
        })
    };
    let (pa, pb) = (pieces(a), pieces(b));
    pa.iter()
        .any(|p| pb.iter().any(|q| !separates(p, q) && !separates(q, p)))
}

/// The area two polygons have in common (floating point, by `geo`'s
/// boolean operations): zero when they only touch.
///
/// # Examples
/// ```
/// use cofre::geometry::polygon::{Polygon, common_area};
/// let a = Polygon::rectangle(2.0, 2.0);
/// assert!((common_area(&a, &a) - 4.0).abs() < 1e-9);
/// ```
pub fn common_area(a: &Polygon, b: &Polygon) -> f64 {
    common(a, b).area
}

/// What two polygons have in common, measured (floating point, by `geo`'s
/// boolean operations, which work to about 10⁻⁷ relative): its area, its
/// perimeter, and so its mean width [`Common::width`]. Zero for polygons
/// that only touch. Only reported and compared with tolerances: whether
/// two polygons overlap at all is [`interiors_meet`]'s exact answer.
///
/// # Examples
/// ```
/// use cofre::geometry::{Point, polygon::{Polygon, common}};
/// let a = Polygon::rectangle(10.0, 10.0);
/// let b = Polygon::new(vec![Point::new(0.0, 9.9), Point::new(10.0, 9.9),
///     Point::new(10.0, 20.0), Point::new(0.0, 20.0)]).unwrap();
/// let c = common(&a, &b); // a band 10 m long and 0.1 m wide
/// assert!((c.area - 1.0).abs() < 1e-6 && (c.perimeter - 20.2).abs() < 1e-6);
/// assert!((c.width() - 0.099).abs() < 1e-3);
/// ```
pub fn common(a: &Polygon, b: &Polygon) -> Common {
    use geo::{Area, BooleanOps};
    let to_geo = |p: &Polygon| {
        geo::Polygon::new(
            geo::LineString::from(p.corners().iter().map(|c| (c.x, c.y)).collect::<Vec<_>>()),
            vec![],
        )
    };
    let shared = to_geo(a).intersection(&to_geo(b));
    let ring = |r: &geo::LineString<f64>| -> f64 {
        r.lines()
            .map(|l| (l.end.x - l.start.x).hypot(l.end.y - l.start.y))
            .sum()
    };
    Common {
        area: shared.unsigned_area(),
        perimeter: shared
            .iter()
            .map(|p| ring(p.exterior()) + p.interiors().iter().map(ring).sum::<f64>())
            .sum(),
    }
}

/// The part two polygons have in common, measured ([`common`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Common {
    /// Its area, square metres.
    pub area: f64,
    /// Its perimeter, metres.
    pub perimeter: f64,
}

impl Common {
    /// Its mean width, `2 · area / perimeter`: for a thin band of length
    /// `L` and width `w`, about `w` (`2Lw / 2(L + w)`); for a disk, its
    /// radius. Zero when there is nothing in common.
    ///
    /// # Examples
    /// ```
    /// use cofre::geometry::polygon::Common;
    /// assert_eq!(Common { area: 0.0, perimeter: 0.0 }.width(), 0.0);
    /// assert_eq!(Common { area: 4.0, perimeter: 8.0 }.width(), 1.0);
    /// ```
    pub fn width(&self) -> f64 {
        if self.perimeter > 0.0 {
            2.0 * self.area / self.perimeter
        } else {
            0.0
        }
    }
}

/// The signed area of a ring of corners (positive counter-clockwise),
/// floating point, summed relative to the first corner to keep
/// cancellation small; 0 for fewer than three corners.
///
/// # Examples
/// ```
/// use cofre::geometry::{Point, polygon::signed_area};
/// let ccw = [Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(0.0, 2.0)];
/// assert_eq!(signed_area(&ccw), 2.0);
/// assert_eq!(signed_area(&[ccw[0], ccw[2], ccw[1]]), -2.0);
/// ```
pub fn signed_area(c: &[Point]) -> f64 {
    if c.len() < 3 {
        return 0.0;
    }
    let n = c.len();
    // Relative to the first corner, to keep cancellation small.
    let o = c[0];
    let mut twice = 0.0;
    for i in 1..n - 1 {
        let (p, q) = (c[i], c[i + 1]);
        twice += (p.x - o.x) * (q.y - o.y) - (q.x - o.x) * (p.y - o.y);
    }
    twice / 2.0
}

fn in_closed_triangle(a: Point, b: Point, c: Point, p: Point) -> bool {
    orient(a, b, p) != Orientation::Clockwise
        && orient(b, c, p) != Orientation::Clockwise
        && orient(c, a, p) != Orientation::Clockwise
}

/// The union of two convex pieces sharing one diagonal (an edge used in
/// opposite directions), when it is convex.
fn join_if_convex(c: &[Point], p: &[usize], q: &[usize]) -> Option<Vec<usize>> {
    let (np, nq) = (p.len(), q.len());
    for i in 0..np {
        let (u, v) = (p[i], p[(i + 1) % np]);
        if let Some(j) = (0..nq).find(|&j| q[j] == v && q[(j + 1) % nq] == u) {
            // Walk p from v round to u, then q from u round to v.
            let mut joined: Vec<usize> = (0..np).map(|k| p[(i + 1 + k) % np]).collect();
            joined.extend((2..nq).map(|k| q[(j + k) % nq]));
            let m = joined.len();
            let convex = (0..m).all(|k| {
                orient(
                    c[joined[(k + m - 1) % m]],
                    c[joined[k]],
                    c[joined[(k + 1) % m]],
                ) == Orientation::CounterClockwise
            });
            return convex.then_some(joined);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    #[test]
    fn interiors_meet_agrees_with_the_common_area() {
        use crate::test_rng::splitmix;
        let mut state = 41;
        let mut star = |cx: f64, cy: f64| -> Option<Polygon> {
            let n = 4 + (splitmix(&mut state) * 8.0) as usize;
            let corners: Vec<Point> = (0..n)
                .map(|k| {
                    let a = k as f64 / n as f64 * std::f64::consts::TAU;
                    let r = 2.0 + (splitmix(&mut state) * 6.0).floor();
                    Point::new(cx + (r * a.cos()).round(), cy + (r * a.sin()).round())
                })
                .collect();
            Polygon::new(corners).ok()
        };
        let (mut met, mut apart) = (0, 0);
        for k in 0..400 {
            let dx = (k % 20) as f64 - 6.0;
            let (Some(a), Some(b)) = (star(0.0, 0.0), star(dx, 0.0)) else {
                continue;
            };
            let common = common_area(&a, &b);
            if interiors_meet(&a, &b) {
                met += 1;
                assert!(common > 1e-9, "meet but no area: {a:?} {b:?}");
            } else {
                apart += 1;
                assert!(common < 1e-9, "apart with area {common}: {a:?} {b:?}");
            }
            assert_eq!(interiors_meet(&a, &b), interiors_meet(&b, &a));
        }
        assert!(met > 50 && apart > 50, "{met} {apart}");
    }

    use super::*;
    use crate::test_rng::splitmix;

    fn pts(list: &[(f64, f64)]) -> Vec<Point> {
        list.iter().map(|&(x, y)| Point::new(x, y)).collect()
    }

    fn l_shape() -> Polygon {
        Polygon::new(pts(&[
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ]))
        .unwrap()
    }

    #[test]
    fn invalid_polygons_are_named() {
        assert_eq!(
            Polygon::new(pts(&[(0.0, 0.0), (1.0, 0.0)])),
            Err(PolygonError::TooFew(2))
        );
        assert_eq!(
            Polygon::new(pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (0.0, 1.0)])),
            Err(PolygonError::Repeated(2, 1))
        );
        assert_eq!(
            Polygon::new(pts(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (0.0, 1.0)])),
            Err(PolygonError::Collinear(1))
        );
        // A bow tie.
        assert_eq!(
            Polygon::new(pts(&[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)])),
            Err(PolygonError::SelfIntersecting(0, 2))
        );
        // A corner touching another side.
        assert!(matches!(
            Polygon::new(pts(&[
                (0.0, 0.0),
                (4.0, 0.0),
                (4.0, 4.0),
                (2.0, 0.0),
                (0.0, 4.0)
            ])),
            Err(PolygonError::SelfIntersecting(..))
        ));
        assert_eq!(
            Polygon::new(pts(&[(0.0, 0.0), (f64::NAN, 0.0), (0.0, 1.0)])),
            Err(PolygonError::NonFinite(1))
        );
    }

    #[test]
    fn clockwise_input_is_reversed_keeping_the_first_corner() {
        let cw = Polygon::new(pts(&[(0.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, 0.0)])).unwrap();
        assert!(cw.was_reversed());
        assert_eq!(
            cw.corners(),
            &pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)])[..]
        );
        assert_eq!(cw.area(), 1.0);
    }

    #[test]
    fn containment_is_closed_and_exact() {
        let l = l_shape();
        for (p, inside) in [
            ((0.5, 0.5), true),
            ((1.0, 1.0), true),  // the reflex corner
            ((1.5, 1.0), true),  // on a side
            ((1.5, 1.5), false), // in the notch
            ((2.0, 2.0), false),
            ((0.0, 2.0), true),
            ((-1e-300, 0.5), false),
        ] {
            assert_eq!(l.contains(Point::new(p.0, p.1)), inside, "{p:?}");
        }
        // Along the notch's sides, through the reflex corner: inside.
        assert!(l.contains_segment(Point::new(2.0, 1.0), Point::new(1.0, 1.0)));
        assert!(l.contains_segment(Point::new(2.0, 1.0), Point::new(0.0, 1.0)));
        // Across the notch: outside.
        assert!(!l.contains_segment(Point::new(2.0, 1.0), Point::new(1.0, 2.0)));
        // Through the reflex corner diagonally: inside (touches only there).
        assert!(l.contains_segment(Point::new(2.0, 0.0), Point::new(0.0, 2.0)));
    }

    /// Containment of random points against a brute-force crossing count
    /// with a horizontal ray at a generic height.
    #[test]
    fn containment_agrees_with_ray_casting() {
        let l = l_shape();
        let mut state = 9;
        for _ in 0..2000 {
            let p = Point::new(
                splitmix(&mut state) * 2.4 - 0.2,
                splitmix(&mut state) * 2.4 - 0.2,
            );
            let crossings = l
                .sides()
                .filter(|s| {
                    (s.a.y > p.y) != (s.b.y > p.y)
                        && p.x < s.a.x + (p.y - s.a.y) / (s.b.y - s.a.y) * (s.b.x - s.a.x)
                })
                .count();
            assert_eq!(l.contains(p), crossings % 2 == 1, "{p:?}");
        }
    }

    #[test]
    fn convex_pieces_cover_the_polygon() {
        let l = l_shape();
        let pieces = l.convex_pieces();
        assert_eq!(pieces.len(), 2);
        let total: f64 = pieces
            .iter()
            .map(|p| {
                let c: Vec<Point> = p.iter().map(|&i| l.corners()[i]).collect();
                signed_area(&c)
            })
            .sum();
        assert!((total - l.area()).abs() < 1e-12);
        for p in &pieces {
            let c: Vec<Point> = p.iter().map(|&i| l.corners()[i]).collect();
            assert!(Polygon::new(c).unwrap().is_convex());
        }
        // A random star-shaped polygon: pieces are convex and tile it.
        let mut state = 3;
        let n = 24;
        let star: Vec<Point> = (0..n)
            .map(|k| {
                let a = k as f64 / n as f64 * std::f64::consts::TAU;
                let r = 1.0 + 2.0 * splitmix(&mut state);
                Point::new(r * a.cos(), r * a.sin())
            })
            .collect();
        let star = Polygon::new(star).unwrap();
        let pieces = star.convex_pieces();
        let total: f64 = pieces
            .iter()
            .map(|p| signed_area(&p.iter().map(|&i| star.corners()[i]).collect::<Vec<_>>()))
            .sum();
        assert!((total - star.area()).abs() < 1e-9 * star.area());
        assert!(pieces.len() < n);
    }
}
