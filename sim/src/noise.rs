//! The simulator's seeded random numbers.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A seeded generator of the noise and faults the sensors have. ChaCha8 is
/// portable and its stream is fixed by the seed, so one seed gives one run,
/// bit for bit, on any machine.
#[derive(Clone, Debug)]
pub struct Noise {
    rng: ChaCha8Rng,
}

impl Noise {
    /// A generator for `seed`; `stream` separates independent uses of one
    /// seed (the scene scatter, the skin, the F/T) so that adding a draw in
    /// one never shifts the others.
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        Self { rng }
    }

    /// Uniform in `[0, 1)`.
    pub fn uniform(&mut self) -> f64 {
        self.rng.random::<f64>()
    }

    /// Uniform in `[low, high)`.
    pub fn uniform_in(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.uniform()
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        p > 0.0 && self.uniform() < p
    }

    /// Normal with mean 0 and standard deviation `sigma` (Box-Muller; both
    /// uniforms drawn every call so the stream does not depend on caching).
    pub fn gaussian(&mut self, sigma: f64) -> f64 {
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        sigma * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_seed_one_stream_and_the_right_spread() {
        let mut a = Noise::new(7, 1);
        let mut b = Noise::new(7, 1);
        let mut c = Noise::new(7, 2);
        let xa: Vec<u64> = (0..5).map(|_| a.gaussian(1.0).to_bits()).collect();
        let xb: Vec<u64> = (0..5).map(|_| b.gaussian(1.0).to_bits()).collect();
        let xc: Vec<u64> = (0..5).map(|_| c.gaussian(1.0).to_bits()).collect();
        assert_eq!(xa, xb);
        assert_ne!(xa, xc);
        let n = 20000;
        let xs: Vec<f64> = (0..n).map(|_| a.gaussian(0.5)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.02, "{mean}");
        assert!((var.sqrt() - 0.5).abs() < 0.02, "{}", var.sqrt());
    }
}
