//! The leaf screen: which positions of a bucket may beat a walk's limit,
//! decided without square roots (portable, and four at a time with AVX).

use super::*;

/// A mask of the positions `j` of a bucket (coordinates `xs[j]`, `ys[j]`,
/// non-negative price `prices[j]`) whose value for a UAV at `u`, computed
/// as `cost(u, p) + price`, may be below `limit`: bit `j` is set for every
/// such position, and for few others. No square root is taken.
///
/// Bit `j` is clear only where `d² > r²`, with `d²` the squared distance
/// and `r = max(limit′ − price, 0)`, `limit′ = limit + 10⁻¹²·|limit| +
/// 10⁻¹⁵⁰`. A value below `limit` has `price < limit` (roots are never
/// negative, and rounding a sum is monotone), so `0 ≤ price < limit`, and
/// its root `d` is below `limit − price` up to a few units in the last
/// place of `limit`; `limit′` exceeds `limit` by some 10⁴ of those, which
/// covers the rounding of `d²`, of `r` and of `r²` too (relative to `r`,
/// itself at least `10⁻¹²·limit`), and the `10⁻¹⁵⁰` keeps `r²` clear of
/// underflow. An infinite `limit` sets every bit. (All this for finite
/// coordinates and prices, as the auction's are.)
///
/// On x86-64 processors with AVX, four positions are screened at a time,
/// with the same operations in the same order, hence the same mask (a test
/// checks it).
///
/// # Panics
/// In debug builds, with more than 64 positions.
#[inline]
pub(super) fn may_beat(u: Point, xs: &[f64], ys: &[f64], prices: &[f64], limit: f64) -> u64 {
    debug_assert!(xs.len() <= 64 && ys.len() == xs.len() && prices.len() == xs.len());
    let reach = limit + (1e-12 * limit.abs() + 1e-150);
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the processor has AVX, checked just above; nothing else
        // is asked of the caller.
        return unsafe { may_beat_avx(u, xs, ys, prices, reach) };
    }
    may_beat_portable(u, xs, ys, prices, reach)
}

/// Position `j`'s test in [`may_beat`], for `reach` = `limit′`.
#[inline]
pub(super) fn may_beat_one(u: Point, x: f64, y: f64, price: f64, reach: f64) -> bool {
    let d2 = Point::new(x, y).distance_squared(u);
    let r = (reach - price).max(0.0);
    d2 <= r * r
}

/// [`may_beat`] in portable code, for `reach` = `limit′`.
pub(super) fn may_beat_portable(
    u: Point,
    xs: &[f64],
    ys: &[f64],
    prices: &[f64],
    reach: f64,
) -> u64 {
    // One byte per position (a loop the compiler vectorises), then the
    // bytes' low bits gathered eight at a time by a multiplication: byte
    // `i` of a chunk lands on bit 56 + i, and no two partial products
    // below meet (so none carries into the top byte).
    let mut keep = [0u8; 64];
    for (((k, &x), &y), &price) in keep.iter_mut().zip(xs).zip(ys).zip(prices) {
        *k = u8::from(may_beat_one(u, x, y, price, reach));
    }
    let mut may = 0u64;
    for (c, chunk) in keep.chunks_exact(8).enumerate() {
        let bytes = u64::from_le_bytes(chunk.try_into().expect("eight bytes"));
        may |= (bytes.wrapping_mul(0x0102_0408_1020_4080) >> 56) << (8 * c);
    }
    may
}

/// [`may_beat`] four positions at a time with AVX, for `reach` = `limit′`:
/// per lane the operations of [`may_beat_one`], in its order.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
pub(super) fn may_beat_avx(u: Point, xs: &[f64], ys: &[f64], prices: &[f64], reach: f64) -> u64 {
    use std::arch::x86_64::*;
    let (ux, uy) = (_mm256_set1_pd(u.x), _mm256_set1_pd(u.y));
    let (vr, zero) = (_mm256_set1_pd(reach), _mm256_setzero_pd());
    let mut may = 0u64;
    let quads = xs
        .chunks_exact(4)
        .zip(ys.chunks_exact(4))
        .zip(prices.chunks_exact(4));
    for (c, ((x, y), p)) in quads.enumerate() {
        let x = _mm256_set_pd(x[3], x[2], x[1], x[0]);
        let y = _mm256_set_pd(y[3], y[2], y[1], y[0]);
        let p = _mm256_set_pd(p[3], p[2], p[1], p[0]);
        let (dx, dy) = (_mm256_sub_pd(x, ux), _mm256_sub_pd(y, uy));
        let d2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
        let r = _mm256_max_pd(_mm256_sub_pd(vr, p), zero);
        let kept = _mm256_cmp_pd::<_CMP_LE_OQ>(d2, _mm256_mul_pd(r, r));
        may |= u64::from(_mm256_movemask_pd(kept) as u32) << (4 * c);
    }
    for j in xs.len() / 4 * 4..xs.len() {
        may |= u64::from(may_beat_one(u, xs[j], ys[j], prices[j], reach)) << j;
    }
    may
}
