//! [`order_analysis`]: the order-ratio analysis of one record, from its
//! samples to the envelope order spectrum and the band's evidence.

use crate::bearing::CharacteristicOrders;
use crate::speed::SpeedProfile;

use super::angle::{resample_to_angle, AngleTrack};
use super::angle_time::{angle_time, AngleTimeParams, OrderFrequencyMap};
use super::band_envelope::{band_envelope, BandEnvelope};
use super::fft::Planner;
use super::fir::{convolve_same_in_place, raised_cosine_lowpass, BandPass};
use super::kurtogram::{fast_kurtogram, KurtogramLimits};
use super::normalise::local_normalise;
use super::{
    AnalysisError, BandSelection, MapOutput, OrderMethod, OrderSpectrum, SpectrumOptions,
    DEFAULT_MAX_ORDER_FACTOR,
};

/// Fewest samples analysed: below this no band can be told from noise.
const MIN_SAMPLES: usize = 4096;

/// Fewest revolutions analysed: the order resolution is 1/revolutions, and
/// BPFO and 2×BSF of common bearings are ≈ 0.5–1 order apart; ten
/// revolutions resolve them by several bins.
const MIN_REVOLUTIONS: f64 = 10.0;

/// Deepest kurtogram level tried (2¹⁰ bands); the band-width floor usually
/// stops the descent earlier.
const KURTOGRAM_MAX_LEVEL: usize = 10;

/// The automatic band's edges are kept inside (LOW, HIGH) × Nyquist: the
/// FIR design needs 0 < lo and hi < Nyquist, and a band touching DC
/// would demodulate the shaft harmonics.
const AUTO_BAND_LOW_EDGE: f64 = 0.02;
const AUTO_BAND_HIGH_EDGE: f64 = 0.98;

/// The envelope low-pass (computed order tracking) passes up to the
/// highest analysed order at top speed and is stopped by this factor above
/// it, with a raised-cosine taper between.
const LOWPASS_STOP_FACTOR: f64 = 1.25;

/// Angle samples per revolution exceed twice the low-pass stop frequency
/// at the lowest kept speed by this factor, so nothing aliases.
const RESAMPLING_MARGIN: f64 = 1.1;

/// Where the band came from.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "source", rename_all = "kebab-case")]
pub enum BandSource {
    /// Given by the caller.
    Given,
    /// Fast kurtogram's best node.
    Kurtogram { level: usize, kurtosis: f64 },
}

/// Properties of the band signal that are not in the spectrum: what a
/// verdict weighs beside the lines.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BandEvidence {
    /// Kurtosis of the z-scored squared envelope, E[e²]/E[e]² − 2.
    pub impulsiveness: f64,
    /// RMS of the band-passed signal over the analysed span, input units.
    pub band_rms: f64,
}

/// Everything the order analysis of a record found.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OrderAnalysis {
    /// Demodulation band, Hz.
    pub band_hz: (f64, f64),
    /// How it was chosen.
    pub band_source: BandSource,
    /// Method of the spectrum.
    pub method: OrderMethod,
    /// Envelope order spectrum.
    pub spectrum: OrderSpectrum,
    /// Order–frequency map (angle–time method, when asked for).
    #[serde(skip)]
    pub order_frequency_map: Option<OrderFrequencyMap>,
    /// Revolutions analysed (inside the kept stretches).
    pub revolutions: f64,
    /// Analysed span, s.
    pub analysed_span_s: (f64, f64),
    /// Lowest and highest speed over the whole record, rpm.
    pub speed_range_rpm: (f64, f64),
    /// Lowest speed kept, rpm.
    pub min_kept_speed_rpm: f64,
    /// Highest order analysed.
    pub max_order: f64,
    /// Impulsiveness and level of the band.
    pub evidence: BandEvidence,
}

