//! Linear-phase FIR band-pass filter designed by the window method and
//! applied without delay.
//!
//! The design is the textbook windowed ideal band-pass (difference of two
//! sinc low-passes) times a Hamming window, scaled to unit gain at the
//! centre of the pass band: the same definition as SciPy's
//! `firwin(numtaps, [lo, hi], pass_zero=False, fs=fs)`. Applying an
//! odd-length symmetric filter and dropping its (L − 1)/2-sample delay is
//! SciPy's `convolve(x, h, mode="same")`; both are checked against SciPy
//! in `tests/analysis/signal_golden.rs`.
//!
//! # References
//! - A. V. Oppenheim, R. W. Schafer, *Discrete-Time Signal Processing*,
//!   3rd ed., Sec. 7.5 (window method, Hamming window).

use rustfft::num_complex::Complex;

use super::fft::Planner;
use super::overlap_save::{overlap_save, overlap_save_in_place};
use super::AnalysisError;

/// Taps per (sampling rate / band width): a Hamming window's transition band
/// is ≈ 3.3·fs/L wide, so 10·fs/B makes each transition a third of the band
/// width, leaving its middle third flat. The FFT convolution costs the same
/// whatever the length.
pub const TAPS_PER_RELATIVE_BANDWIDTH: f64 = 10.0;

/// Fewest taps we design: below this a band-pass has no stop band at all.
pub const MIN_TAPS: usize = 31;

/// A designed band-pass filter.
#[derive(Debug, Clone, PartialEq)]
pub struct BandPass {
    /// Lower edge (−6 dB), Hz.
    pub lo_hz: f64,
    /// Upper edge (−6 dB), Hz.
    pub hi_hz: f64,
    /// Symmetric taps, odd length.
    pub taps: Vec<f64>,
}

fn sinc(x: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else {
        let px = std::f64::consts::PI * x;
        px.sin() / px
    }
}

/// Whether [`windowed`] also designs the Hilbert quadrature.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Quadrature {
    Skip,
    Design,
}

/// The unscaled window-method taps of the band (L, R) over Nyquist:
/// w[m]·(sin πRm − sin πLm)/(πm), and, if asked, their Hilbert transform
/// w[m]·(cos πLm − cos πRm)/(πm) (0 at m = 0; Oppenheim & Schafer
/// Sec. 12.4), with the same Hamming window w.
fn windowed(left: f64, right: f64, taps: usize, q: Quadrature) -> (Vec<f64>, Vec<f64>) {
    let centre = 0.5 * (taps as f64 - 1.0);
    let mut quadrature = Vec::new();
    let h = (0..taps)
        .map(|n| {
            let m = n as f64 - centre;
            let hamming =
                0.54 - 0.46 * (std::f64::consts::TAU * n as f64 / (taps as f64 - 1.0)).cos();
            if q == Quadrature::Design {
                let pm = std::f64::consts::PI * m;
                let ideal_q = if m == 0.0 {
                    0.0
                } else {
                    ((left * pm).cos() - (right * pm).cos()) / pm
                };
                quadrature.push(ideal_q * hamming);
            }
            (right * sinc(right * m) - left * sinc(left * m)) * hamming
        })
        .collect();
    (h, quadrature)
}

/// Gain of the in-phase taps at the pass band's centre frequency.
fn centre_gain(h: &[f64], left: f64, right: f64) -> f64 {
    let centre = 0.5 * (h.len() as f64 - 1.0);
    let f_mid = 0.5 * (left + right);
    h.iter()
        .enumerate()
        .map(|(n, &v)| v * (std::f64::consts::PI * (n as f64 - centre) * f_mid).cos())
        .sum()
}

