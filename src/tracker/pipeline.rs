//! [`track`]: the estimator's stages in order (see the module docs).

use realfft::RealFftPlanner;
use rustfft::FftPlanner;

use crate::bearing::CharacteristicOrders;

use super::adaptive::{adaptive_likelihood, AdaptiveInput};
use super::comb::{
    dominant_family, max_order, strongest_fault, Comb, Family, Source, SpeedGrid, TfrChoice,
};
use super::confidence::{confidence_of, track_warnings, zscore_rows, RangeCheck};
use super::kurtosis::kurtosis_band;
use super::refine::{refine, RefineInput};
use super::ridge::{viterbi, Transition};
use super::scale::{flag_if_ambiguous, shaft_corroboration, strongest_rival, ScaleInput};
use super::spectrum::Spectrum;
use super::tfr::{FrameSpec, Tfr};
use super::{
    fit, Refinement, RowFlag, SpeedTrack, TrackDiagnostics, TrackerError, TrackerOptions, CONFIDENT,
};

/// The likelihood is also evaluated this factor below `min_rpm` and above
/// `max_rpm` (the ridge stays inside): a shaft outside the range shows its
/// full comb there, while inside the range only a sub- or super-harmonic
/// would match.
const GUARD_FACTOR: f64 = 2.0;
/// Relative step of the log-spaced speed grid: 0.4 % (≈ 1500 points over
/// the guarded 60–6000 rpm range), a sixth of the comb's sharpest peak (a
/// 6-revolution window resolves 1/6 order, 2.4 % of BPFO ≈ 7); the ridge is
/// interpolated between grid points and refined by phase demodulation.
const GRID_REL_STEP: f64 = 0.004;
/// Narrowest envelope band, Hz: a resonance with 5 % damping at 15 kHz is
/// 1.5 kHz wide; narrower bands lose the impacts' energy.
const MIN_BAND_HZ: f64 = 1500.0;
/// The band may use at most this fraction of the room between the raw low
/// band and Nyquist.
const MAX_BAND_FRACTION: f64 = 0.9;
/// Low-pass edges keep this fraction of the new Nyquist: room for the
/// raised-cosine roll-off.
const PASSBAND_OF_NYQUIST: f64 = 0.8;
/// Roll-off width of the low-pass edges, fraction of the cut.
const TAPER_FRACTION: f64 = 0.1;
/// Jump of the largest allowed size costs this many z-units: the ridge
/// follows real accelerations, not single-frame noise peaks.
const PENALTY_AT_MAX_STEP: f64 = 3.0;
/// Shortest record, s: a few frames at the shortest hop.
const MIN_DURATION_S: f64 = 0.25;

