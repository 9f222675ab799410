//! Counting how a set of trajectories meet, pair by pair.

use crate::barrier::region::Region;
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

/// Classifies every pair of `segments` (all inside `region`).
///
/// Returns the counts of proper crossings and of touching or overlapping
/// pairs. Expected near-linear time for short segments, through a
/// [`SegmentGrid`]; every candidate pair is decided exactly.
///
/// # Examples
/// ```
/// use cofre::flight::crossings::count_intersections;
/// use cofre::geometry::{Point, Segment};
/// use cofre::barrier::region::Region;
/// let s = [
///     Segment::new(Point::new(0.0, 0.0), Point::new(10.0, 10.0)),
///     Segment::new(Point::new(0.0, 10.0), Point::new(10.0, 0.0)),
///     Segment::new(Point::new(10.0, 10.0), Point::new(10.0, 5.0)),
/// ];
/// let c = count_intersections(&Region::new(10.0, 10.0), &s);
/// assert_eq!((c.crossings, c.touching), (1, 1));
/// ```
pub fn count_intersections(region: &Region, segments: &[Segment]) -> IntersectionCounts {
    let mut grid = SegmentGrid::new(0.0, 0.0, region.width, region.height, segments.len());
    let mut counts = IntersectionCounts::default();
    for s in segments {
        grid.any_candidate(s, |_, t| {
            match segment_relation(s, t) {
                SegmentRelation::Disjoint => {}
                SegmentRelation::ProperCrossing => counts.crossings += 1,
                SegmentRelation::Touching | SegmentRelation::CollinearOverlap => {
                    counts.touching += 1
                }
            }
            false
        });
        grid.insert(*s);
    }
    counts
}
