//! A small deterministic random number generator (SplitMix64, Steele, Lea & Flood 2014, as in
//! Java's `SplittableRandom`): the same seed gives the same slip and noise on every platform and
//! every version of ballpass, which a dependency's generator would not promise.

use std::f64::consts::TAU;

/// SplitMix64.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// From a seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) (53 bits).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [−1, 1).
    pub fn symmetric(&mut self) -> f64 {
        2.0 * self.uniform() - 1.0
    }

    /// Standard normal (Box–Muller).
    pub fn gauss(&mut self) -> f64 {
        let u = 1.0 - self.uniform(); // (0, 1]
        let v = self.uniform();
        (-2.0 * u.ln()).sqrt() * (TAU * v).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first output for seed 1234567 of the reference implementation (Vigna's
    /// splitmix64.c): 6457827717110365317.
    #[test]
    fn matches_the_reference_sequence() {
        let mut r = SplitMix64::new(1234567);
        assert_eq!(r.next_u64(), 6457827717110365317);
    }

    /// Mean 0 and variance 1 within 4 standard errors of 100 000 draws (σ/√n = 0.0032 for the
    /// mean, √(2/n) = 0.0045 for the variance).
    #[test]
    fn gauss_has_unit_variance() {
        let mut r = SplitMix64::new(9);
        let n = 100_000;
        let x: Vec<f64> = (0..n).map(|_| r.gauss()).collect();
        let mean = x.iter().sum::<f64>() / n as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.013, "{mean}");
        assert!((var - 1.0).abs() < 0.018, "{var}");
    }
}
