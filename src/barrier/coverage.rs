//! Which stretches of a barrier line the sensing disks leave uncovered.
//!
//! # Tolerances
//! Each disk covers the interval `arc ± √(r² − h²)` of the line (floating
//! point); gaps shorter than [`GAP_TOLERANCE`] times the line's length are
//! ignored, so that disks placed `r` apart by Algorithm 1 meet.

use crate::barrier::region::{Barrier, Region};
use crate::geometry::Point;

/// Relative length below which a gap is ignored (see the module docs).
pub const GAP_TOLERANCE: f64 = 1e-9;

/// The uncovered stretches of one diagonal, as `(from, to)` arc lengths
/// from its start, given disk centres and radius `r`.
///
/// # Examples
/// ```
/// use cofre::barrier::{coverage::diagonal_gaps, region::{Barrier, Region}};
/// use cofre::geometry::Point;
/// let region = Region::new(300.0, 400.0); // diagonals of length 500
/// // One disk of radius 100 at the middle of L2 leaves both ends open.
/// let gaps = diagonal_gaps(&region, Barrier::L2, &[Point::new(150.0, 200.0)], 100.0);
/// assert_eq!(gaps.len(), 2);
/// assert!((gaps[0].1 - 150.0).abs() < 1e-9 && (gaps[1].0 - 350.0).abs() < 1e-9);
/// ```
pub fn diagonal_gaps(
    region: &Region,
    barrier: Barrier,
    centres: &[Point],
    r: f64,
) -> Vec<(f64, f64)> {
    let d = region.diagonal_length();
    let (s, t) = (region.start(barrier), region.end(barrier));
    let dir = ((t.x - s.x) / d, (t.y - s.y) / d);
    let mut intervals: Vec<(f64, f64)> = centres
        .iter()
        .filter_map(|c| {
            let (ox, oy) = (c.x - s.x, c.y - s.y);
            let arc = ox * dir.0 + oy * dir.1;
            let h = (ox * dir.1 - oy * dir.0).abs();
            (h <= r).then(|| {
                let half = (r * r - h * h).sqrt();
                ((arc - half).max(0.0), (arc + half).min(d))
            })
        })
        .filter(|(a, b)| a <= b)
        .collect();
    intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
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
