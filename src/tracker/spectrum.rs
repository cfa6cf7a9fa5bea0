//! Whole-record spectra and frequency-domain band extraction.
//!
//! The tracker needs three narrow views of a long record: the squared
//! envelope of one resonance band, and the low-frequency raw signal where the
//! shaft harmonics live, each at a rate just high enough for the orders it
//! must show. One real FFT of the whole record gives all of them: a band's
//! bins, shifted to baseband and inverse-transformed at a shorter length, are
//! that band's analytic signal already decimated (an ideal band-pass with a
//! raised-cosine edge). For a 60 s record at 51.2 kHz this costs one
//! 3-million-point FFT instead of long FIR filters.

use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::RealFftPlanner;
use rustfft::FftPlanner;

/// Smallest n' ≥ n whose only prime factors are 2, 3 and 5: the FFT sizes
/// rustfft handles with its fastest (mixed-radix) kernels.
pub(crate) fn fast_len(n: usize) -> usize {
    let mut m = n.max(1);
    loop {
        let mut k = m;
        for p in [2, 3, 5] {
            while k.is_multiple_of(p) {
                k /= p;
            }
        }
        if k == 1 {
            return m;
        }
        m += 1;
    }
}

/// The one-sided spectrum of a real record, zero-padded to a fast length.
pub(crate) struct Spectrum {
    bins: Vec<Complex<f64>>,
    n_fft: usize,
    fs_hz: f64,
}

impl Spectrum {
    /// Spectrum of `x` (mean removed) sampled at `fs_hz`.
    pub(crate) fn of(x: &[f64], fs_hz: f64, planner: &mut RealFftPlanner<f64>) -> Self {
        let n_fft = fast_len(x.len());
        let mean = x.iter().sum::<f64>() / x.len().max(1) as f64;
        let mut buf: Vec<f64> = Vec::with_capacity(n_fft);
        buf.extend(x.iter().map(|v| v - mean));
        buf.resize(n_fft, 0.0);
        let fft = planner.plan_fft_forward(n_fft);
        let mut bins = fft.make_output_vec();
        fft.process(&mut buf, &mut bins)
            .expect("buffer lengths come from the plan");
        Self { bins, n_fft, fs_hz }
    }

    /// Bin spacing, Hz.
    pub(crate) fn df_hz(&self) -> f64 {
        self.fs_hz / self.n_fft as f64
    }

    /// The real signal low-passed at `cut_hz` (raised-cosine edge
    /// `taper_hz` wide above it), resampled at a rate of at least
    /// `min_rate_hz`. Returns the samples and their exact rate, Hz; sample m
    /// is at time m / rate, like the input's.
    pub(crate) fn lowpass(
        &self,
        cut_hz: f64,
        taper_hz: f64,
        min_rate_hz: f64,
        planner: &mut RealFftPlanner<f64>,
    ) -> (Vec<f64>, f64) {
        let df = self.df_hz();
        let m = fast_len(((min_rate_hz / df).ceil() as usize).max(4));
        let m = m + m % 2;
        let half = m / 2;
        let mut spec = vec![Complex::new(0.0, 0.0); half + 1];
        let scale = 1.0 / self.n_fft as f64;
        for (k, slot) in spec.iter_mut().enumerate().take(half).skip(1) {
            if k >= self.bins.len() {
                break;
            }
            let w = edge_weight(k as f64 * df, cut_hz, taper_hz);
            if w == 0.0 {
                break;
            }
            *slot = self.bins[k] * (w * scale);
        }
        let ifft = planner.plan_fft_inverse(m);
        let mut out = ifft.make_output_vec();
        ifft.process(&mut spec, &mut out)
            .expect("buffer lengths come from the plan");
        (out, m as f64 * df)
    }

    /// Analytic signal of the band `[lo_hz, hi_hz]` (raised-cosine edges
    /// `taper_hz` wide inside it), shifted to baseband and resampled at a
    /// rate of at least `min_rate_hz`; its modulus is the band's envelope in
    /// the input's units.
    pub(crate) fn analytic_band(
        &self,
        lo_hz: f64,
        hi_hz: f64,
        taper_hz: f64,
        min_rate_hz: f64,
        planner: &mut FftPlanner<f64>,
    ) -> Baseband {
        let df = self.df_hz();
        let m = fast_len(((min_rate_hz / df).ceil() as usize).max(4));
        let centre_hz = 0.5 * (lo_hz + hi_hz);
        let half_width = 0.5 * (hi_hz - lo_hz);
        let k_c = (centre_hz / df).round() as i64;
        let k_lo = ((lo_hz / df).floor() as i64).max(1);
        let k_hi = ((hi_hz / df).ceil() as i64).min(self.bins.len() as i64 - 1);
        let mut spec = vec![Complex::new(0.0, 0.0); m];
        // One-sided band, doubled: the analytic signal's spectrum.
        let scale = 2.0 / self.n_fft as f64;
        let mut gain_sq = 0.0;
        for k in k_lo..=k_hi {
            let offset_hz = (k as f64 * df - centre_hz).abs();
            let w = edge_weight(offset_hz, half_width - taper_hz, taper_hz);
            if w == 0.0 {
                continue;
            }
            gain_sq += w * w;
            let slot = (k - k_c).rem_euclid(m as i64) as usize;
            spec[slot] = self.bins[k as usize] * (w * scale);
        }
        let ifft: Arc<dyn rustfft::Fft<f64>> = planner.plan_fft_inverse(m);
        ifft.process(&mut spec);
        Baseband {
            samples: spec,
            rate_hz: m as f64 * df,
            shift_hz: k_c as f64 * df,
            noise_gain: gain_sq * scale * scale,
        }
    }

