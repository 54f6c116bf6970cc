//! Seeded draws: every limb has its own generator, seeded from the population's seed and the
//! limb's index, so limb `i` is the same limb whichever shard or thread asks for it.
//!
//! * Uniform `[0, 1)`: the top 53 bits of a Xoshiro256++ word.
//! * Standard normal by Box–Muller, `z = √(−2 ln u₁) cos(2π u₂)` with `u₁ ∈ (0, 1]`.
//! * Truncated at `±c`: rejection, within [`TRUNCATION_BUDGET`] draws (the acceptance rate is
//!   `erf(c/√2)`, 0.988 at `c = 2.5`), then the last draw clamped to `±c`.

use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// Draws a truncated normal makes before it clamps its last one (the chance of reaching it is
/// `(1 − erf(c/√2))^64`, below 10⁻¹²² at `c = 2.5` and 10⁻⁴ even at `c = 0.2`).
pub const TRUNCATION_BUDGET: usize = 64;

/// The generator of one limb.
pub(crate) struct LimbRng(Xoshiro256PlusPlus);

impl LimbRng {
    /// The generator of limb `index` of a population seeded with `seed`.
    pub(crate) fn new(seed: u64, index: usize) -> LimbRng {
        // splitmix-style mixing of the index, then the generator's own seeding (a SplitMix64)
        let mixed = seed ^ (index as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        LimbRng(Xoshiro256PlusPlus::seed_from_u64(mixed))
    }

    /// Uniform in `[0, 1)`.
    pub(crate) fn uniform(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal.
    pub(crate) fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform(); // (0, 1]
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }

    /// Standard normal truncated to `[−c, c]` (`c > 0`).
    pub(crate) fn truncated_normal(&mut self, c: f64) -> f64 {
        let mut z = self.normal();
        for _ in 1..TRUNCATION_BUDGET {
            if z.abs() <= c {
                return z;
            }
            z = self.normal();
        }
        z.clamp(-c, c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_limb_draws_the_same_numbers_and_another_limb_others() {
        let a: Vec<f64> = (0..5).map(|_| LimbRng::new(7, 3).normal()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        assert_ne!(LimbRng::new(7, 3).normal(), LimbRng::new(7, 4).normal());
        assert_ne!(LimbRng::new(7, 3).normal(), LimbRng::new(8, 3).normal());
    }

    #[test]
    fn normal_draws_have_unit_moments_and_truncation_holds() {
        // 20 000 draws: the sample mean's SD is 0.007, the variance's 0.01
        let mut r = LimbRng::new(1, 0);
        let z: Vec<f64> = (0..20_000).map(|_| r.normal()).collect();
        let mean = z.iter().sum::<f64>() / z.len() as f64;
        let var = z.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / z.len() as f64;
        assert!(mean.abs() < 0.03, "mean {mean}");
        assert!((var - 1.0).abs() < 0.04, "variance {var}");
        let t: Vec<f64> = (0..20_000).map(|_| r.truncated_normal(2.5)).collect();
        assert!(t.iter().all(|x| x.abs() <= 2.5));
        // the variance of a normal truncated at ±2.5: 1 − 2·2.5·φ(2.5)/(2Φ(2.5) − 1) = 0.91126
        // (the mean square's SD over 20 000 draws is about 0.009; untruncated, 1, is 10 away)
        let a = 2.5_f64;
        let phi = (-0.5 * a * a).exp() / (2.0 * std::f64::consts::PI).sqrt();
        let mass = 0.987_580_669_348_448; // 2Φ(2.5) − 1 = erf(2.5/√2), from tables
        let want = 1.0 - 2.0 * a * phi / mass;
        let tv = t.iter().map(|x| x * x).sum::<f64>() / t.len() as f64;
        assert!(
            (tv - want).abs() < 0.03,
            "truncated variance {tv} vs {want}"
        );
    }
}
