//! Which stretches of a layout's edges the sensing disks leave uncovered.
//!
//! # Tolerances
//! Each disk covers the interval `arc ± √(r² − h²)` of an edge (floating
//! point); gaps shorter than [`GAP_TOLERANCE`] times the edge's length are
//! ignored, so that disks placed `r` apart by Algorithm 1 meet.

use crate::barrier::disks::Radii;
use crate::barrier::edge::Edge;
use crate::geometry::Point;

/// Relative length below which a gap is ignored (see the module docs).
pub const GAP_TOLERANCE: f64 = 1e-9;

/// The uncovered stretches of one edge, as `(from, to)` arc lengths from
/// its `from` end, given disk centres and their radii (one for all, or one
/// each: [`Radii`]).
///
/// # Panics
/// Unless there are as many radii as centres, when there is one each.
///
/// # Examples
/// ```
/// use cofre::barrier::{coverage::edge_gaps, edge::Edge};
/// use cofre::geometry::Point;
/// let edge = Edge { from: Point::new(0.0, 0.0), to: Point::new(300.0, 400.0) }; // length 500
/// // One disk of radius 100 at the middle leaves both ends open.
/// let gaps = edge_gaps(&edge, &[Point::new(150.0, 200.0)], 100.0);
/// assert_eq!(gaps.len(), 2);
/// assert!((gaps[0].1 - 150.0).abs() < 1e-9 && (gaps[1].0 - 350.0).abs() < 1e-9);
/// // Radii of their own: 30 + 40 reach x = 70 from both sides …
/// let edge = Edge { from: Point::new(0.0, 0.0), to: Point::new(100.0, 0.0) };
/// let centres = [Point::new(30.0, 0.0), Point::new(100.0, 0.0)];
/// assert!(edge_gaps(&edge, &centres, &[30.0, 40.0]).is_empty());
/// // … but not with the second range 30.
/// assert_eq!(edge_gaps(&edge, &centres, &[30.0, 30.0]).len(), 1);
/// ```
pub fn edge_gaps<'a>(
    edge: &Edge,
    centres: &[Point],
    radii: impl Into<Radii<'a>>,
) -> Vec<(f64, f64)> {
    let radii = radii.into();
    if let Radii::Each(list) = radii {
        assert_eq!(centres.len(), list.len(), "one radius per centre");
    }
    gaps_with(edge, centres, |i| radii.of(i))
}

fn gaps_with(edge: &Edge, centres: &[Point], radius: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
    let d = edge.length();
    let s = edge.from;
    if d == 0.0 {
        let covered = centres
            .iter()
            .enumerate()
            .any(|(i, c)| c.distance(s) <= radius(i));
        return if covered { vec![] } else { vec![(0.0, 0.0)] };
    }
    let mut intervals: Vec<(f64, f64)> = centres
        .iter()
        .enumerate()
        .filter_map(|(i, &c)| covered_by(edge, c, radius(i)))
        .collect();
    intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
    gaps_between(d, intervals)
}

/// The stretch `(from, to)` of `edge` (arc lengths from its `from` end,
/// floating point) that the disk of radius `r` at `c` covers, if any: the
/// interval `arc ± √(r² − h²)` clipped to the edge. For edges of positive
/// length; what [`edge_gaps`] works from.
pub(crate) fn covered_by(edge: &Edge, c: Point, r: f64) -> Option<(f64, f64)> {
    let d = edge.length();
    let (s, t) = (edge.from, edge.to);
    let dir = ((t.x - s.x) / d, (t.y - s.y) / d);
    let (ox, oy) = (c.x - s.x, c.y - s.y);
    let arc = ox * dir.0 + oy * dir.1;
    let h = (ox * dir.1 - oy * dir.0).abs();
    (h <= r)
        .then(|| {
            let half = (r * r - h * h).sqrt();
            ((arc - half).max(0.0), (arc + half).min(d))
        })
        .filter(|(a, b)| a <= b)
}

/// The gaps of an edge of length `d` between covered stretches given in
/// order of their starts (in any order among equal starts: the answer is
/// the same), gaps below [`GAP_TOLERANCE`] ignored.
pub(crate) fn gaps_between(
    d: f64,
    intervals: impl IntoIterator<Item = (f64, f64)>,
) -> Vec<(f64, f64)> {
    let slack = GAP_TOLERANCE * d;
    let mut gaps = Vec::new();
    let mut covered = 0.0f64;
    for (a, b) in intervals {
        if a > covered + slack {
            gaps.push((covered, a));
        }
        covered = covered.max(b);
    }
    if covered < d - slack {
        gaps.push((covered, d));
    }
    gaps
}