impl BandPass {
    /// Designs the filter with an explicit odd number of taps.
    pub fn with_taps(
        lo_hz: f64,
        hi_hz: f64,
        fs_hz: f64,
        taps: usize,
    ) -> Result<Self, AnalysisError> {
        let nyquist_hz = 0.5 * fs_hz;
        if !(lo_hz.is_finite() && hi_hz.is_finite() && 0.0 < lo_hz && lo_hz < hi_hz) {
            return Err(AnalysisError::Band {
                lo_hz,
                hi_hz,
                rule: "needs 0 < LO < HI".into(),
            });
        }
        if hi_hz >= nyquist_hz {
            return Err(AnalysisError::Band {
                lo_hz,
                hi_hz,
                rule: format!("HI must be below the Nyquist frequency {nyquist_hz} Hz"),
            });
        }
        if taps.is_multiple_of(2) || taps < 3 {
            return Err(AnalysisError::Band {
                lo_hz,
                hi_hz,
                rule: format!("a band-pass needs an odd number of taps ≥ 3, not {taps}"),
            });
        }
        let (left, right) = (lo_hz / nyquist_hz, hi_hz / nyquist_hz);
        let (mut h, _) = windowed(left, right, taps, Quadrature::Skip);
        let gain = centre_gain(&h, left, right);
        h.iter_mut().for_each(|v| *v /= gain);
        Ok(Self {
            lo_hz,
            hi_hz,
            taps: h,
        })
    }

    /// Designs the filter with [`TAPS_PER_RELATIVE_BANDWIDTH`]·fs/B taps
    /// (odd, at least [`MIN_TAPS`]).
    pub fn new(lo_hz: f64, hi_hz: f64, fs_hz: f64) -> Result<Self, AnalysisError> {
        let width = (hi_hz - lo_hz).max(f64::MIN_POSITIVE);
        // At most 2¹⁶ taps: a band that narrow (fs/6554) is no envelope band.
        let mut taps = ((TAPS_PER_RELATIVE_BANDWIDTH * fs_hz / width).ceil() as usize)
            .clamp(MIN_TAPS, 1 << 16);
        if taps.is_multiple_of(2) {
            taps += 1;
        }
        Self::with_taps(lo_hz, hi_hz, fs_hz, taps)
    }

    /// Filters `x` with the delay removed (output aligned with input, same
    /// length), by [`convolve_same`].
    pub fn apply(&self, x: &[f64], planner: &mut Planner) -> Vec<f64> {
        convolve_same(&self.taps, x, planner)
    }

    /// The Hilbert quadrature of [`Self::taps`] at sampling rate `fs_hz`,
    /// scaled alike: filtering with `taps + j·quadrature` gives the analytic
    /// band signal (`band_envelope.rs`).
    pub fn quadrature_taps(&self, fs_hz: f64) -> Vec<f64> {
        let nyquist_hz = 0.5 * fs_hz;
        let (left, right) = (self.lo_hz / nyquist_hz, self.hi_hz / nyquist_hz);
        let (h, mut q) = windowed(left, right, self.taps.len(), Quadrature::Design);
        let gain = centre_gain(&h, left, right);
        q.iter_mut().for_each(|v| *v /= gain);
        q
    }

    /// Gain |H(f)| at `f_hz` for a sampling rate `fs_hz`.
    pub fn gain(&self, f_hz: f64, fs_hz: f64) -> f64 {
        let w = std::f64::consts::TAU * f_hz / fs_hz;
        let s: Complex<f64> = self
            .taps
            .iter()
            .enumerate()
            .map(|(n, &h)| Complex::from_polar(h, -w * n as f64))
            .sum();
        s.norm()
    }
}

/// An odd-length linear-phase filter applied without delay (SciPy's
/// `convolve(x, h, mode="same")`), by [`overlap_save`].
pub fn convolve_same(taps: &[f64], x: &[f64], planner: &mut Planner) -> Vec<f64> {
    let mut y = vec![0.0; x.len()];
    overlap_save([taps], x, planner, |n, [v]| y[n] = v);
    y
}

/// [`convolve_same`] written over its input: the same values without a
/// second record-length buffer (the analysis low-passes a record-length
/// squared envelope it no longer needs).
pub fn convolve_same_in_place(taps: &[f64], x: &mut [f64], planner: &mut Planner) {
    overlap_save_in_place(taps, x, planner);
}

