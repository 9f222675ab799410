//! The four zones of the paper's Fig. 4(b), and which positions each may use.
//!
//! The diagonals cut the region into four closed triangles around the centre
//! `C`: zone 1 at the top (`S1`, `T2`, `C`), zone 2 on the left (`S1`, `S2`,
//! `C`), zone 3 at the bottom (`S2`, `T1`, `C`) and zone 4 on the right
//! (`T1`, `T2`, `C`). A point on a diagonal lies in two (the centre in all
//! four) and belongs to the lowest-numbered one. Membership is decided with
//! exact orientation predicates.
//!
//! A potential position is related to a zone through the half of its line it
//! lies on (see [`zones_of_half`]): the two half-diagonals that bound a zone.

use crate::barrier::region::{Barrier, Region};
use crate::geometry::{Orientation, Point, orient};

/// One of the four zones.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Zone {
    /// The top triangle (`S1`, `T2`, centre).
    Top = 1,
    /// The left triangle (`S1`, `S2`, centre).
    Left = 2,
    /// The bottom triangle (`S2`, `T1`, centre).
    Bottom = 3,
    /// The right triangle (`T1`, `T2`, centre).
    Right = 4,
}

impl Zone {
    /// All four zones in numbering order.
    pub const ALL: [Zone; 4] = [Zone::Top, Zone::Left, Zone::Bottom, Zone::Right];

    /// The zone's number, 1 to 4, as in the paper.
    pub fn number(self) -> u8 {
        self as u8
    }
}

/// Which half of its barrier line a point lies on, by arc length from `S`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Half {
    /// Arc length below `D/2`.
    First,
    /// Arc length above `D/2`.
    Second,
    /// Arc length `D/2`: the centre, in both halves.
    Both,
}

/// A set of zones.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct ZoneSet(u8);

impl ZoneSet {
    /// The empty set.
    pub const EMPTY: ZoneSet = ZoneSet(0);

    /// The set holding `zone` alone.
    pub fn only(zone: Zone) -> ZoneSet {
        ZoneSet(1 << (zone.number() - 1))
    }

    /// True when `zone` is in the set.
    pub fn contains(self, zone: Zone) -> bool {
        self.0 & ZoneSet::only(zone).0 != 0
    }

    /// The union of two sets.
    pub fn union(self, other: ZoneSet) -> ZoneSet {
        ZoneSet(self.0 | other.0)
    }

    /// The zones in the set, in numbering order.
    pub fn iter(self) -> impl Iterator<Item = Zone> {
        Zone::ALL.into_iter().filter(move |z| self.contains(*z))
    }
}

/// The zone a point belongs to: the lowest-numbered closed triangle holding it.
///
/// Points outside the region are classified by the same half-planes.
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::barrier::region::Region;
/// use cofre::barrier::zones::{zone_of, Zone};
/// let region = Region::new(1000.0, 1000.0);
/// assert_eq!(zone_of(&region, Point::new(500.0, 900.0)), Zone::Top);
/// assert_eq!(zone_of(&region, Point::new(100.0, 500.0)), Zone::Left);
/// // On L1 between zones 1 and 2, and at the centre: the lower number wins.
/// assert_eq!(zone_of(&region, Point::new(250.0, 750.0)), Zone::Top);
/// assert_eq!(zone_of(&region, region.centre()), Zone::Top);
/// ```
pub fn zone_of(region: &Region, p: Point) -> Zone {
    // Above L1 (towards T2) is to the left of S1 → T1; above L2 (towards S1)
    // is to the left of S2 → T2.
    let above_l1 = orient(region.s1(), region.t1(), p);
    let above_l2 = orient(region.s2(), region.t2(), p);
    let at_least = |o: Orientation| o != Orientation::Clockwise;
    let at_most = |o: Orientation| o != Orientation::CounterClockwise;
    if at_least(above_l1) && at_least(above_l2) {
        Zone::Top
    } else if at_most(above_l1) && at_least(above_l2) {
        Zone::Left
    } else if at_most(above_l1) && at_most(above_l2) {
        Zone::Bottom
    } else {
        Zone::Right
    }
}

