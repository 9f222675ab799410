//! Exact arithmetic for the few predicates that must not round: every finite
//! `f64` is a dyadic rational `m · 2^e`, so sums and products of them are
//! computed exactly with big integers, and signs of expressions with up to
//! two square roots (`p + u√x + v√y`) are decided by repeated squaring.
//!
//! Used by [`crate::barrier::certificate`]: whether two sensing disks meet, whether a
//! disk reaches a side, and the order of disk-side contact points along a
//! side (each contact end is `a ± √(r² − h²)`).

use num_bigint::BigInt;
use num_traits::{Signed, Zero};
use std::cmp::Ordering;

/// An exact dyadic rational `m · 2^e`.
///
/// # Examples
/// ```
/// use cofre::geometry::exact::Exact;
/// let third = Exact::from_f64(0.1) + Exact::from_f64(0.2);
/// // 0.1 + 0.2 in exact arithmetic is not the double 0.3 …
/// assert_ne!(third.sign_of_difference(&Exact::from_f64(0.3)), std::cmp::Ordering::Equal);
/// // … but 0.5 + 0.25 is exactly 0.75.
/// let sum = Exact::from_f64(0.5) + Exact::from_f64(0.25);
/// assert_eq!(sum.sign_of_difference(&Exact::from_f64(0.75)), std::cmp::Ordering::Equal);
/// ```
#[derive(Clone, Debug)]
pub struct Exact {
    m: BigInt,
    e: i64,
}

impl Exact {
    /// Zero.
    pub fn zero() -> Exact {
        Exact {
            m: BigInt::zero(),
            e: 0,
        }
    }

    /// The exact value of a finite double.
    ///
    /// # Panics
    /// When `v` is NaN or infinite (callers validate their inputs).
    pub fn from_f64(v: f64) -> Exact {
        assert!(v.is_finite(), "exact arithmetic on a non-finite value");
        if v == 0.0 {
            return Exact::zero();
        }
        let bits = v.to_bits();
        let exponent = ((bits >> 52) & 0x7ff) as i64;
        let fraction = bits & ((1u64 << 52) - 1);
        let (mantissa, e) = if exponent == 0 {
            (fraction, -1074)
        } else {
            (fraction | (1u64 << 52), exponent - 1075)
        };
        let m = BigInt::from(mantissa);
        Exact {
            m: if bits >> 63 == 1 { -m } else { m },
            e,
        }
    }

    /// −1, 0 or 1.
    pub fn signum(&self) -> i8 {
        if self.m.is_zero() {
            0
        } else if self.m.is_negative() {
            -1
        } else {
            1
        }
    }

    /// True when zero.
    pub fn is_zero(&self) -> bool {
        self.m.is_zero()
    }

    /// The sign of `self − other`, as an ordering.
    pub fn sign_of_difference(&self, other: &Exact) -> Ordering {
        (self - other).signum().cmp(&0)
    }

    fn aligned(a: &Exact, b: &Exact) -> (BigInt, BigInt, i64) {
        let e = a.e.min(b.e);
        (
            &a.m << ((a.e - e) as usize),
            &b.m << ((b.e - e) as usize),
            e,
        )
    }
}

impl std::ops::Add for &Exact {
    type Output = Exact;
    fn add(self, other: &Exact) -> Exact {
        let (a, b, e) = Exact::aligned(self, other);
        Exact { m: a + b, e }
    }
}

impl std::ops::Add for Exact {
    type Output = Exact;
    fn add(self, other: Exact) -> Exact {
        &self + &other
    }
}

impl std::ops::Sub for &Exact {
    type Output = Exact;
    fn sub(self, other: &Exact) -> Exact {
        let (a, b, e) = Exact::aligned(self, other);
        Exact { m: a - b, e }
    }
}

impl std::ops::Sub for Exact {
    type Output = Exact;
    fn sub(self, other: Exact) -> Exact {
        &self - &other
    }
}

impl std::ops::Mul for &Exact {
    type Output = Exact;
    fn mul(self, other: &Exact) -> Exact {
        Exact {
            m: &self.m * &other.m,
            e: self.e + other.e,
        }
    }
}

impl std::ops::Mul for Exact {
    type Output = Exact;
    fn mul(self, other: Exact) -> Exact {
        &self * &other
    }
}

impl std::ops::Neg for Exact {
    type Output = Exact;
    fn neg(self) -> Exact {
        Exact {
            m: -self.m,
            e: self.e,
        }
    }
}