fn check_input(
    samples: &[f64],
    fs_hz: f64,
    orders: &CharacteristicOrders,
) -> Result<(), AnalysisError> {
    if !(fs_hz.is_finite() && fs_hz > 0.0) {
        return Err(AnalysisError::SampleRate { fs_hz });
    }
    if samples.len() < MIN_SAMPLES {
        return Err(AnalysisError::Signal {
            rule: format!(
                "has {} samples; at least {MIN_SAMPLES} are needed",
                samples.len()
            ),
        });
    }
    if let Some(i) = samples.iter().position(|v| !v.is_finite()) {
        return Err(AnalysisError::Signal {
            rule: format!("sample {i} is not a finite number"),
        });
    }
    if samples.iter().all(|&v| v == samples[0]) {
        return Err(AnalysisError::Signal {
            rule: format!(
                "every sample is {}; a constant record holds no vibration to analyse \
                 (is the channel connected?)",
                samples[0]
            ),
        });
    }
    for (name, o) in [
        ("bpfo", orders.bpfo),
        ("bpfi", orders.bpfi),
        ("bsf", orders.bsf),
    ] {
        if !(o.is_finite() && o > 0.0) {
            return Err(AnalysisError::Option {
                field: "orders",
                rule: format!("{name} = {o} must be a positive number"),
            });
        }
    }
    Ok(())
}

/// The squared envelope low-passed to its envelope band: flat to `pass_hz`,
/// raised-cosine roll-off to `stop_hz`, by overlap-save FIR written over
/// its input (block-sized working memory and no second record-length
/// buffer; a record-length FFT here was once the analysis' largest). The
/// mean is taken out first so the record's ends do not ring.
fn lowpass(
    mut x: Vec<f64>,
    fs_hz: f64,
    pass_hz: f64,
    stop_hz: f64,
    planner: &mut Planner,
) -> Vec<f64> {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    x.iter_mut().for_each(|v| *v -= mean);
    let taps = raised_cosine_lowpass(pass_hz, stop_hz, fs_hz);
    convolve_same_in_place(&taps, &mut x, planner);
    x.iter_mut().for_each(|v| *v += mean);
    x
}

/// Kurtosis E[e²]/E[e]² − 2 of the locally normalised squared envelope
/// over the kept stretches (rectangular window of `window` samples,
/// sliding, confined to each stretch).
fn impulsiveness(se: &[f64], track: &AngleTrack, window: usize) -> f64 {
    let half = window.max(2) / 2;
    let (mut s1, mut s2, mut count) = (0.0, 0.0, 0usize);
    for &(start, end) in &track.kept {
        let seg = &se[start..end];
        let n = seg.len();
        if n == 0 {
            continue;
        }
        // Running sum over [i − half, i + half] ∩ stretch.
        let mut sum: f64 = seg[..(half + 1).min(n)].iter().sum();
        let (mut a, mut b) = (0usize, (half + 1).min(n));
        for i in 0..n {
            let want_a = i.saturating_sub(half);
            let want_b = (i + half + 1).min(n);
            while b < want_b {
                sum += seg[b];
                b += 1;
            }
            while a < want_a {
                sum -= seg[a];
                a += 1;
            }
            let mean = sum / (b - a) as f64;
            if mean > 0.0 {
                let e = seg[i] / mean;
                s1 += e;
                s2 += e * e;
                count += 1;
            }
        }
    }
    if count == 0 || s1 <= 0.0 {
        return 0.0;
    }
    let (m1, m2) = (s1 / count as f64, s2 / count as f64);
    m2 / (m1 * m1) - 2.0
}

