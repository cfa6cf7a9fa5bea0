//! Seeded Gaussian noise from a portable generator.
//!
//! ChaCha20 is specified bit for bit, and the normal deviates come from the
//! Box–Muller transform written out here (not a library's sampler, whose
//! algorithm may change between versions), so a seed gives the same noise on
//! every platform and every build.

use rand_chacha::ChaCha20Rng;
use rand_core::{RngCore, SeedableRng};

/// A stream of standard normal deviates.
pub struct GaussianNoise {
    rng: ChaCha20Rng,
    spare: Option<f64>,
}

impl GaussianNoise {
    /// A stream from `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            rng: ChaCha20Rng::seed_from_u64(seed),
            spare: None,
        }
    }

    /// Uniform in (0, 1]: 53 random mantissa bits, never zero so ln() is finite.
    fn uniform_open0(&mut self) -> f64 {
        ((self.rng.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Next N(0, 1) deviate.
    pub fn next_normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let u1 = self.uniform_open0();
        let u2 = self.uniform_open0();
        let radius = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        self.spare = Some(radius * s);
        radius * c
    }
}

impl GaussianNoise {
    /// An independent stream `stream` of the generator seeded with `seed`:
    /// ChaCha's 64-bit stream id, so channel `c` of a record draws the same
    /// noise whether or not the other channels are generated.
    pub fn with_stream(seed: u64, stream: u64) -> Self {
        let mut rng = ChaCha20Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        Self { rng, spare: None }
    }
}