/// Estimates the shaft speed of a raw vibration record.
///
/// `orders` are the bearing's characteristic orders; the comb looks for all
/// of them (and the shaft harmonics), so the fault type need not be known.
pub fn track(
    samples: &[f64],
    fs_hz: f64,
    orders: &CharacteristicOrders,
    opts: &TrackerOptions,
) -> Result<SpeedTrack, TrackerError> {
    validate(samples, fs_hz, opts)?;
    let duration_s = samples.len() as f64 / fs_hz;
    let mut rp = RealFftPlanner::<f64>::new();
    let mut cp = FftPlanner::<f64>::new();

    // Stage 1: the envelope of the most impulsive band.
    let lo_rpm = opts.min_rpm / GUARD_FACTOR;
    let hi_rpm = opts.max_rpm * GUARD_FACTOR;
    let nyquist = 0.5 * fs_hz;
    let raw_cut_hz = (max_order(orders, Source::Raw) * hi_rpm / 60.0).min(0.25 * nyquist);
    let env_need_hz = max_order(orders, Source::Envelope) * opts.max_rpm / 60.0;
    let room_hz = nyquist - raw_cut_hz;
    let width_hz = env_need_hz
        .max(MIN_BAND_HZ)
        .min(MAX_BAND_FRACTION * room_hz);
    let band = kurtosis_band(samples, fs_hz, width_hz, raw_cut_hz);
    let raw_spec = Spectrum::of(samples, fs_hz, &mut rp);
    let band_w = band.hi_hz - band.lo_hz;
    let baseband = raw_spec.analytic_band(
        band.lo_hz,
        band.hi_hz,
        TAPER_FRACTION * band_w,
        // |z|² spans twice the band's half-width on each side.
        2.0 * band_w / PASSBAND_OF_NYQUIST,
        &mut cp,
    );
    let env_rate = baseband.rate_hz;
    let n_env = ((duration_s * env_rate).round() as usize).min(baseband.samples.len());
    let envelope: Vec<f64> = baseband.samples[..n_env]
        .iter()
        .map(|c| c.norm_sqr())
        .collect();
    drop(baseband);
    let env_spec = Spectrum::of(&envelope, env_rate, &mut rp);

    // Stage 2: one STFT per octave of speed and per source.
    let n_frames = (duration_s / opts.hop_s).floor() as usize + 1;
    let n_levels = ((hi_rpm / lo_rpm).log2().ceil() as usize).max(1);
    let mut tfrs = Vec::with_capacity(2 * n_levels);
    for level in 0..n_levels {
        let top_rpm = lo_rpm * 2f64.powi(level as i32 + 1);
        let centre_rpm = top_rpm / std::f64::consts::SQRT_2;
        let window_s = opts.window_revolutions * 60.0 / centre_rpm;
        for (spec, order, nyq_limit) in [
            (
                &env_spec,
                max_order(orders, Source::Envelope),
                0.5 * env_rate,
            ),
            (&raw_spec, max_order(orders, Source::Raw), nyquist),
        ] {
            let cut = (order * top_rpm / 60.0).min(PASSBAND_OF_NYQUIST * nyq_limit);
            let (x, rate) = spec.lowpass(
                cut,
                TAPER_FRACTION * cut,
                (1.0 + TAPER_FRACTION) * cut / (0.5 * PASSBAND_OF_NYQUIST),
                &mut rp,
            );
            let n_keep = ((duration_s * rate).round() as usize).min(x.len());
            let frame = FrameSpec {
                n_frames,
                hop_s: opts.hop_s,
                n_win: (window_s * rate).round() as usize,
                max_hz: cut,
            };
            tfrs.push(Tfr::compute(&x[..n_keep], rate, &frame, &mut rp));
        }
    }

    // Stage 3: comb likelihood on the guarded grid, z-scored per frame.
    let grid = SpeedGrid::new(lo_rpm, hi_rpm, GRID_REL_STEP);
    let n_grid = grid.speed_rpm.len();
    let level_of: Vec<usize> = grid
        .speed_rpm
        .iter()
        .map(|&s| ((s / lo_rpm).log2().floor().max(0.0) as usize).min(n_levels - 1))
        .collect();
    let env_tfr: Vec<usize> = level_of.iter().map(|l| 2 * l).collect();
    let raw_tfr: Vec<usize> = level_of.iter().map(|l| 2 * l + 1).collect();
    let comb = Comb::new(
        orders,
        &grid,
        &tfrs,
        &TfrChoice {
            raw: &raw_tfr,
            envelope: &env_tfr,
        },
        opts.known_fault,
    );
    let mut lik = vec![0.0f32; n_frames * n_grid];
    for (f, row) in lik.chunks_exact_mut(n_grid).enumerate() {
        comb.frame_likelihood(&tfrs, f, row);
    }
    zscore_rows(&mut lik, n_grid);

    // Stage 4: the ridge inside [min_rpm, max_rpm].
    let j0 = grid.index_of(opts.min_rpm);
    let j1 = grid.index_of(opts.max_rpm);
    let core = &grid.speed_rpm[j0..=j1];
    let max_step_rpm = opts.max_accel_rpm_per_s * opts.hop_s;
    let rule = Transition {
        max_step_rpm,
        penalty_per_rpm: PENALTY_AT_MAX_STEP / max_step_rpm,
    };
    // The ridge free to leave the range: the first pass's best guess of the
    // shaft's speed, which sizes the second pass's windows.
    let first = viterbi(&lik, n_grid, 0, &grid.speed_rpm, rule);
    let reference_rpm: Vec<f64> = first.iter().map(|&j| grid.speed_rpm[j]).collect();
    let (raw_low, raw_rate) = raw_spec.lowpass(
        raw_cut_hz,
        TAPER_FRACTION * raw_cut_hz,
        (1.0 + TAPER_FRACTION) * raw_cut_hz / (0.5 * PASSBAND_OF_NYQUIST),
        &mut rp,
    );
    let n_raw = ((duration_s * raw_rate).round() as usize).min(raw_low.len());
    let mut lik = adaptive_likelihood(&AdaptiveInput {
        envelope: &envelope,
        env_rate_hz: env_rate,
        env_max_hz: (max_order(orders, Source::Envelope) * hi_rpm / 60.0).min(band_w),
        raw: &raw_low[..n_raw],
        raw_rate_hz: raw_rate,
        raw_max_hz: raw_cut_hz,
        orders,
        grid: &grid,
        reference_rpm: &reference_rpm,
        window_revolutions: opts.window_revolutions,
        hop_s: opts.hop_s,
        known_fault: opts.known_fault,
    });
    zscore_rows(&mut lik, n_grid);
    let path = viterbi(&lik, n_grid, j0, core, rule);
    // The same ridge, free to leave the range: where it does with stronger
    // evidence, the in-range ridge follows a sub- or super-harmonic.
    let free_path = viterbi(&lik, n_grid, 0, &grid.speed_rpm, rule);
    let range = RangeCheck { core: (j0, j1) };
    let mut frame_rpm = Vec::with_capacity(n_frames);
    let mut frame_conf = Vec::with_capacity(n_frames);
    let mut frame_flag = Vec::with_capacity(n_frames);
    let mut ridge_z = Vec::with_capacity(n_frames);
    for (f, &p) in path.iter().enumerate() {
        let j = j0 + p;
        let row = &lik[f * n_grid..(f + 1) * n_grid];
        ridge_z.push(row[j] as f64);
        frame_rpm.push(sub_bin_speed(&grid, row, j, (j0, j1)));
        let conf = confidence_of(row[j] as f64);
        let flag = range.flag(row, j, free_path[f], conf);
        frame_conf.push(if flag == RowFlag::Confident {
            conf
        } else {
            conf.min(0.5 * CONFIDENT)
        });
        frame_flag.push(flag);
    }
    let ridge: Vec<usize> = path.iter().map(|&p| j0 + p).collect();
    // Each family's evidence at the ridge, frame by frame (first-pass TFRs).
    let ridge_evidence: Vec<[f32; 6]> = ridge
        .iter()
        .enumerate()
        .map(|(f, &j)| comb.family_evidence(&tfrs, f, j))
        .collect();
    let dominant = dominant_family(&comb, &ridge_evidence, &frame_flag);
    // The fault family that explains the ridge in each frame: the comb
    // takes the best one per candidate, so it may change along the record.
    let frame_family: Vec<Family> = ridge_evidence
        .iter()
        .map(|ev| strongest_fault(&comb, ev))
        .collect();
    let shaft_evidence = shaft_corroboration(&ridge_evidence, &frame_flag);
    let scale_rival = strongest_rival(&ScaleInput {
        lik: &lik,
        grid: &grid,
        ridge: &ridge,
        ridge_family: &frame_family,
        flags: &frame_flag,
        core: (j0, j1),
        orders,
        families: comb.fault_families(),
    });

    // Stage 5: refinement; stage 6: output rows.
    let frame_time: Vec<f64> = (0..n_frames).map(|f| f as f64 * opts.hop_s).collect();
    let n_rows = (duration_s * opts.output_rate_hz).floor() as usize + 1;
    let time_s: Vec<f64> = (0..n_rows)
        .map(|k| k as f64 / opts.output_rate_hz)
        .collect();
    let coarse: Vec<f64> = time_s
        .iter()
        .map(|&t| interp(&frame_time, &frame_rpm, t))
        .collect();
    let confidence: Vec<f64> = time_s
        .iter()
        .map(|&t| interp(&frame_time, &frame_conf, t))
        .collect();
    let flags: Vec<RowFlag> = time_s
        .iter()
        .map(|&t| frame_flag[((t / opts.hop_s).round() as usize).min(n_frames - 1)])
        .collect();
    let (speed_rpm, refinement_orders, fault_order_ratio) = match opts.refinement {
        Refinement::None => (coarse, Vec::new(), 1.0),
        Refinement::PhaseDemodulation => {
            let r = refine(&RefineInput {
                envelope: &env_spec,
                raw: &raw_spec,
                orders,
                dominant,
                time_s: &time_s,
                coarse_rpm: &coarse,
                trusted: &flags
                    .iter()
                    .map(|f| *f == RowFlag::Confident)
                    .collect::<Vec<_>>(),
                duration_s,
            });
            (r.speed_rpm, r.orders, r.fault_order_ratio)
        }
    };

    let mut track = SpeedTrack {
        time_s,
        speed_rpm,
        confidence,
        flags,
        fit: None,
        warnings: Vec::new(),
        diagnostics: TrackDiagnostics {
            envelope_band: band,
            dominant_family: dominant,
            refinement_orders,
            fault_order_ratio,
            scale_rival,
            shaft_evidence,
            ridge_z,
        },
    };
    // After the refinement, which needs the rows with real evidence even
    // when that evidence fits two speeds, and after the warnings about that
    // evidence (an ambiguous record is not noise); before the fit, which
    // must see the rows as flagged.
    track.warnings = track_warnings(&track, opts);
    flag_if_ambiguous(
        scale_rival.as_ref(),
        shaft_evidence,
        dominant,
        &mut track.flags,
        &mut track.confidence,
        &mut track.warnings,
    );
    if let Some(degree) = opts.fit_degree {
        match fit::fit_track(&track, degree) {
            Ok(f) => track.fit = Some(f),
            Err(e) => track.warnings.push(format!("no polynomial fit: {e}")),
        }
    }
    Ok(track)
}