/// Analyses one record: `samples` at `fs_hz` under shaft speed `speed`,
/// for a bearing with fault orders `orders`.
///
/// # Errors
/// Too short a record, non-finite samples, a shaft that barely turns, or a
/// band/option that breaks its rule.
pub fn order_analysis(
    samples: &[f64],
    fs_hz: f64,
    speed: &SpeedProfile,
    orders: &CharacteristicOrders,
    opts: &SpectrumOptions,
) -> Result<OrderAnalysis, AnalysisError> {
    opts.validate()?;
    check_input(samples, fs_hz, orders)?;
    let n = samples.len();
    let track = AngleTrack::new(speed, fs_hz, n, opts.min_speed_fraction)?;
    let revolutions = track.kept_revolutions();
    if revolutions < MIN_REVOLUTIONS {
        return Err(AnalysisError::Speed {
            rule: format!(
                "only {revolutions:.2} revolutions above {:.0} % of top speed; at least \
                 {MIN_REVOLUTIONS} are needed",
                100.0 * opts.min_speed_fraction
            ),
        });
    }
    let max_order = opts
        .max_order
        .unwrap_or(DEFAULT_MAX_ORDER_FACTOR * orders.bpfo.max(orders.bpfi).max(orders.bsf));
    let f_max = track.max_speed_hz;
    let f_min = track.min_kept_speed_hz;
    let nyquist_hz = 0.5 * fs_hz;
    // The squared envelope of a band B wide carries modulations below B.
    let envelope_bw_hz = max_order * f_max;
    if envelope_bw_hz * LOWPASS_STOP_FACTOR >= 0.5 * nyquist_hz {
        return Err(AnalysisError::Option {
            field: "max_order",
            rule: format!(
                "order {max_order:.2} at {:.1} rpm is {envelope_bw_hz:.0} Hz, too close to \
                 the Nyquist frequency {nyquist_hz} Hz for an envelope band",
                f_max * 60.0
            ),
        });
    }
    let (i0, i1) = track.span();
    let mut planner = Planner::new();

    let (band_hz, band_source) = match opts.band {
        BandSelection::Fixed { lo_hz, hi_hz } => ((lo_hz, hi_hz), BandSource::Given),
        BandSelection::Auto => {
            let kg = fast_kurtogram(
                &samples[i0..i1],
                fs_hz,
                KurtogramLimits {
                    min_bandwidth_hz: envelope_bw_hz,
                    max_level: KURTOGRAM_MAX_LEVEL,
                },
            );
            let (lo, hi) = kg.best_band_hz();
            (
                (
                    lo.max(AUTO_BAND_LOW_EDGE * nyquist_hz),
                    hi.min(AUTO_BAND_HIGH_EDGE * nyquist_hz),
                ),
                BandSource::Kurtogram {
                    level: kg.best.0,
                    kurtosis: kg.best_kurtosis(),
                },
            )
        }
    };
    let bandpass = BandPass::new(band_hz.0, band_hz.1, fs_hz)?;
    // The band's squared envelope straight from the filter and its Hilbert
    // quadrature, streamed (`band_envelope.rs`): no record-length FFT.
    let BandEnvelope {
        squared_envelope: se,
        band_rms,
    } = band_envelope(&bandpass, fs_hz, samples, &track.kept, &mut planner);
    let kurt_window = (opts.normalisation_revs * fs_hz / f_min).round() as usize;
    let evidence = BandEvidence {
        impulsiveness: impulsiveness(&se, &track, kurt_window),
        band_rms,
    };

    let (spectrum, order_frequency_map) = match opts.method {
        OrderMethod::ComputedOrderTracking => {
            let stop_hz = envelope_bw_hz * LOWPASS_STOP_FACTOR;
            let smooth = lowpass(se, fs_hz, envelope_bw_hz, stop_hz, &mut planner);
            let spr = (2.0 * RESAMPLING_MARGIN * stop_hz / f_min).ceil();
            let mut grid = resample_to_angle(&smooth, &track, spr);
            drop(smooth);
            let window = (opts.normalisation_revs * spr).round() as usize;
            local_normalise(&mut grid.values, &grid.kept, window);
            (
                OrderSpectrum::from_angle_signal(
                    &grid.values,
                    spr,
                    max_order,
                    OrderMethod::ComputedOrderTracking,
                    &mut planner,
                ),
                None,
            )
        }
        OrderMethod::AngleTime => {
            drop(se);
            // Window T = 1/(Ω_max f_max); the squared short-time magnitude
            // then carries orders up to 2/(T f) at speed f.
            let window_samples = (fs_hz / envelope_bw_hz).round() as usize;
            let t_s = window_samples.max(super::angle_time::MIN_WINDOW_SAMPLES) as f64 / fs_hz;
            let steps = (2.0 * RESAMPLING_MARGIN * 2.0 / (t_s * f_min)).ceil();
            let result = angle_time(
                samples,
                &track,
                &AngleTimeParams {
                    band_hz,
                    window_samples,
                    steps_per_rev: steps,
                    normalisation_revs: opts.normalisation_revs,
                    max_order,
                },
                opts.map == MapOutput::Keep,
                &mut planner,
            );
            (result.spectrum, result.map)
        }
    };

    Ok(OrderAnalysis {
        band_hz,
        band_source,
        method: opts.method,
        spectrum,
        order_frequency_map,
        revolutions,
        analysed_span_s: (i0 as f64 / fs_hz, i1 as f64 / fs_hz),
        speed_range_rpm: (track.min_speed_hz * 60.0, f_max * 60.0),
        min_kept_speed_rpm: f_min * 60.0,
        max_order,
        evidence,
    })
}
