//! Seeded Gaussian noise for the sensors.

use rand::{RngExt, SeedableRng};

/// A seeded source of Gaussian samples (Box–Muller on a xoshiro256++ stream).
pub struct Noise {
    rng: rand::rngs::Xoshiro256PlusPlus,
}

impl Noise {
    /// A source seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        // The stream is kept apart from the initial-pose perturbation's, which uses `seed` itself.
        Self { rng: rand::rngs::Xoshiro256PlusPlus::seed_from_u64(seed ^ 0x5e45_0e5e_4515_0001) }
    }

    /// A sample of N(0, σ²); exactly 0, drawing nothing, when σ = 0 (the default).
    pub fn gaussian(&mut self, sigma: f64) -> f64 {
        if sigma == 0.0 {
            return 0.0;
        }
        let u1: f64 = 1.0 - self.rng.random::<f64>(); // (0, 1]: ln is finite
        let u2: f64 = self.rng.random();
        sigma * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_has_the_set_spread_and_zero_is_exact() {
        let mut n = Noise::new(7);
        assert_eq!(n.gaussian(0.0), 0.0);
        let xs: Vec<f64> = (0..20000).map(|_| n.gaussian(0.5)).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let sd = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64).sqrt();
        assert!(mean.abs() < 0.02 && (sd - 0.5).abs() < 0.02, "mean {mean} sd {sd}");
    }
}
