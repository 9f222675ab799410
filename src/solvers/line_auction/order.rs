//! The market's order of UAVs: a Z-curve over their starts.

use super::*;

/// The place of `p` along a Z-curve over the box from `lo` to `hi`, on a
/// grid of 2¹⁶ by 2¹⁶ cells (points outside count as on its border).
pub(super) fn z_order(p: Point, lo: (f64, f64), hi: (f64, f64)) -> u64 {
    let cell = |v: f64, a: f64, b: f64| {
        let t = if b > a { (v - a) / (b - a) } else { 0.0 };
        (t.clamp(0.0, 1.0) * 65535.0) as u32
    };
    let (x, y) = (cell(p.x, lo.0, hi.0), cell(p.y, lo.1, hi.1));
    (0..16).fold(0u64, |z, bit| {
        z | (u64::from((x >> bit) & 1) << (2 * bit)) | (u64::from((y >> bit) & 1) << (2 * bit + 1))
    })
}

/// The least and greatest `(x, y)` of `points` (infinite, and the wrong
/// way round, for none).
pub(super) fn bounds<'a>(points: impl IntoIterator<Item = &'a Point>) -> ((f64, f64), (f64, f64)) {
    let (mut lo, mut hi) = (
        (f64::INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for p in points {
        lo = (lo.0.min(p.x), lo.1.min(p.y));
        hi = (hi.0.max(p.x), hi.1.max(p.y));
    }
    (lo, hi)
}

/// The UAVs in Z-order of their starts (ties by index): the market's order
/// of UAVs, so that UAVs near each other, which outbid each other, sit near
/// each other in memory. Nothing in the auction depends on how it numbers
/// UAVs but where their data sits: each phase lets them bid first in the
/// instance's order, and the sample of [`SAMPLE`] is taken by the
/// instance's index.
pub(super) fn uav_order(starts: &[Point]) -> Vec<u32> {
    let (lo, hi) = bounds(starts);
    let count = u32::try_from(starts.len()).expect("fewer than 2³² UAVs");
    let mut order: Vec<u32> = (0..count).collect();
    order.sort_by_key(|&i| (z_order(starts[i as usize], lo, hi), i));
    order
}
