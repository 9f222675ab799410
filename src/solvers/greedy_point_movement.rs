//! Greedy-Point-Movement, the paper's Algorithm 2, made deterministic and
//! total.
//!
//! UAVs are taken in input order. Each one's candidates are the free
//! positions related to its zone — the face of its region's layout that
//! holds it ([`crate::barrier::Terrain::zone_of`]; on the paper's rectangle
//! the four triangles of Fig. 4(b)), the positions on that face's edges —
//! in order of distance, then position number; a UAV outside every region
//! takes every free position as a candidate; it takes the first whose straight
//! trajectory meets no trajectory planned so far (closed segments: touching
//! and collinear overlap count). A taken position leaves every zone.
//!
//! The paper's inner loop never ends when every candidate of the zone
//! conflicts or the zone has none left; here the UAV then falls back to the
//! free positions of the other zones, in the same order, and when none of
//! those works either it is [`Fate::Unassigned`]. UAVs left over once every
//! position is taken are [`Fate::Idle`].

use super::{Assignment, Fate, Instance};
use crate::geometry::segment_grid::SegmentGrid;
use crate::geometry::{Point, Segment, segment_relation};
use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

/// A candidate position ordered by squared distance, then index.
#[derive(Clone, Copy, PartialEq)]
struct Candidate {
    distance_squared: f64,
    position: usize,
}

impl Eq for Candidate {}

impl Ord for Candidate {
    fn cmp(&self, other: &Self) -> Ordering {
        self.distance_squared
            .total_cmp(&other.distance_squared)
            .then(self.position.cmp(&other.position))
    }
}

