//! The exact MUCofRE optimum: the least total distance assignment of UAVs to
//! every potential position, with no two trajectories crossing.
//!
//! # Why a minimum-total assignment answers MUCofRE
//! Suppose two straight moves `a → c` and `b → d` of a minimum-total
//! assignment crossed properly, at a point `x` interior to both. Then by the
//! triangle inequality
//! `|a − d| + |b − c| ≤ (|a − x| + |x − d|) + (|b − x| + |x − c|) = |a − c| + |b − d|`,
//! with equality only if `x` lies on segment `a d` and on segment `b c`,
//! which for a proper crossing would put all four points on one line —
//! impossible, since proper crossings are not collinear. So swapping the two
//! targets would be strictly shorter, contradicting minimality: a minimum
//! total assignment has no proper crossings, and the paper's collision-free
//! constraint costs nothing. (The same argument shows that no move passes
//! through another's target unless the four points are collinear.)
//!
//! Floating-point rounding can leave the solver a near-tie between a crossing
//! pair and its swap, and degenerate inputs (UAVs on a diagonal, collinear
//! starts, UAVs already on positions) give exact ties. So after solving,
//! [`uncross`] applies the swap to every proper crossing (each strictly
//! shortens the true total, so it ends), and among collinear ties keeps the
//! order along the shared line: the UAV in front flies on, the one behind
//! stops at the nearer position, so that no UAV flies through a spot where
//! another already hovers.

use super::lap::{LapError, assign};
use super::line_auction::line_auction;
use super::{Assignment, Fate, Instance};
use crate::geometry::segment_grid::SegmentGrid;
use crate::geometry::{Orientation, Point, Segment, SegmentRelation, orient, segment_relation};

/// Up to this many positions the dense shortest-augmenting-path solver
/// ([`super::lap::assign`], exact to rounding) is used; above, the auction
/// with best-position queries ([`line_auction`], proven within a relative
/// gap of 1e-10), which is far faster at fleet scale.
pub const DENSE_LIMIT: usize = 300;

/// Solves MUCofRE exactly.
///
/// Returns the assignment of least total distance that fills every
/// position (with more UAVs than positions, the unused ones are
/// [`Fate::Idle`]), with zero proper crossings, and collinear ties broken
/// so that order along a shared line is kept (see the module docs). The
/// total equals the dense optimum to `1e-9` relative or better (the tests
/// check it against brute force, the ILP, and the two solvers against each
/// other; the auction proves its own gap over every pair).
///
/// Complexity: up to [`DENSE_LIMIT`] positions, that of
/// [`super::lap::assign`] (`O(n²·k)` worst case for `n` positions and `k`
/// UAVs); above, that of [`line_auction`] (about a second for 5,000 uniform
/// UAVs, see `benches/optimal.rs`); then near-linear uncrossing rounds.
///
/// # Errors
/// Never for valid scenarios (every UAV can reach every position); the
/// `Result` carries [`LapError::TooFewColumns`] for fewer UAVs than
/// positions.
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::barrier::potential_positions::potential_positions;
/// use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
/// use cofre::solvers::{optimal, Fate, Instance};
/// let terrain = Terrain::single(Region::new(100.0, 100.0), LayoutKind::Diagonals).unwrap();
/// let positions = potential_positions(&terrain, 80.0, 3.0);
/// let starts = [Point::new(60.0, 90.0), Point::new(95.0, 40.0), Point::new(40.0, 5.0), Point::new(10.0, 50.0)];
/// let a = optimal(&Instance { terrain: &terrain, starts: &starts, positions: &positions }).unwrap();
/// assert!(a.fates.iter().all(|f| matches!(f, Fate::Serves(_))));
/// ```
pub fn optimal(instance: &Instance<'_>) -> Result<Assignment, LapError> {
    let solution = if instance.positions.len() <= DENSE_LIMIT {
        let targets: Vec<Point> = instance.positions.iter().map(|p| p.point).collect();
        assign(&targets, instance.starts, f64::INFINITY)?
    } else {
        line_auction(instance)?.solution
    };
    let mut assignment = Assignment::from_hosts(&solution.column_of_row, instance.starts.len());
    uncross(instance, &mut assignment);
    Ok(assignment)
}

