//! The verdict's level gate from a healthy control in the same replication.
//!
//! A fault run and its control are analysed each in its own band (the
//! kurtogram's), so their band levels are not comparable as measured: the
//! control's level must be read in the fault run's band. Each run therefore
//! keeps a coarse power spectral density of its analysed channel over its
//! analysed span (Welch: 4096-sample Hann segments a quarter apart, so that
//! every sample weighs the same; 2049 numbers, whatever the record length),
//! and the control's level in a
//! fault run's band is that density through the fault run's own band-pass
//! filter, √(Σ P(f)·|H(f)|²·Δf): the RMS the fault run's analysis would
//! have measured on the control's record, to within the density's
//! resolution (tested against the filter applied to noise, a tone and
//! clicks; on the Eq. 25 healthy record the two agree to 0.1 %). One
//! difference remains: a record that stops abruptly rather than at rest
//! ends in a step, which this density counts whole and the filtered record
//! half (the filter's response beyond the last sample is cut off); the
//! shipped records end at rest. The limit is that level plus the case's
//! margin in dB.
//!
//! # References
//! - P. D. Welch, *The use of fast Fourier transform for the estimation of
//!   power spectra*, IEEE Trans. Audio Electroacoust. 15 (1967) 70–73.

use super::outcome::{LevelGate, RunOutcome};
use crate::case::Case;
use crate::diagnosis::diagnose;
use crate::signal::fft::Planner;
use crate::signal::fir::BandPass;

/// Welch segment length, samples: 125 Hz bins at 512 kHz, 12.5 Hz at
/// 51.2 kHz, fine enough for bands a kurtogram level or more wide (the
/// narrowest the analysis picks are 1.6 kHz) and a few dozen FFTs per
/// second of record.
const SEGMENT: usize = 4096;

/// A one-sided power spectral density, (input unit)²/Hz.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LevelSpectrum {
    /// Bin spacing, Hz.
    pub bin_hz: f64,
    /// Density at k·`bin_hz`, k = 0..=segment/2.
    pub density: Vec<f64>,
}

impl LevelSpectrum {
    /// Welch's estimate of the whole of `x` sampled at `fs_hz`: see
    /// [`Self::of_span`].
    pub fn of(x: &[f64], fs_hz: f64) -> Self {
        Self::of_span(x, 0..x.len(), fs_hz)
    }

    /// Welch's estimate of `x[span]` sampled at `fs_hz`: Hann segments of
    /// [`SEGMENT`] samples (or the span's length, when shorter) a quarter
    /// segment apart, from three quarters of a segment before the span to
    /// its end. Hann² sums to 3/2 at every sample over hops of a quarter
    /// segment, so every sample of the span weighs the same, a transient at
    /// its edge included. The segments read the record on either side of
    /// the span (zeros only beyond the record), as a filter applied to the
    /// whole record does: cutting the record at the span would add a step,
    /// whose spectrum reaches every band. The density sums to the mean
    /// square over the span and those few edge samples, weighted alike:
    /// for the whole record exactly mean(x²).
    pub fn of_span(x: &[f64], span: std::ops::Range<usize>, fs_hz: f64) -> Self {
        let n = SEGMENT.min(span.len() & !3);
        if n < 4 {
            return Self::default();
        }
        let window: Vec<f64> = (0..n)
            .map(|i| 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / n as f64).cos())
            .collect();
        let mut planner = Planner::new();
        let fft = planner.forward_real(n);
        let mut input = fft.make_input_vec();
        let mut output = fft.make_output_vec();
        let mut density = vec![0.0; n / 2 + 1];
        let hop = n / 4;
        let len = x.len() as isize;
        // Σ over segments of Σ w² over the samples in the record.
        let mut weight = 0.0;
        let mut start = span.start as isize - 3 * hop as isize;
        while start < span.end as isize {
            for (i, (dst, &w)) in input.iter_mut().zip(&window).enumerate() {
                let t = start + i as isize;
                *dst = if (0..len).contains(&t) {
                    weight += w * w;
                    x[t as usize] * w
                } else {
                    0.0
                };
            }
            fft.process(&mut input, &mut output)
                .expect("buffer lengths come from the plan");
            for (d, c) in density.iter_mut().zip(&output) {
                *d += c.norm_sqr();
            }
            start += hop as isize;
        }
        // Over all n bins, Σ |X|² = n · Σ (w x)²; per hertz (n / fs).
        let scale = 1.0 / (weight * fs_hz);
        let last = density.len() - 1;
        for (k, d) in density.iter_mut().enumerate() {
            // One-sided: every bin but DC and Nyquist holds its mirror too.
            *d *= if k == 0 || k == last {
                scale
            } else {
                2.0 * scale
            };
        }
        Self {
            bin_hz: fs_hz / n as f64,
            density,
        }
    }

    /// The RMS of this record through `filter` (designed at `fs_hz`).
    pub fn band_rms(&self, filter: &BandPass, fs_hz: f64) -> f64 {
        let power: f64 = self
            .density
            .iter()
            .enumerate()
            .map(|(k, p)| p * filter.gain(k as f64 * self.bin_hz, fs_hz).powi(2))
            .sum();
        (power * self.bin_hz).sqrt()
    }
}

