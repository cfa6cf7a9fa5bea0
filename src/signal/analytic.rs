//! Analytic signal by FFT and the squared envelope.
//!
//! The analytic signal keeps the positive-frequency half of the spectrum,
//! doubled; DC (and the Nyquist bin of an even length) kept once. This is
//! the discrete definition of Marple (1999), the one `scipy.signal.hilbert`
//! implements; checked against it in `tests/analysis/signal_golden.rs`.
//!
//! # References
//! - S. L. Marple, *Computing the discrete-time "analytic" signal via FFT*,
//!   IEEE Trans. Signal Process. 47 (1999) 2600–2603.

use rustfft::num_complex::Complex;

use super::fft::Planner;

/// Analytic signal x + j·H{x} of `x`, same length, by a length-N DFT.
pub fn analytic_signal(x: &[f64], planner: &mut Planner) -> Vec<Complex<f64>> {
    let n = x.len();
    if n == 0 {
        return Vec::new();
    }
    let half = planner.real_spectrum(x, n);
    let mut full = vec![Complex::new(0.0, 0.0); n];
    // Bins 1 ..= ceil(n/2) − 1 are doubled; DC and (even n) Nyquist kept.
    let positive_end = n.div_ceil(2);
    full[0] = half[0];
    for k in 1..positive_end {
        full[k] = half[k] * 2.0;
    }
    if n.is_multiple_of(2) {
        full[n / 2] = half[n / 2];
    }
    planner.inverse(n).process(&mut full);
    let scale = 1.0 / n as f64;
    full.iter_mut().for_each(|v| *v *= scale);
    full
}

/// Squared envelope |x + j·H{x}|² of `x`.
pub fn squared_envelope(x: &[f64], planner: &mut Planner) -> Vec<f64> {
    analytic_signal(x, planner)
        .into_iter()
        .map(|c| c.norm_sqr())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::AmTone;

    /// An AM tone with a whole number of cycles has an exactly known
    /// envelope; only rounding separates the FFT result from it.
    const ENVELOPE_TOL: f64 = 1e-10;

    #[test]
    fn am_tone_has_its_modulation_as_envelope() {
        // 512 and 8 cycles over the record: both on exact bins.
        let n = 4096;
        let tone = AmTone::new(512.0, 8.0, 0.6);
        let fs_hz = n as f64;
        let se = squared_envelope(&tone.samples(n, fs_hz), &mut Planner::new());
        for (i, &v) in se.iter().enumerate() {
            let env = tone.envelope(i as f64 / fs_hz);
            assert!((v - env * env).abs() < ENVELOPE_TOL, "sample {i}");
        }
    }

    #[test]
    fn real_part_is_the_signal_for_odd_and_even_lengths() {
        for n in [7usize, 8, 101] {
            let x: Vec<f64> = (0..n).map(|i| (i as f64).sqrt() - 2.0).collect();
            let a = analytic_signal(&x, &mut Planner::new());
            for (c, &v) in a.iter().zip(&x) {
                assert!((c.re - v).abs() < 1e-12);
            }
        }
    }
}