/// The sign of `p + u·√x` for `x ≥ 0` and `u ∈ {−1, 0, 1}`.
pub fn sign_with_root(p: &Exact, u: i8, x: &Exact) -> i8 {
    let su = if x.is_zero() { 0 } else { u.signum() };
    let sp = p.signum();
    if su == 0 {
        return sp;
    }
    if sp == 0 || sp == su {
        return su;
    }
    // Opposite signs: whichever has the larger square wins.
    match (p * p).sign_of_difference(x) {
        Ordering::Greater => sp,
        Ordering::Less => su,
        Ordering::Equal => 0,
    }
}

/// The sign of `p + u·√x + v·√y` for `x, y ≥ 0` and `u, v ∈ {−1, 0, 1}`.
///
/// # Examples
/// ```
/// use cofre::geometry::exact::{Exact, sign_with_roots};
/// let e = |v: f64| Exact::from_f64(v);
/// // 1 + √2 − √5 ≈ 0.178
/// assert_eq!(sign_with_roots(&e(1.0), 1, &e(2.0), -1, &e(5.0)), 1);
/// // √2 + √8 − √18 = 0 exactly
/// // 1 + √4 − √9 = 0 exactly
/// assert_eq!(sign_with_roots(&e(1.0), 1, &e(4.0), -1, &e(9.0)), 0);
/// // −3 + √2 + √2 ≈ −0.17
/// assert_eq!(sign_with_roots(&e(-3.0), 1, &e(2.0), 1, &e(2.0)), -1);
/// ```
pub fn sign_with_roots(p: &Exact, u: i8, x: &Exact, v: i8, y: &Exact) -> i8 {
    let u = if x.is_zero() { 0 } else { u.signum() };
    let v = if y.is_zero() { 0 } else { v.signum() };
    if u == 0 {
        return sign_with_root(p, v, y);
    }
    if v == 0 {
        return sign_with_root(p, u, x);
    }
    // Sign of the root part s = u√x + v√y.
    let s = if u == v {
        u
    } else {
        u * match x.sign_of_difference(y) {
            Ordering::Greater => 1,
            Ordering::Less => -1,
            Ordering::Equal => 0,
        }
    };
    let sp = p.signum();
    if s == 0 {
        return sp;
    }
    if sp == 0 || sp == s {
        return s;
    }
    // Opposite signs: compare p² with s² = x + y + 2uv√(xy).
    let q = &(&(p * p) - x) - y;
    let four_xy = &(&Exact::from_f64(4.0) * x) * y;
    match sign_with_root(&q, -u * v, &four_xy) {
        1 => sp,
        -1 => s,
        _ => 0,
    }
}

/// A number `p + s·√x` (`s ∈ {−1, 0, 1}`, `x ≥ 0`), compared exactly.
#[derive(Clone, Debug)]
pub struct RootNumber {
    /// The rational part.
    pub p: Exact,
    /// The sign of the root part.
    pub s: i8,
    /// The radicand.
    pub x: Exact,
}

impl RootNumber {
    /// A plain dyadic number.
    pub fn rational(p: Exact) -> RootNumber {
        RootNumber {
            p,
            s: 0,
            x: Exact::zero(),
        }
    }

    /// Exact comparison.
    pub fn cmp_exact(&self, other: &RootNumber) -> Ordering {
        let p = &self.p - &other.p;
        sign_with_roots(&p, self.s, &self.x, -other.s, &other.x).cmp(&0)
    }

    /// The nearest double (for reports and pictures; never for decisions).
    pub fn approx(&self) -> f64 {
        let p = to_f64(&self.p);
        p + f64::from(self.s) * to_f64(&self.x).max(0.0).sqrt()
    }
}

/// The nearest double to an exact value (for reports only).
pub fn to_f64(v: &Exact) -> f64 {
    // Keep the top 64 bits of the mantissa, then scale.
    let bits = v.m.bits() as i64;
    let shift = (bits - 64).max(0);
    let top: i128 = (&v.m >> (shift as usize))
        .try_into()
        .expect("64 significant bits fit an i128");
    // Scale in two steps so that neither factor overflows or underflows.
    let e = (v.e + shift).clamp(-2200, 2200) as i32;
    (top as f64) * 2f64.powi(e / 2) * 2f64.powi(e - e / 2)
}