/// Taps of the low-pass with a flat pass band to `pass_hz` and a raised-
/// cosine roll-off to zero at `stop_hz`:
/// h[m] = (2f_c/fs)·sinc(2f_c m/fs)·cos(2πWm/fs)/(1 − (4Wm/fs)²), with
/// f_c = (pass + stop)/2 and W = (stop − pass)/2 (the raised-cosine pulse).
/// It decays as 1/m³: truncated at ±4·fs/(stop − pass) samples, where it is
/// below 2e-4 of its peak.
pub fn raised_cosine_lowpass(pass_hz: f64, stop_hz: f64, fs_hz: f64) -> Vec<f64> {
    let fc = 0.5 * (pass_hz + stop_hz) / fs_hz;
    let w = 0.5 * (stop_hz - pass_hz) / fs_hz;
    let half = (4.0 / (stop_hz - pass_hz) * fs_hz).ceil() as usize;
    (0..=2 * half)
        .map(|n| {
            let m = n as f64 - half as f64;
            let x = 4.0 * w * m;
            // At |4Wm| = 1 the ratio is 0/0; its limit is π/4.
            let roll = if (x.abs() - 1.0).abs() < 1e-9 {
                std::f64::consts::FRAC_PI_4
            } else {
                (std::f64::consts::TAU * w * m).cos() / (1.0 - x * x)
            };
            2.0 * fc * sinc(2.0 * fc * m) * roll
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Windowed-sinc gain at the band centre is 1 by construction; a Hamming
    /// design's pass-band ripple is ~0.02 dB, its stop band below −50 dB.
    const PASS_GAIN_TOL: f64 = 0.01;
    const STOP_GAIN_MAX: f64 = 0.01;

    #[test]
    fn pass_and_stop_band() {
        let fs = 12_000.0;
        let bp = BandPass::new(2_000.0, 4_000.0, fs).unwrap();
        assert!((bp.gain(3_000.0, fs) - 1.0).abs() < 1e-12);
        assert!((bp.gain(2_600.0, fs) - 1.0).abs() < PASS_GAIN_TOL);
        assert!(bp.gain(500.0, fs) < STOP_GAIN_MAX);
        assert!(bp.gain(5_500.0, fs) < STOP_GAIN_MAX);
        assert!(
            (bp.gain(2_000.0, fs) - 0.5).abs() < 0.02,
            "−6 dB at the edge"
        );
    }

    #[test]
    fn apply_matches_direct_convolution() {
        let bp = BandPass::with_taps(1_000.0, 2_000.0, 8_000.0, 11).unwrap();
        let x: Vec<f64> = (0..50).map(|i| ((i * 7919) % 13) as f64 - 6.0).collect();
        let y = bp.apply(&x, &mut Planner::new());
        let d = 5;
        for (n, &yn) in y.iter().enumerate() {
            let direct: f64 = (0..11)
                .filter_map(|k| {
                    let i = n as isize + d - k as isize;
                    (0..50).contains(&i).then(|| bp.taps[k] * x[i as usize])
                })
                .sum();
            assert!((yn - direct).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_bands_are_refused() {
        assert!(BandPass::new(3_000.0, 2_000.0, 12_000.0).is_err());
        assert!(BandPass::new(0.0, 2_000.0, 12_000.0).is_err());
        assert!(BandPass::new(1_000.0, 6_000.0, 12_000.0).is_err());
        assert!(BandPass::with_taps(1_000.0, 2_000.0, 12_000.0, 10).is_err());
    }

    /// The truncated raised-cosine low-pass against its design response:
    /// 1 in the pass band, ½ mid-roll-off, 0 past the stop edge; the
    /// truncation at ±4 fs/(stop − pass) leaves errors below 1e-3.
    const LOWPASS_RESPONSE_TOL: f64 = 1e-3;

    #[test]
    fn raised_cosine_lowpass_has_its_design_response() {
        let fs = 51_200.0;
        let (pass, stop) = (1_000.0, 1_250.0);
        let h = raised_cosine_lowpass(pass, stop, fs);
        let gain = |f: f64| {
            let w = std::f64::consts::TAU * f / fs;
            let c = 0.5 * (h.len() as f64 - 1.0);
            h.iter()
                .enumerate()
                .map(|(n, &v)| v * (w * (n as f64 - c)).cos())
                .sum::<f64>()
        };
        for (f, want) in [
            (0.0, 1.0),
            (600.0, 1.0),
            (pass, 1.0),
            (1_125.0, 0.5),
            (stop, 0.0),
            (3_000.0, 0.0),
        ] {
            assert!(
                (gain(f) - want).abs() < LOWPASS_RESPONSE_TOL,
                "{f} Hz: {}",
                gain(f)
            );
        }
    }
}