/// Removes proper crossings and orders collinear ties in `assignment`,
/// never lengthening the total by more than rounding.
///
/// Repeats until nothing changes (at most `4·k + 16` rounds):
/// - a properly crossing pair `a → c`, `b → d` becomes `a → d`, `b → c`,
///   strictly shorter in exact arithmetic;
/// - a pair whose moves lie on one line and overlap or touch, flown in the
///   same direction, is reassigned in order along the line — the UAV in
///   front takes the farther position — when that costs no more (it never
///   does more, in exact arithmetic: on a line the in-order matching is a
///   minimum);
/// - a move that passes through another UAV's target, all four points on
///   one line, likewise.
pub fn uncross(instance: &Instance<'_>, assignment: &mut Assignment) {
    let positions = instance.positions;
    let starts = instance.starts;
    if starts.is_empty() {
        return;
    }
    let served: Vec<usize> = (0..starts.len())
        .filter(|&u| matches!(assignment.fates[u], Fate::Serves(_)))
        .collect();
    let target = |a: &Assignment, u: usize| match a.fates[u] {
        Fate::Serves(p) => positions[p].point,
        _ => unreachable!("only served UAVs are uncrossed"),
    };
    let (mut lo, mut hi) = (starts[0], starts[0]);
    for p in starts.iter().chain(positions.iter().map(|p| &p.point)) {
        lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    for _round in 0..4 * served.len() + 16 {
        // Every pair once, the later move of the served order against the
        // earlier ones, in that order (in parallel, listed as one pass in
        // order would list them).
        let segments: Vec<Segment> = served
            .iter()
            .map(|&u| Segment::new(starts[u], target(assignment, u)))
            .collect();
        let mut grid = SegmentGrid::new(lo.x, lo.y, hi.x, hi.y, served.len());
        for &s in &segments {
            grid.insert(s);
        }
        let found = grid.map_earlier(|later, earlier| {
            let (u, s) = (served[later], &segments[later]);
            let swaps = earlier.iter().map(|&e| (served[e], &segments[e]));
            swaps
                .filter(|&(w, t)| {
                    should_swap(starts[u], s.b, starts[w], t.b, segment_relation(s, t))
                })
                .map(|(w, _)| (u, w))
                .collect::<Vec<_>>()
        });
        let swaps: Vec<(usize, usize)> = found.into_iter().flatten().collect();
        if swaps.is_empty() {
            return;
        }
        // Apply disjoint swaps only; the next round finds the rest.
        let mut touched = std::collections::HashSet::new();
        for (u, w) in swaps {
            if touched.contains(&u) || touched.contains(&w) {
                continue;
            }
            touched.insert(u);
            touched.insert(w);
            assignment.fates.swap(u, w);
        }
    }
}

/// Whether moves `a → c` and `b → d`, meeting as `relation`, should swap targets.
fn should_swap(a: Point, c: Point, b: Point, d: Point, relation: SegmentRelation) -> bool {
    let now = a.distance(c) + b.distance(d);
    let swapped = a.distance(d) + b.distance(c);
    let slack = 1e-12 * (1.0 + now);
    match relation {
        SegmentRelation::Disjoint => false,
        SegmentRelation::ProperCrossing => swapped <= now + slack,
        SegmentRelation::Touching | SegmentRelation::CollinearOverlap => {
            let collinear = [b, d]
                .iter()
                .all(|&p| orient(a, c, p) == Orientation::Collinear)
                && orient(a, b, d) == Orientation::Collinear
                && orient(a, b, c) == Orientation::Collinear;
            if !collinear || swapped > now + slack {
                return false;
            }
            // Order along the line: parametrise by the line's direction.
            let dir = if a != c {
                (c.x - a.x, c.y - a.y)
            } else {
                (d.x - b.x, d.y - b.y)
            };
            if dir == (0.0, 0.0) {
                return false;
            }
            let t = |p: Point| p.x * dir.0 + p.y * dir.1;
            // In order: the start further along takes the target further along.
            let in_order = (t(a) - t(b)) * (t(c) - t(d)) >= 0.0;
            let swapped_in_order = (t(a) - t(b)) * (t(d) - t(c)) >= 0.0;
            !in_order && swapped_in_order
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::barrier::potential_positions::potential_positions;
    use crate::barrier::region::Region;
    use crate::barrier::{Terrain, layout::LayoutKind};

    fn two_by_two(starts: &[Point], fates: [Fate; 2]) -> (Vec<Fate>, f64, f64) {
        let terrain = Terrain::single(Region::new(100.0, 100.0), LayoutKind::Diagonals).unwrap();
        // r > D: the positions are T1 = (100, 0) and T2 = (100, 100).
        let positions = potential_positions(&terrain, 200.0, 0.0);
        let instance = Instance {
            terrain: &terrain,
            starts,
            positions: &positions,
        };
        let total = |a: &Assignment| -> f64 {
            a.fates
                .iter()
                .enumerate()
                .map(|(u, f)| match f {
                    Fate::Serves(p) => starts[u].distance(positions[*p].point),
                    _ => 0.0,
                })
                .sum()
        };
        let mut a = Assignment {
            fates: fates.to_vec(),
        };
        let before = total(&a);
        uncross(&instance, &mut a);
        let after = total(&a);
        (a.fates, before, after)
    }

    #[test]
    fn a_proper_crossing_is_swapped_and_shorter() {
        // u0 at (0, 90) to T1 and u1 at (0, 10) to T2 cross in the middle.
        let starts = [Point::new(0.0, 90.0), Point::new(0.0, 10.0)];
        let (fates, before, after) = two_by_two(&starts, [Fate::Serves(0), Fate::Serves(1)]);
        assert_eq!(fates, vec![Fate::Serves(1), Fate::Serves(0)]);
        assert!(after < before);
    }

    #[test]
    fn a_collinear_tie_is_put_in_order() {
        // Two UAVs on the right side, u0 at (100, 30) behind u1 at (100, 60),
        // and two targets above both, (100, 80) and T2: equal totals either
        // way; the one in front must take the farther, T2.
        let terrain = Terrain::single(Region::new(100.0, 100.0), LayoutKind::Diagonals).unwrap();
        let mut positions = potential_positions(&terrain, 200.0, 0.0);
        positions[0].point = Point::new(100.0, 80.0);
        let starts = [Point::new(100.0, 30.0), Point::new(100.0, 60.0)];
        let instance = Instance {
            terrain: &terrain,
            starts: &starts,
            positions: &positions,
        };
        // Out of order: the one behind flies through (100, 80) to T2.
        let mut a = Assignment {
            fates: vec![Fate::Serves(1), Fate::Serves(0)],
        };
        uncross(&instance, &mut a);
        assert_eq!(a.fates, vec![Fate::Serves(0), Fate::Serves(1)]);
        // In order already: left alone.
        uncross(&instance, &mut a);
        assert_eq!(a.fates, vec![Fate::Serves(0), Fate::Serves(1)]);
    }

    #[test]
    fn disjoint_moves_are_left_alone() {
        let starts = [Point::new(90.0, 10.0), Point::new(90.0, 90.0)];
        let (fates, before, after) = two_by_two(&starts, [Fate::Serves(0), Fate::Serves(1)]);
        assert_eq!(fates, vec![Fate::Serves(0), Fate::Serves(1)]);
        assert_eq!(before, after);
    }
}