impl PartialOrd for Candidate {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Runs Greedy-Point-Movement.
///
/// Returns one fate per UAV: the position it flies to, or `Unassigned`, or
/// `Idle`. Distances are compared as exact squared distances, which orders
/// them as Euclidean distances do. No two planned trajectories meet, by
/// construction.
///
/// Complexity: `O(k·n log n)` in the worst case for `k` UAVs and `n`
/// positions, `O(k·n)` when the first candidates are accepted (the usual
/// case); trajectory conflicts are found through a segment grid.
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::barrier::potential_positions::potential_positions;
/// use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
/// use cofre::solvers::{greedy_point_movement, Fate, Instance};
/// let terrain = Terrain::single(Region::new(100.0, 100.0), LayoutKind::Diagonals).unwrap();
/// let positions = potential_positions(&terrain, 80.0, 3.0); // 4 positions
/// let starts = [
///     Point::new(50.0, 90.0), Point::new(10.0, 50.0),
///     Point::new(50.0, 10.0), Point::new(90.0, 50.0),
/// ];
/// let a = greedy_point_movement(&Instance { terrain: &terrain, starts: &starts, positions: &positions });
/// assert!(a.fates.iter().all(|f| matches!(f, Fate::Serves(_))));
/// ```
pub fn greedy_point_movement(instance: &Instance<'_>) -> Assignment {
    let positions = instance.positions;
    let terrain = instance.terrain;
    let mut free = vec![true; positions.len()];
    let mut free_count = positions.len();
    let mut fates = vec![Fate::Idle; instance.starts.len()];
    let (mut lo, mut hi) = terrain.bounds();
    for p in instance.starts {
        lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    let mut planned = SegmentGrid::new(
        lo.x,
        lo.y,
        hi.x,
        hi.y,
        positions.len().min(instance.starts.len()),
    );
    for (uav, &start) in instance.starts.iter().enumerate() {
        if free_count == 0 {
            break;
        }
        // Outside every region, every position is a candidate.
        let zone = terrain.zone_of(start);
        let mut related = Vec::new();
        let mut others = Vec::new();
        for (p, position) in positions.iter().enumerate() {
            if free[p] {
                let c = Reverse(Candidate {
                    distance_squared: start.distance_squared(position.point),
                    position: p,
                });
                if zone.is_none_or(|z| position.serves_zone(z)) {
                    related.push(c);
                } else {
                    others.push(c);
                }
            }
        }
        let mut first_clear = |candidates: Vec<Reverse<Candidate>>| {
            let mut heap = BinaryHeap::from(candidates);
            while let Some(Reverse(c)) = heap.pop() {
                let path = Segment::new(start, positions[c.position].point);
                let blocked = planned.any_candidate(&path, |_, other| {
                    segment_relation(&path, other).intersects()
                });
                if !blocked {
                    planned.insert(path);
                    return Some(c.position);
                }
            }
            None
        };
        fates[uav] = match first_clear(related).or_else(|| first_clear(others)) {
            Some(p) => {
                free[p] = false;
                free_count -= 1;
                Fate::Serves(p)
            }
            None => Fate::Unassigned,
        };
    }
    Assignment { fates }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::barrier::potential_positions::potential_positions;
    use crate::barrier::region::Region;
    use crate::barrier::{Terrain, layout::LayoutKind};

    fn terrain(region: Region) -> Terrain {
        Terrain::single(region, LayoutKind::Diagonals).unwrap()
    }

    fn run(region: Region, r: f64, starts: &[Point]) -> Vec<Fate> {
        let terrain = terrain(region);
        let positions = potential_positions(&terrain, r, 3.0);
        greedy_point_movement(&Instance {
            terrain: &terrain,
            starts,
            positions: &positions,
        })
        .fates
    }

    /// Worked by hand. 100 × 100, r = 80: D = 141.42 and one interior point
    /// per line, so p1 = (56.57, 43.43) on L1, p2 = T1 = (100, 0),
    /// p3 = (56.57, 56.57) on L2, p4 = T2 = (100, 100). Every arc (80 and D)
    /// exceeds D/2 = 70.71, so all four lie on second halves: zone 1 gets p3,
    /// p4; zone 2 none; zone 3 p1, p2; zone 4 all four.
    ///
    /// - u1 (60, 90), zone 1: p3 at 33.6 beats p4 at 41.2 → p3.
    /// - u2 (95, 40), zone 4: p1 at 38.6 → p1.
    /// - u3 (40, 5), zone 3: p2, the one free related position → p2.
    /// - u4 (10, 50), zone 2 has none; fallback p4, but u4 → p4 crosses
    ///   u1 → p3 (near x = 58.5) → unassigned.
    /// - u5 (1, 1) lies on L2 (zone 2, none); fallback p4 along L2 touches
    ///   u1's end p3, which lies on L2 → unassigned.
    /// - u6 (100, 60), zone 4: p4 straight up the right side → p4.
    /// - u7: every position taken → idle.
    #[test]
    fn hand_worked_instance() {
        let region = Region::new(100.0, 100.0);
        let starts = [
            Point::new(60.0, 90.0),
            Point::new(95.0, 40.0),
            Point::new(40.0, 5.0),
            Point::new(10.0, 50.0),
            Point::new(1.0, 1.0),
            Point::new(100.0, 60.0),
            Point::new(50.0, 95.0),
        ];
        use Fate::*;
        assert_eq!(
            run(region, 80.0, &starts),
            vec![
                Serves(2),
                Serves(0),
                Serves(1),
                Unassigned,
                Unassigned,
                Serves(3),
                Idle
            ]
        );
    }

    /// u1 (95, 40) takes p1; u2 (75, 30) is nearest p3 (32.3) but that path
    /// crosses u1's, so it takes the next related one, p2 (39.1).
    #[test]
    fn skips_a_crossing_candidate() {
        let region = Region::new(100.0, 100.0);
        let positions = potential_positions(&terrain(region.clone()), 80.0, 3.0);
        let starts = [Point::new(95.0, 40.0), Point::new(75.0, 30.0)];
        let first = Segment::new(starts[0], positions[0].point);
        let nearest = Segment::new(starts[1], positions[2].point);
        assert_eq!(
            segment_relation(&first, &nearest),
            crate::geometry::SegmentRelation::ProperCrossing
        );
        assert_eq!(
            run(region, 80.0, &starts),
            vec![Fate::Serves(0), Fate::Serves(1)]
        );
    }

    /// r larger than the diagonal: the positions are T1 = p1 and T2 = p2.
    #[test]
    fn collinear_overlap_blocks_and_ties_take_the_lower_number() {
        let region = Region::new(100.0, 100.0);
        // u1 at (100, 50) is 50 from both corners: the tie goes to p1.
        // u2 at (100, 60) flies up the side to T2, clear of u1's path down.
        let fates = run(
            region.clone(),
            200.0,
            &[Point::new(100.0, 50.0), Point::new(100.0, 60.0)],
        );
        assert_eq!(fates, vec![Fate::Serves(0), Fate::Serves(1)]);
        // u2 at (100, 20): its only candidate T2 lies past u1's start on the
        // same side, so the paths overlap along it: unassigned. u3 from S1
        // then reaches T2 along the top.
        let fates = run(
            region,
            200.0,
            &[
                Point::new(100.0, 50.0),
                Point::new(100.0, 20.0),
                Point::new(0.0, 100.0),
            ],
        );
        assert_eq!(
            fates,
            vec![Fate::Serves(0), Fate::Unassigned, Fate::Serves(1)]
        );
    }
}
