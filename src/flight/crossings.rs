//! Counting how a set of trajectories meet, pair by pair.

use crate::geometry::segment_grid::SegmentGrid;
use crate::geometry::{Segment, SegmentRelation, segment_relation};

/// How many pairs of trajectories meet, and how.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct IntersectionCounts {
    /// Pairs whose interiors cross at one point (the paper's collisions).
    pub crossings: usize,
    /// Pairs that touch at a point or overlap along a line.
    pub touching: usize,
}

/// Classifies every pair of `segments`.
///
/// Returns the counts of proper crossings and of touching or overlapping
/// pairs. Expected near-linear time for short segments, through a
/// segment grid; every candidate pair is decided exactly.
///
/// # Examples
/// ```
/// use cofre::flight::crossings::count_intersections;
/// use cofre::geometry::{Point, Segment};
/// let s = [
///     Segment::new(Point::new(0.0, 0.0), Point::new(10.0, 10.0)),
///     Segment::new(Point::new(0.0, 10.0), Point::new(10.0, 0.0)),
///     Segment::new(Point::new(10.0, 10.0), Point::new(10.0, 5.0)),
/// ];
/// let c = count_intersections(&s);
/// assert_eq!((c.crossings, c.touching), (1, 1));
/// ```
pub fn count_intersections(segments: &[Segment]) -> IntersectionCounts {
    // Exact copies are classified once, their pairs counted: copies of a
    // segment all touch (or overlap) each other.
    let mut index: std::collections::HashMap<[u64; 4], usize> = std::collections::HashMap::new();
    let mut distinct: Vec<(Segment, usize)> = Vec::new();
    for s in segments {
        let key = [s.a.x, s.a.y, s.b.x, s.b.y].map(|v| (v + 0.0).to_bits());
        let k = *index.entry(key).or_insert_with(|| {
            distinct.push((*s, 0));
            distinct.len() - 1
        });
        distinct[k].1 += 1;
    }
    let (mut x0, mut y0, mut x1, mut y1) = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    for (s, _) in &distinct {
        for p in [s.a, s.b] {
            (x0, y0, x1, y1) = (x0.min(p.x), y0.min(p.y), x1.max(p.x), y1.max(p.y));
        }
    }
    if distinct.is_empty() {
        (x0, y0, x1, y1) = (0.0, 0.0, 1.0, 1.0);
    }
    let mut grid = SegmentGrid::new(x0, y0, x1, y1, distinct.len());
    for &(s, _) in &distinct {
        grid.insert(s);
    }
    let add = |a: IntersectionCounts, b: IntersectionCounts| IntersectionCounts {
        crossings: a.crossings.saturating_add(b.crossings),
        touching: a.touching.saturating_add(b.touching),
    };
    let each = grid.map_earlier(|i, earlier| {
        let (s, m) = distinct[i];
        let mut counts = IntersectionCounts {
            crossings: 0,
            touching: m * (m - 1) / 2,
        };
        for &j in earlier {
            let pairs = m * distinct[j].1;
            let met = match segment_relation(&s, &distinct[j].0) {
                SegmentRelation::Disjoint => continue,
                SegmentRelation::ProperCrossing => IntersectionCounts {
                    crossings: pairs,
                    touching: 0,
                },
                SegmentRelation::Touching | SegmentRelation::CollinearOverlap => {
                    IntersectionCounts {
                        crossings: 0,
                        touching: pairs,
                    }
                }
            };
            counts = add(counts, met);
        }
        counts
    });
    each.into_iter().fold(IntersectionCounts::default(), add)
}
