//! The rectangular region of interest, its corners and its two diagonals.

use crate::geometry::{Point, Segment};
use serde::{Deserialize, Serialize};

/// The axis-aligned rectangle `[0, width] × [0, height]`, in metres.
///
/// Corners are named as in the paper (Fig. 2(c), Fig. 4(a)):
/// `S1 = (0, H)`, `T1 = (W, 0)`, `S2 = (0, 0)`, `T2 = (W, H)`.
///
/// # Examples
/// ```
/// use cofre::barrier::region::{Barrier, Region};
/// let region = Region::new(300.0, 400.0);
/// assert_eq!(region.diagonal_length(), 500.0);
/// assert_eq!(region.start(Barrier::L1), region.s1());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    /// Extent along x.
    pub width: f64,
    /// Extent along y.
    pub height: f64,
}

/// One of the two barrier lines of a reinforced barrier.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Barrier {
    /// `L1`, the diagonal from `S1 = (0, H)` to `T1 = (W, 0)` (barrier 1).
    L1,
    /// `L2`, the diagonal from `S2 = (0, 0)` to `T2 = (W, H)` (barrier 2).
    L2,
}

impl Barrier {
    /// Both barriers, in numbering order.
    pub const BOTH: [Barrier; 2] = [Barrier::L1, Barrier::L2];

    /// The barrier's number in files: 1 or 2.
    pub fn number(self) -> u8 {
        match self {
            Barrier::L1 => 1,
            Barrier::L2 => 2,
        }
    }
}

impl Region {
    /// Makes a region.
    pub const fn new(width: f64, height: f64) -> Self {
        Region { width, height }
    }

    /// Corner `S1 = (0, H)`.
    pub fn s1(&self) -> Point {
        Point::new(0.0, self.height)
    }
    /// Corner `T1 = (W, 0)`.
    pub fn t1(&self) -> Point {
        Point::new(self.width, 0.0)
    }
    /// Corner `S2 = (0, 0)`.
    pub fn s2(&self) -> Point {
        Point::new(0.0, 0.0)
    }
    /// Corner `T2 = (W, H)`.
    pub fn t2(&self) -> Point {
        Point::new(self.width, self.height)
    }

    /// The centre, where the diagonals meet.
    pub fn centre(&self) -> Point {
        Point::new(self.width / 2.0, self.height / 2.0)
    }

    /// Where a barrier line starts (`S1` or `S2`).
    pub fn start(&self, barrier: Barrier) -> Point {
        match barrier {
            Barrier::L1 => self.s1(),
            Barrier::L2 => self.s2(),
        }
    }

    /// Where a barrier line ends (`T1` or `T2`).
    pub fn end(&self, barrier: Barrier) -> Point {
        match barrier {
            Barrier::L1 => self.t1(),
            Barrier::L2 => self.t2(),
        }
    }

    /// The barrier line as a segment from its `S` corner to its `T` corner.
    pub fn diagonal(&self, barrier: Barrier) -> Segment {
        Segment::new(self.start(barrier), self.end(barrier))
    }

    /// Length `D` of either diagonal.
    pub fn diagonal_length(&self) -> f64 {
        self.width.hypot(self.height)
    }

    /// True when `p` lies in the closed rectangle.
    pub fn contains(&self, p: Point) -> bool {
        p.x >= 0.0 && p.x <= self.width && p.y >= 0.0 && p.y <= self.height
    }
}