/// The level gate of one analysis of a run whose case has a healthy
/// control: the control's run of the same variant read in the analysis's
/// band.
fn control_gate(
    case: &Case,
    control_runs: Option<&[RunOutcome]>,
    run: &RunOutcome,
    band_hz: (f64, f64),
    fs_hz: f64,
) -> Option<LevelGate> {
    let hc = case.analysis.healthy_control.as_ref()?;
    let Some(control) = control_runs.and_then(|rs| rs.iter().find(|c| c.variant == run.variant))
    else {
        return Some(LevelGate::Missing {
            reason: format!(
                "the healthy control `{}` has no {} run",
                hc.case,
                run.variant.name()
            ),
        });
    };
    let gate = match BandPass::new(band_hz.0, band_hz.1, fs_hz) {
        Ok(filter) => {
            let level = control.level_spectrum.band_rms(&filter, fs_hz);
            LevelGate::Control {
                case: hc.case.clone(),
                control_band_rms_m_s2: level,
                margin_db: hc.margin_db,
                limit_band_rms_m_s2: level * 10f64.powf(hc.margin_db / 20.0),
            }
        }
        Err(e) => LevelGate::Missing {
            reason: format!("the band cannot be read in the control: {e}"),
        },
    };
    Some(gate)
}

/// Puts each analysis's level gate in place: a fixed limit is reported as
/// such (the analysis applied it), and a healthy control's limit is
/// applied by giving the verdict again with it (`grouped` is per case, in
/// `cases` order).
pub fn apply_level_gates(cases: &[Case], grouped: &mut [Vec<RunOutcome>]) {
    let mut gates = Vec::new();
    for (ci, case) in cases.iter().enumerate() {
        let control_runs = case
            .analysis
            .healthy_control
            .as_ref()
            .and_then(|hc| cases.iter().position(|c| c.id == hc.case))
            .map(|i| grouped[i].as_slice());
        let fs_hz = case.simulation.fs_hz;
        for (ri, run) in grouped[ci].iter().enumerate() {
            for (si, sourced) in run.analyses.iter().enumerate() {
                let gate = match case.analysis.healthy_band_rms_m_s2 {
                    Some(limit) => Some(LevelGate::Fixed {
                        limit_band_rms_m_s2: limit,
                    }),
                    None => control_gate(
                        case,
                        control_runs,
                        run,
                        sourced.analysis.signal.band_hz,
                        fs_hz,
                    ),
                };
                gates.push((ci, ri, si, gate));
            }
        }
    }
    for (ci, ri, si, gate) in gates {
        let sourced = &mut grouped[ci][ri].analyses[si];
        if let Some(LevelGate::Control {
            limit_band_rms_m_s2,
            ..
        }) = &gate
        {
            let mut opts = super::runner::analysis_options(&cases[ci]).diagnosis;
            opts.min_band_rms = Some(*limit_band_rms_m_s2);
            let a = &mut sourced.analysis;
            a.diagnosis = diagnose(
                &mut a.faults,
                a.signal.evidence,
                a.signal.spectrum.resolution_orders,
                &opts,
            );
        }
        sourced.level_gate = gate;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FS: f64 = 51_200.0;

    /// Deterministic, roughly white noise of unit variance (sum of uniforms).
    fn noise(n: usize) -> Vec<f64> {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        (0..n)
            .map(|_| {
                let mut s = 0.0;
                for _ in 0..12 {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    s += (state >> 11) as f64 / (1u64 << 53) as f64;
                }
                s - 6.0
            })
            .collect()
    }

    fn rms(x: &[f64]) -> f64 {
        (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
    }

    #[test]
    fn the_density_sums_to_the_mean_square_of_any_record() {
        let x = noise(100_003);
        let d = LevelSpectrum::of(&x, FS);
        let total: f64 = d.density.iter().sum::<f64>() * d.bin_hz;
        assert!((total.sqrt() / rms(&x) - 1.0).abs() < 1e-12, "{total}");
        assert_eq!(d.density.len(), SEGMENT / 2 + 1);
        assert!((d.bin_hz - FS / SEGMENT as f64).abs() < 1e-12);
        // A lone transient weighs the same at the record's first sample as
        // anywhere else.
        for at in [0, 1, 777, 50_000, 99_999] {
            let mut click = vec![0.0; 100_000];
            click[at] = 1.0;
            let d = LevelSpectrum::of(&click, FS);
            let total: f64 = d.density.iter().sum::<f64>() * d.bin_hz;
            assert!((total * 100_000.0 - 1.0).abs() < 1e-12, "at {at}: {total}");
        }
    }

    /// The control's level through a filter is what the filter measures
    /// on the record: within 2 % (0.17 dB) for noise, a tone mid-band and
    /// a train of clicks (an impulsive record like a bearing's, whose
    /// spectrum is smooth at the density's 12.5 Hz resolution).
    #[test]
    fn the_level_through_a_filter_matches_the_filtered_record() {
        let filter = BandPass::new(6_400.0, 9_600.0, FS).unwrap();
        let mut planner = Planner::new();
        let x = noise(1 << 18);
        let measured = rms(&filter.apply(&x, &mut planner));
        let read = LevelSpectrum::of(&x, FS).band_rms(&filter, FS);
        assert!((read / measured - 1.0).abs() < 0.02, "{read} vs {measured}");
        let tone: Vec<f64> = (0..1 << 18)
            .map(|i| 3.0 * (std::f64::consts::TAU * 8_000.0 * i as f64 / FS).sin())
            .collect();
        let measured = rms(&filter.apply(&tone, &mut planner));
        let read = LevelSpectrum::of(&tone, FS).band_rms(&filter, FS);
        assert!((read / measured - 1.0).abs() < 0.02, "{read} vs {measured}");
        let mut clicks = vec![0.0; 1 << 18];
        for i in (0..clicks.len()).step_by(4_999) {
            clicks[i] = 1.0;
        }
        let measured = rms(&filter.apply(&clicks, &mut planner));
        let read = LevelSpectrum::of(&clicks, FS).band_rms(&filter, FS);
        assert!((read / measured - 1.0).abs() < 0.02, "{read} vs {measured}");
        // A span of a record: read with the record around it, the level is
        // the filtered record's over the span, not that of the span cut out
        // (whose edges would be steps). A slow, strong tone makes the step.
        let slow_and_band: Vec<f64> = (0..1 << 18)
            .map(|i| {
                let t = i as f64 / FS;
                100.0 * (std::f64::consts::TAU * 3.0 * t).sin()
                    + 1e-3 * (std::f64::consts::TAU * 8_000.0 * t).sin()
            })
            .collect();
        let span = 60_000..200_000;
        let filtered = filter.apply(&slow_and_band, &mut planner);
        let measured = rms(&filtered[span.clone()]);
        let read = LevelSpectrum::of_span(&slow_and_band, span.clone(), FS).band_rms(&filter, FS);
        assert!((read / measured - 1.0).abs() < 0.02, "{read} vs {measured}");
        let cut = LevelSpectrum::of(&slow_and_band[span], FS).band_rms(&filter, FS);
        assert!(
            cut > 1.5 * measured,
            "the cut span's steps: {cut} vs {measured}"
        );
        // Out of band the tone is gone (the Hamming design's stop band is
        // −53 dB): under 1 % of its level.
        let low: Vec<f64> = (0..1 << 18)
            .map(|i| 3.0 * (std::f64::consts::TAU * 1_000.0 * i as f64 / FS).sin())
            .collect();
        let read = LevelSpectrum::of(&low, FS).band_rms(&filter, FS);
        assert!(read < 0.01 * 3.0 / 2f64.sqrt(), "{read}");
    }
}