/// The sign of `|a − b|² − d²` for points `a`, `b` and a distance `d`:
/// whether the two points are farther apart than `d` (1), exactly `d` apart
/// (0) or closer (−1). A floating-point filter answers when the margin is
/// clear; otherwise it is decided in exact arithmetic.
///
/// # Examples
/// ```
/// use cofre::geometry::exact::compare_distance;
/// assert_eq!(compare_distance([0.0, 0.0], [3.0, 4.0], 5.0), 0);
/// assert_eq!(compare_distance([0.1, 0.0], [0.0, 0.2], 0.3), -1);
/// ```
pub fn compare_distance(a: [f64; 2], b: [f64; 2], d: f64) -> i8 {
    compare_distance_sum(a, b, d, 0.0)
}

/// Compares the distance between `a` and `b` with `r1 + r2` (the sum taken
/// exactly): farther (1), equal (0) or closer (−1). Whether two disks of
/// radii `r1`, `r2` meet, decided as [`compare_distance`] decides it.
///
/// # Examples
/// ```
/// use cofre::geometry::exact::compare_distance_sum;
/// assert_eq!(compare_distance_sum([0.0, 0.0], [3.0, 4.0], 2.0, 3.0), 0);
/// // 0.1 + 0.2 is not 0.3 in floating point; the sum is taken exactly.
/// assert_eq!(compare_distance_sum([0.0, 0.0], [0.3, 0.0], 0.1, 0.2), -1);
/// ```
pub fn compare_distance_sum(a: [f64; 2], b: [f64; 2], r1: f64, r2: f64) -> i8 {
    let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
    let d = r1 + r2;
    let (sq, d2) = (dx * dx + dy * dy, d * d);
    let bound = 64.0 * f64::EPSILON * (sq + d2);
    if sq - d2 > bound {
        return 1;
    }
    if d2 - sq > bound {
        return -1;
    }
    let (ex, ey) = (
        Exact::from_f64(a[0]) - Exact::from_f64(b[0]),
        Exact::from_f64(a[1]) - Exact::from_f64(b[1]),
    );
    let ed = Exact::from_f64(r1) + Exact::from_f64(r2);
    let exact = &(&(&ex * &ex) + &(&ey * &ey)) - &(&ed * &ed);
    exact.signum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn e(v: f64) -> Exact {
        Exact::from_f64(v)
    }

    #[test]
    fn doubles_convert_exactly() {
        for v in [1.0, -2.5, 0.1, 1e-310, 1e300, -7.0e-5] {
            assert_eq!(to_f64(&e(v)), v, "{v}");
        }
    }

    #[test]
    fn sums_of_roots_against_floats_when_clear() {
        let mut state = 11;
        let mut draw = |lo: f64, hi: f64| lo + (hi - lo) * crate::test_rng::splitmix(&mut state);
        for _ in 0..2000 {
            let p = draw(-10.0, 10.0);
            let x = draw(0.0, 50.0);
            let y = draw(0.0, 50.0);
            let (u, v) = (if draw(0.0, 1.0) < 0.5 { 1 } else { -1 }, -1);
            let value = p + f64::from(u) * x.sqrt() + f64::from(v) * y.sqrt();
            if value.abs() > 1e-9 {
                assert_eq!(
                    sign_with_roots(&e(p), u, &e(x), v, &e(y)),
                    if value > 0.0 { 1 } else { -1 },
                    "{p} {u}√{x} {v}√{y}"
                );
            }
        }
    }

    #[test]
    fn exact_zeros_with_roots() {
        assert_eq!(sign_with_root(&e(3.0), -1, &e(9.0)), 0);
        assert_eq!(sign_with_roots(&e(0.0), 1, &e(8.0), -1, &e(8.0)), 0);
        assert_eq!(sign_with_roots(&e(1.0), 1, &e(4.0), -1, &e(9.0)), 0);
        assert_eq!(sign_with_roots(&e(0.0), 1, &e(2.0), -1, &e(2.0)), 0);
        // Nearly zero but not: 1 + √4 − √(9 + 2⁻⁴⁰).
        let x = 9.0 + 2f64.powi(-40);
        assert_eq!(sign_with_roots(&e(1.0), 1, &e(4.0), -1, &e(x)), -1);
    }

    #[test]
    fn distance_at_exact_tangency_and_just_off() {
        assert_eq!(compare_distance([0.0, 0.0], [3.0, 4.0], 5.0), 0);
        let off = 5.0f64.next_up();
        assert_eq!(compare_distance([0.0, 0.0], [3.0, 4.0], off), -1);
        assert_eq!(
            compare_distance([0.0, 0.0], [3.0, 4.0], 5.0f64.next_down()),
            1
        );
        // A case the float filter cannot settle: 0.1 + 0.2 vs 0.3.
        assert_eq!(compare_distance([0.1, 0.0], [-0.2, 0.0], 0.3), 1);
    }
}