    /// Mean power per bin (|X|², unnormalised) of the noise around
    /// `centre_hz`: the median over `gap_hz ≤ |f − centre| ≤ reach_hz`,
    /// divided by ln 2 (the median of an exponential variable), so lines
    /// and sidebands in the reach do not bias it.
    pub(crate) fn noise_power_near(&self, centre_hz: f64, gap_hz: f64, reach_hz: f64) -> f64 {
        let df = self.df_hz();
        let lo = (((centre_hz - reach_hz) / df).floor().max(1.0)) as usize;
        let hi = (((centre_hz + reach_hz) / df).ceil() as usize).min(self.bins.len() - 1);
        let mut p: Vec<f64> = (lo..=hi)
            .filter(|&k| (k as f64 * df - centre_hz).abs() >= gap_hz)
            .map(|k| self.bins[k].norm_sqr())
            .collect();
        if p.is_empty() {
            return 0.0;
        }
        let mid = p.len() / 2;
        let (_, median, _) = p.select_nth_unstable_by(mid, f64::total_cmp);
        *median / std::f64::consts::LN_2
    }
}

/// A band's analytic signal at baseband.
pub(crate) struct Baseband {
    /// Complex samples; sample m is at time m / `rate_hz`.
    pub samples: Vec<Complex<f64>>,
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// Frequency shifted to zero, Hz: the signal's phase plus
    /// 2π·shift·t is the band's phase.
    pub shift_hz: f64,
    /// Noise variance of a sample per unit of bin power |X|²: Σ (gain·scale)².
    pub noise_gain: f64,
}

/// Gain of a low-pass at `f` with flat passband to `cut`, raised-cosine
/// roll-off over `taper` above it.
#[inline]
fn edge_weight(f: f64, cut: f64, taper: f64) -> f64 {
    if f <= cut {
        1.0
    } else if taper > 0.0 && f < cut + taper {
        0.5 * (1.0 + (std::f64::consts::PI * (f - cut) / taper).cos())
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::AmTone;

    /// Round-off of FFT-based resampling of a band-limited tone, relative.
    const RESAMPLE_TOL: f64 = 1e-9;

    #[test]
    fn fast_len_has_only_small_factors() {
        assert_eq!(fast_len(7), 8);
        assert_eq!(fast_len(3_072_000), 3_072_000);
        assert_eq!(fast_len(1001), 1024);
    }

    #[test]
    fn lowpass_resamples_a_tone_exactly() {
        // A tone on an exact bin survives decimation unchanged.
        let fs = 8000.0;
        let n = 8000;
        let f0 = 50.0;
        let x: Vec<f64> = (0..n)
            .map(|i| (std::f64::consts::TAU * f0 * i as f64 / fs).cos())
            .collect();
        let mut planner = RealFftPlanner::new();
        let s = Spectrum::of(&x, fs, &mut planner);
        let (y, rate) = s.lowpass(200.0, 50.0, 500.0, &mut planner);
        assert!(rate >= 500.0);
        for (m, v) in y.iter().enumerate() {
            let want = (std::f64::consts::TAU * f0 * m as f64 / rate).cos();
            assert!((v - want).abs() < RESAMPLE_TOL, "m {m}: {v} vs {want}");
        }
    }

    #[test]
    fn analytic_band_gives_the_envelope_of_an_am_tone() {
        let fs = 8000.0;
        let tone = AmTone::new(1000.0, 20.0, 0.5);
        let x = tone.samples(8000, fs);
        let mut rp = RealFftPlanner::new();
        let mut cp = FftPlanner::new();
        let s = Spectrum::of(&x, fs, &mut rp);
        let band = s.analytic_band(800.0, 1200.0, 50.0, 400.0, &mut cp);
        for (m, v) in band.samples.iter().enumerate() {
            let want = tone.envelope(m as f64 / band.rate_hz);
            assert!((v.norm() - want).abs() < RESAMPLE_TOL, "m {m}");
        }
    }
}
