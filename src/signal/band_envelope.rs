//! The squared envelope of a band, streamed: the band-pass filter and its
//! Hilbert quadrature applied together, block by block.
//!
//! The windowed band-pass of [`BandPass`] is, per tap, w[m]·(sin πRm −
//! sin πLm)/(πm) (R, L the band edges over Nyquist). Its Hilbert transform is
//! w[m]·(cos πLm − cos πRm)/(πm) (0 at m = 0), so filtering with both gives
//! the analytic band signal y + jŷ directly, and |y + jŷ|² is the squared
//! envelope. This is the FFT-Hilbert envelope of the band-passed record up
//! to the window's leakage into negative frequencies (below the Hamming
//! window's −43 dB sidelobe; it lands at twice the band frequency, far above
//! the envelope band that the next low-pass keeps), without a record-length
//! complex FFT: memory is the output and two blocks, not ~5 record-length
//! buffers (a 7.5 s record at 512 kHz analysed in ~390 MB before).
//!
//! # References
//! - A. V. Oppenheim, R. W. Schafer, *Discrete-Time Signal Processing*,
//!   3rd ed., Sec. 12.4 (Hilbert transform relations, the discrete Hilbert
//!   transformer).

use super::fft::Planner;
use super::fir::BandPass;
use super::overlap_save::overlap_save;

/// A band's squared envelope and level.
#[derive(Debug, Clone, PartialEq)]
pub struct BandEnvelope {
    /// |y + jŷ|² at every sample, (input unit)².
    pub squared_envelope: Vec<f64>,
    /// RMS of the band-passed signal y over the `kept` spans, input unit.
    pub band_rms: f64,
}

/// The squared envelope of `x` in `band`, and the band RMS over `kept`
/// (sorted, disjoint sample ranges).
pub fn band_envelope(
    band: &BandPass,
    fs_hz: f64,
    x: &[f64],
    kept: &[(usize, usize)],
    planner: &mut Planner,
) -> BandEnvelope {
    let quadrature = band.quadrature_taps(fs_hz);
    let mut se = vec![0.0; x.len()];
    let (mut power, mut count) = (0.0, 0usize);
    let mut span = 0;
    overlap_save([&band.taps, &quadrature], x, planner, |n, [yi, yq]| {
        se[n] = yi * yi + yq * yq;
        while span < kept.len() && kept[span].1 <= n {
            span += 1;
        }
        if span < kept.len() && kept[span].0 <= n {
            power += yi * yi;
            count += 1;
        }
    });
    BandEnvelope {
        squared_envelope: se,
        band_rms: (power / count.max(1) as f64).sqrt(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::AmTone;
    use crate::signal::analytic::squared_envelope;

    /// Agreement with the record-length FFT-Hilbert envelope of the
    /// band-passed record, away from the ends (where the FFT method wraps
    /// around): the only difference is the window's negative-frequency
    /// leakage, < −43 dB in amplitude, relative to the envelope peak.
    const LEAKAGE_REL_TOL: f64 = 1e-2;

    #[test]
    fn matches_the_fft_hilbert_envelope_of_the_filtered_signal() {
        let fs = 48_000.0;
        let n = 40_000;
        // A 6 kHz carrier, 60 % modulated at 37 Hz, plus an out-of-band tone.
        let tone = AmTone::new(6_000.0, 37.0, 0.6);
        let x: Vec<f64> = (0..n)
            .map(|i| i as f64 / fs)
            .map(|t| tone.at(t) + 0.8 * (std::f64::consts::TAU * 1_000.0 * t).sin())
            .collect();
        let band = BandPass::new(4_500.0, 7_500.0, fs).unwrap();
        let mut planner = Planner::new();
        let env = band_envelope(&band, fs, &x, &[(0, n)], &mut planner);
        let filtered = band.apply(&x, &mut planner);
        let reference = squared_envelope(&filtered, &mut planner);
        let peak = reference.iter().cloned().fold(0.0, f64::max);
        let margin = 4 * band.taps.len();
        let inner = margin..n - margin;
        for (i, (e, r)) in env.squared_envelope[inner.clone()]
            .iter()
            .zip(&reference[inner])
            .enumerate()
        {
            let d = (e - r).abs() / peak;
            assert!(d < LEAKAGE_REL_TOL, "sample {}: {d:e}", i + margin);
        }
        let rms = (filtered.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
        assert!((env.band_rms - rms).abs() < 1e-12 * rms.max(1.0));
        // And the known envelope itself, (1 + 0.6 cos)², within the leakage.
        for i in (margin..n - margin).step_by(97) {
            let truth = tone.envelope(i as f64 / fs).powi(2);
            assert!(
                (env.squared_envelope[i] - truth).abs() < 0.05 * 2.56,
                "sample {i}"
            );
        }
    }
}