/// The zones related to a position on `barrier` lying on `half` of it.
///
/// Zone 1 is bounded by the first half of L1 and the second half of L2, zone
/// 2 by the first halves of both, zone 3 by the second half of L1 and the
/// first half of L2, zone 4 by the second halves of both.
pub fn zones_of_half(barrier: Barrier, half: Half) -> ZoneSet {
    let set = |a: Zone, b: Zone| ZoneSet::only(a).union(ZoneSet::only(b));
    let first = match barrier {
        Barrier::L1 => set(Zone::Top, Zone::Left),
        Barrier::L2 => set(Zone::Left, Zone::Bottom),
    };
    let second = match barrier {
        Barrier::L1 => set(Zone::Bottom, Zone::Right),
        Barrier::L2 => set(Zone::Top, Zone::Right),
    };
    match half {
        Half::First => first,
        Half::Second => second,
        Half::Both => first.union(second),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interior_points_of_each_triangle() {
        let r = Region::new(1000.0, 600.0);
        assert_eq!(zone_of(&r, Point::new(500.0, 550.0)), Zone::Top);
        assert_eq!(zone_of(&r, Point::new(50.0, 300.0)), Zone::Left);
        assert_eq!(zone_of(&r, Point::new(500.0, 20.0)), Zone::Bottom);
        assert_eq!(zone_of(&r, Point::new(950.0, 300.0)), Zone::Right);
    }

    #[test]
    fn points_on_diagonals_take_the_lowest_zone() {
        let r = Region::new(1000.0, 1000.0);
        // L1 first half: zones 1 and 2 → 1. L1 second half: 3 and 4 → 3.
        assert_eq!(zone_of(&r, Point::new(100.0, 900.0)), Zone::Top);
        assert_eq!(zone_of(&r, Point::new(900.0, 100.0)), Zone::Bottom);
        // L2 first half: zones 2 and 3 → 2. L2 second half: 1 and 4 → 1.
        assert_eq!(zone_of(&r, Point::new(100.0, 100.0)), Zone::Left);
        assert_eq!(zone_of(&r, Point::new(900.0, 900.0)), Zone::Top);
        // Corners.
        assert_eq!(zone_of(&r, r.s1()), Zone::Top);
        assert_eq!(zone_of(&r, r.s2()), Zone::Left);
        assert_eq!(zone_of(&r, r.t1()), Zone::Bottom);
        assert_eq!(zone_of(&r, r.t2()), Zone::Top);
    }

    #[test]
    fn halves_bound_their_zones() {
        // Each zone is related to exactly two half-lines, as in Fig. 4(b).
        let related = |z: Zone| {
            let mut halves = vec![];
            for b in Barrier::BOTH {
                for h in [Half::First, Half::Second] {
                    if zones_of_half(b, h).contains(z) {
                        halves.push((b, h));
                    }
                }
            }
            halves
        };
        assert_eq!(
            related(Zone::Top),
            vec![(Barrier::L1, Half::First), (Barrier::L2, Half::Second)]
        );
        assert_eq!(
            related(Zone::Left),
            vec![(Barrier::L1, Half::First), (Barrier::L2, Half::First)]
        );
        assert_eq!(
            related(Zone::Bottom),
            vec![(Barrier::L1, Half::Second), (Barrier::L2, Half::First)]
        );
        assert_eq!(
            related(Zone::Right),
            vec![(Barrier::L1, Half::Second), (Barrier::L2, Half::Second)]
        );
        assert_eq!(zones_of_half(Barrier::L1, Half::Both).iter().count(), 4);
    }

    #[test]
    fn half_lines_lie_on_their_zones_boundaries() {
        // The midpoint of each half-line belongs (geometrically) to the zones
        // it is related to: check with a point nudged into each zone.
        let r = Region::new(800.0, 800.0);
        for b in Barrier::BOTH {
            let d = r.diagonal(b);
            for (h, t) in [(Half::First, 0.25), (Half::Second, 0.75)] {
                let m = d.a.lerp(d.b, t);
                let near: Vec<Zone> = [(0.0, 5.0), (0.0, -5.0), (5.0, 0.0), (-5.0, 0.0)]
                    .iter()
                    .map(|(dx, dy)| zone_of(&r, Point::new(m.x + dx, m.y + dy)))
                    .collect();
                for z in zones_of_half(b, h).iter() {
                    assert!(near.contains(&z), "{b:?} {h:?} {z:?}");
                }
            }
        }
    }
}