fn validate(samples: &[f64], fs_hz: f64, opts: &TrackerOptions) -> Result<(), TrackerError> {
    let bad = |field, rule: &str| {
        Err(TrackerError::InvalidOption {
            field,
            rule: rule.to_string(),
        })
    };
    if !(fs_hz.is_finite() && fs_hz > 0.0) {
        return bad("fs_hz", "must be a positive number");
    }
    if !(opts.min_rpm.is_finite() && opts.min_rpm > 0.0) {
        return bad("min_rpm", "must be positive");
    }
    if !(opts.max_rpm.is_finite() && opts.max_rpm > opts.min_rpm * 1.5) {
        return bad("max_rpm", "must exceed 1.5 × min_rpm");
    }
    if !(opts.max_accel_rpm_per_s.is_finite() && opts.max_accel_rpm_per_s > 0.0) {
        return bad("max_accel_rpm_per_s", "must be positive");
    }
    if !(opts.window_revolutions.is_finite() && opts.window_revolutions >= 1.0) {
        return bad("window_revolutions", "must be at least 1");
    }
    if !(opts.hop_s.is_finite() && opts.hop_s > 0.0 && opts.hop_s <= 1.0) {
        return bad("hop_s", "must be in (0, 1] s");
    }
    if !(opts.output_rate_hz.is_finite() && opts.output_rate_hz >= 1.0) {
        return bad("output_rate_hz", "must be at least 1 Hz");
    }
    // Refused here, before the work, not as a warning after it: the fit
    // is what the caller asked for.
    if let Some(degree) = opts.fit_degree {
        fit::check_degree(degree)?;
    }
    if let Some(index) = samples.iter().position(|v| !v.is_finite()) {
        return Err(TrackerError::NonFinite { index });
    }
    let duration_s = samples.len() as f64 / fs_hz;
    let needed_s = MIN_DURATION_S.max(4.0 * opts.hop_s);
    if duration_s < needed_s {
        return Err(TrackerError::TooShort {
            duration_s,
            needed_s,
        });
    }
    if let Some(&value) = samples
        .first()
        .filter(|&&v| samples.iter().all(|&x| x == v))
    {
        return Err(TrackerError::Constant { value });
    }
    Ok(())
}

/// Speed at grid index `j` refined by a parabola through the z-scores of
/// its neighbours (in log speed), kept inside the core range.
fn sub_bin_speed(grid: &SpeedGrid, row: &[f32], j: usize, core: (usize, usize)) -> f64 {
    let s = grid.speed_rpm[j];
    if j <= core.0 || j >= core.1 {
        return s;
    }
    let (a, b, c) = (row[j - 1] as f64, row[j] as f64, row[j + 1] as f64);
    let denom = a - 2.0 * b + c;
    if denom >= 0.0 {
        return s; // not a local maximum
    }
    let delta = (0.5 * (a - c) / denom).clamp(-0.5, 0.5);
    s * (delta * grid.log_step).exp()
}

/// Linear interpolation of (x, y) at `t`, held at the ends.
pub(crate) fn interp(x: &[f64], y: &[f64], t: f64) -> f64 {
    let n = x.len();
    if t <= x[0] {
        return y[0];
    }
    if t >= x[n - 1] {
        return y[n - 1];
    }
    let i = x.partition_point(|&v| v <= t) - 1;
    let u = (t - x[i]) / (x[i + 1] - x[i]);
    y[i] + u * (y[i + 1] - y[i])
}
