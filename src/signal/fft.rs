//! FFT plumbing shared by the analysis: one planner per analysis run, sizes
//! rounded up to fast (5-smooth) lengths for zero-padded linear operations.

use std::sync::Arc;

use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};

/// Smallest 2^a·3^b·5^c ≥ `n`: rustfft's mixed-radix kernels are fastest
/// there, and zero-padding a linear convolution to such a length is free.
pub fn smooth_len(n: usize) -> usize {
    let mut best = n.next_power_of_two().max(1);
    let mut p5 = 1usize;
    while p5 < best {
        let mut p35 = p5;
        while p35 < best {
            let mut m = p35;
            while m < n {
                m *= 2;
            }
            best = best.min(m);
            p35 *= 3;
        }
        p5 *= 5;
    }
    best
}

/// Caches FFT plans so each length is planned once per run.
pub struct Planner {
    real: RealFftPlanner<f64>,
    complex: FftPlanner<f64>,
}

impl Default for Planner {
    fn default() -> Self {
        Self::new()
    }
}

impl Planner {
    /// A fresh planner.
    pub fn new() -> Self {
        Self {
            real: RealFftPlanner::new(),
            complex: FftPlanner::new(),
        }
    }

    /// Real-to-complex forward transform of length `n`.
    pub fn forward_real(&mut self, n: usize) -> Arc<dyn RealToComplex<f64>> {
        self.real.plan_fft_forward(n)
    }

    /// Complex-to-real inverse transform of length `n` (unnormalised).
    pub fn inverse_real(&mut self, n: usize) -> Arc<dyn ComplexToReal<f64>> {
        self.real.plan_fft_inverse(n)
    }

    /// Complex forward transform of length `n`.
    pub fn forward(&mut self, n: usize) -> Arc<dyn Fft<f64>> {
        self.complex.plan_fft_forward(n)
    }

    /// Complex inverse transform of length `n` (unnormalised).
    pub fn inverse(&mut self, n: usize) -> Arc<dyn Fft<f64>> {
        self.complex.plan_fft_inverse(n)
    }

    /// Spectrum (`n/2 + 1` bins) of `x` zero-padded to `n`.
    pub fn real_spectrum(&mut self, x: &[f64], n: usize) -> Vec<Complex<f64>> {
        let fft = self.forward_real(n);
        let mut input = vec![0.0; n];
        input[..x.len().min(n)].copy_from_slice(&x[..x.len().min(n)]);
        let mut output = fft.make_output_vec();
        fft.process(&mut input, &mut output)
            .expect("buffer lengths come from the plan");
        output
    }

    /// Inverse of [`Planner::real_spectrum`], divided by `n`; the imaginary
    /// parts of the DC and Nyquist bins are ignored (they must be zero for a
    /// real signal and only carry rounding).
    pub fn real_signal(&mut self, spectrum: &mut [Complex<f64>], n: usize) -> Vec<f64> {
        let ifft = self.inverse_real(n);
        spectrum[0].im = 0.0;
        if n.is_multiple_of(2) {
            spectrum[n / 2].im = 0.0;
        }
        let mut output = ifft.make_output_vec();
        ifft.process(spectrum, &mut output)
            .expect("buffer lengths come from the plan");
        let scale = 1.0 / n as f64;
        output.iter_mut().for_each(|v| *v *= scale);
        output
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smooth_len_is_minimal_and_smooth() {
        for n in [1usize, 2, 7, 97, 1000, 122_571, 3_072_000, 3_072_171] {
            let m = smooth_len(n);
            assert!(m >= n);
            let mut r = m;
            for p in [2, 3, 5] {
                while r.is_multiple_of(p) {
                    r /= p;
                }
            }
            assert_eq!(r, 1, "{m} is not 5-smooth");
            // No smaller 5-smooth number lies in [n, m).
            for k in n..m {
                let mut r = k;
                for p in [2, 3, 5] {
                    while r % p == 0 && r > 0 {
                        r /= p;
                    }
                }
                assert_ne!(r, 1, "{k} is smaller and smooth");
            }
        }
    }

    #[test]
    fn real_round_trip() {
        let x: Vec<f64> = (0..37).map(|i| (i as f64 * 0.3).sin()).collect();
        let mut p = Planner::new();
        let mut s = p.real_spectrum(&x, 45);
        let y = p.real_signal(&mut s, 45);
        for (a, b) in x.iter().zip(&y) {
            assert!((a - b).abs() < 1e-12);
        }
        assert!(y[37..].iter().all(|v| v.abs() < 1e-12));
    }
}
