//! Choice of the resonance band whose envelope carries the fault impacts.
//!
//! Each impact rings the structure's resonances for a fraction of a
//! millisecond, so the band where the signal is most impulsive — highest
//! spectral kurtosis — is where the envelope shows the fault's order lines
//! above the noise. Spectral kurtosis per frequency is estimated from a
//! short-time Fourier transform as SK(f) = ⟨|X|⁴⟩ / ⟨|X|²⟩² − 2 (zero for
//! stationary Gaussian noise, −1 for a pure tone, large for impacts).
//!
//! # References
//! - J. Antoni, *The spectral kurtosis: a useful tool for characterising
//!   non-stationary signals*, MSSP 20 (2006) 282–307 (the STFT estimator).
//! - J. Antoni, R. B. Randall, *The spectral kurtosis: application to the
//!   vibratory surveillance and diagnostics of rotating machines*, MSSP 20
//!   (2006) 308–331 (band selection for envelope analysis).

use realfft::RealFftPlanner;

/// STFT window for the kurtosis estimate, s: a few impulse-response lengths
/// (a 15 kHz resonance with 5 % damping decays in ~0.2 ms) yet shorter than
/// the gap between impacts (≥ 1 ms below ~6000 rpm for BPFI ≈ 10).
const SK_WINDOW_S: f64 = 2.5e-3;
/// Fewest samples per SK window: below this the frequency grid is too coarse
/// to place a band.
const SK_MIN_WINDOW: usize = 64;
/// At most this many STFT frames enter the estimate (spread over the whole
/// record): enough for an SK standard error of ~√(24/n) ≈ 0.035.
const SK_MAX_FRAMES: usize = 20_000;

/// A frequency band, Hz, with its mean spectral kurtosis.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Band {
    /// Lower edge, Hz.
    pub lo_hz: f64,
    /// Upper edge, Hz.
    pub hi_hz: f64,
    /// Mean spectral kurtosis inside the band (0 for Gaussian noise).
    pub kurtosis: f64,
}

/// The band of width `width_hz`, lying above `floor_hz`, with the highest
/// mean spectral kurtosis.
pub(crate) fn kurtosis_band(x: &[f64], fs_hz: f64, width_hz: f64, floor_hz: f64) -> Band {
    let nyquist = 0.5 * fs_hz;
    let width_hz = width_hz.min(nyquist - floor_hz).max(0.0);
    let n_win = (SK_WINDOW_S * fs_hz).round().max(SK_MIN_WINDOW as f64) as usize;
    let n_win = n_win.next_power_of_two();
    let sk = spectral_kurtosis(x, n_win);
    let df = fs_hz / n_win as f64;
    let bins = sk.len();
    let span = ((width_hz / df).round() as usize).clamp(1, bins);
    let first = ((floor_hz / df).ceil() as usize).min(bins - span);
    // Sliding mean of SK over `span` bins; the band starts at the best one.
    let mut sum: f64 = sk[first..first + span].iter().sum();
    let mut best = (sum, first);
    for start in first + 1..=bins - span {
        sum += sk[start + span - 1] - sk[start - 1];
        if sum > best.0 {
            best = (sum, start);
        }
    }
    let lo_hz = best.1 as f64 * df;
    Band {
        lo_hz,
        hi_hz: (lo_hz + width_hz).min(nyquist),
        kurtosis: best.0 / span as f64,
    }
}

/// SK at bins 0..=n_win/2 from Hann-windowed frames with 50 % overlap.
fn spectral_kurtosis(x: &[f64], n_win: usize) -> Vec<f64> {
    let hop = n_win / 2;
    let bins = n_win / 2 + 1;
    let mut s2 = vec![0.0; bins];
    let mut s4 = vec![0.0; bins];
    if x.len() < n_win {
        return vec![0.0; bins];
    }
    let available = (x.len() - n_win) / hop + 1;
    let frames = available.min(SK_MAX_FRAMES);
    let window: Vec<f64> = (0..n_win)
        .map(|i| 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / n_win as f64).cos())
        .collect();
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n_win);
    let mut buf = fft.make_input_vec();
    let mut out = fft.make_output_vec();
    let mut scratch = fft.make_scratch_vec();
    for f in 0..frames {
        // Frames spread evenly when the record has more than we use.
        let start = (f * available / frames) * hop;
        for ((b, &v), &w) in buf.iter_mut().zip(&x[start..start + n_win]).zip(&window) {
            *b = v * w;
        }
        fft.process_with_scratch(&mut buf, &mut out, &mut scratch)
            .expect("buffer lengths come from the plan");
        for ((c, a2), a4) in out.iter().zip(&mut s2).zip(&mut s4) {
            let p = c.norm_sqr();
            *a2 += p;
            *a4 += p * p;
        }
    }
    let n = frames as f64;
    s2.iter()
        .zip(&s4)
        .enumerate()
        .map(|(k, (&a2, &a4))| {
            // DC and Nyquist bins of a real signal are real-valued, so their
            // kurtosis is that of a χ² with one degree of freedom (SK = 1
            // for pure noise): they would win every band search.
            if k == 0 || k == bins - 1 {
                0.0
            } else if a2 > 0.0 {
                (a4 / n) / (a2 / n).powi(2) - 2.0
            } else {
                0.0
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::rand_core::{RngCore, SeedableRng};

    /// Standard normal deviate by Box–Muller from a seeded ChaCha stream.
    fn gauss(rng: &mut rand_chacha::ChaCha8Rng) -> f64 {
        let u1 = (rng.next_u64() as f64 + 1.0) / (u64::MAX as f64 + 2.0);
        let u2 = rng.next_u64() as f64 / u64::MAX as f64;
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    #[test]
    fn finds_the_band_of_ringing_impacts_in_noise() {
        let fs = 20_000.0;
        let n = 100_000;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut x: Vec<f64> = (0..n).map(|_| gauss(&mut rng)).collect();
        // Impacts every 10 ms ringing at 6 kHz, decay time 0.2 ms.
        let f_res = 6000.0;
        for k in 0..(n / 200) {
            let start = k * 200 + 37;
            for i in 0..60 {
                if start + i < n {
                    let t = i as f64 / fs;
                    x[start + i] +=
                        10.0 * (-t / 2e-4).exp() * (std::f64::consts::TAU * f_res * t).sin();
                }
            }
        }
        let band = kurtosis_band(&x, fs, 2000.0, 500.0);
        assert!(
            band.lo_hz < f_res && band.hi_hz > f_res,
            "band {:.0}–{:.0} Hz misses the {f_res} Hz resonance",
            band.lo_hz,
            band.hi_hz
        );
        assert!(
            band.kurtosis > 1.0,
            "impacts are impulsive: kurtosis {}",
            band.kurtosis
        );
    }
}
