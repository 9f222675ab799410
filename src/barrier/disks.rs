//! Sensing disks: where UAVs stand and how far each sees. [`Radii`] is
//! one radius for every disk or one per disk, so that every function over
//! disks is one function for a fleet of one range and of mixed ranges;
//! [`Disks`] holds a formation's disks with the sensing tolerance applied,
//! in one place.
//!
//! # The sensing tolerance
//! Positions computed in floating point exactly `r` apart (or `r` from a
//! corner) should touch, and rounding can leave them a few ulps short.
//! Every check of a formation therefore gives a sensing range `r` the
//! radius [`sensing_radius`]`(r) = r · (1 + SENSING_TOLERANCE)`: 1 mm in
//! 1,000 km.

use crate::geometry::Point;

/// Relative enlargement of a sensing range in every check of a formation:
/// disks of radius `r · (1 + SENSING_TOLERANCE)` (see the module docs).
pub const SENSING_TOLERANCE: f64 = 1e-9;

/// The radius a barrier check gives a sensing range `range`:
/// `range · (1 + SENSING_TOLERANCE)` (see the module docs).
///
/// # Examples
/// ```
/// use cofre::barrier::disks::{SENSING_TOLERANCE, sensing_radius};
/// assert_eq!(sensing_radius(100.0), 100.0 * (1.0 + SENSING_TOLERANCE));
/// ```
pub fn sensing_radius(range: f64) -> f64 {
    range * (1.0 + SENSING_TOLERANCE)
}

/// The disks' radii: one for all, or one each (disk `i` has radius
/// `[i]`).
///
/// # Examples
/// ```
/// use cofre::barrier::disks::Radii;
/// assert_eq!(Radii::from(5.0).of(7), 5.0);
/// let each = [1.0, 2.0, 3.0];
/// assert_eq!(Radii::from(&each[..]).of(1), 2.0);
/// assert_eq!(Radii::from(&each[..]).largest(), 3.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Radii<'a> {
    /// Every disk has this radius.
    One(f64),
    /// Disk `i` has radius `[i]`.
    Each(&'a [f64]),
}

impl Radii<'_> {
    /// Disk `i`'s radius.
    ///
    /// # Panics
    /// For [`Radii::Each`], when there is no radius `i`.
    pub fn of(&self, i: usize) -> f64 {
        match self {
            Radii::One(r) => *r,
            Radii::Each(list) => list[i],
        }
    }

    /// The largest radius (0 for no disk).
    pub fn largest(&self) -> f64 {
        match self {
            Radii::One(r) => *r,
            Radii::Each(list) => list.iter().copied().fold(0.0, f64::max),
        }
    }

    /// One radius per disk, for `n` disks.
    pub fn to_vec(&self, n: usize) -> Vec<f64> {
        match self {
            Radii::One(r) => vec![*r; n],
            Radii::Each(list) => list.to_vec(),
        }
    }
}

impl From<f64> for Radii<'_> {
    fn from(r: f64) -> Self {
        Radii::One(r)
    }
}

impl<'a> From<&'a [f64]> for Radii<'a> {
    fn from(list: &'a [f64]) -> Self {
        Radii::Each(list)
    }
}

impl<'a> From<&'a Vec<f64>> for Radii<'a> {
    fn from(list: &'a Vec<f64>) -> Self {
        Radii::Each(list)
    }
}

impl<'a, const N: usize> From<&'a [f64; N]> for Radii<'a> {
    fn from(list: &'a [f64; N]) -> Self {
        Radii::Each(list)
    }
}

/// A formation's sensing disks: each UAV's place and its sensing range
/// enlarged by the sensing tolerance ([`sensing_radius`]), once.
///
/// # Examples
/// ```
/// use cofre::barrier::disks::{Disks, sensing_radius};
/// use cofre::geometry::Point;
/// let d = Disks::sensing(vec![Point::new(0.0, 0.0), Point::new(9.0, 0.0)], [5.0, 4.0]);
/// assert_eq!(d.radii, vec![sensing_radius(5.0), sensing_radius(4.0)]);
/// assert_eq!(d.radii().of(1), sensing_radius(4.0));
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Disks {
    /// Where each disk is.
    pub centres: Vec<Point>,
    /// Each disk's radius (the sensing range, enlarged).
    pub radii: Vec<f64>,
}

impl Disks {
    /// The disks of UAVs at `centres` seeing `ranges` (one per centre),
    /// each range enlarged by the sensing tolerance.
    ///
    /// # Panics
    /// Unless there is one range per centre.
    pub fn sensing(centres: Vec<Point>, ranges: impl IntoIterator<Item = f64>) -> Disks {
        let radii: Vec<f64> = ranges.into_iter().map(sensing_radius).collect();
        assert_eq!(centres.len(), radii.len(), "one range per centre");
        Disks { centres, radii }
    }

    /// The radii, for the functions over disks.
    pub fn radii(&self) -> Radii<'_> {
        Radii::Each(&self.radii)
    }

    /// How many disks.
    pub fn len(&self) -> usize {
        self.centres.len()
    }

    /// True with no disk.
    pub fn is_empty(&self) -> bool {
        self.centres.is_empty()
    }
}
