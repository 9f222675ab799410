//! The one random draw every seeded stream of cofre is made of.

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::Rng;

/// A uniform draw in `[0, 1)` with 53 random bits: the top 53 bits of one
/// 64-bit draw. Nothing here depends on `rand`'s distribution code, whose
/// output may change between versions.
///
/// (The unit test `example_unit` shows it at work.)
pub fn unit(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

#[cfg(test)]
mod examples {
    #[allow(unused_imports)]
    use super::*;

    #[test]
    fn example_unit() {
        use rand_chacha::{ChaCha8Rng, rand_core::SeedableRng};
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let u = crate::geometry::random::unit(&mut rng);
        assert!((0.0..1.0).contains(&u));
    }
}
