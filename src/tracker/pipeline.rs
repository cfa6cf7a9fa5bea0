//! [`track`]: the estimator's stages in order (see the module docs).

use realfft::RealFftPlanner;

use crate::bearing::CharacteristicOrders;

use super::adaptive::{adaptive_likelihood, window_revolutions, AdaptiveInput};
use super::comb::{dominant_family, strongest_fault, Family, SpeedGrid, FAULT_HARMONICS};
use super::confidence::{confidence_of, track_warnings, zscore_rows, RangeCheck, Z_EVIDENT};
use super::first_pass::{first_pass, FIRST_PASS_REVOLUTIONS};
use super::iterate::{iterate, Passes};
use super::jump::JumpSignal;
use super::order_domain::{evidence_z, OrderInput, HOLD_REACH};
use super::refine::{refine, RefineInput};
use super::ridge::{viterbi, Transition};
use super::rows::{frame_verdicts, rows, VerdictInput};
use super::scale::{flag_if_ambiguous, shaft_corroboration, strongest_rival, ScaleInput};
use super::signals::Signals;
use super::validate::validate;
use super::{
    fit, Jump, Refinement, RowFlag, SpeedTrack, TrackDiagnostics, TrackerError, TrackerOptions,
    CONFIDENT,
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
/// Jump of the largest allowed size costs this many z-units: the ridge
/// follows real accelerations, not single-frame noise peaks.
const PENALTY_AT_MAX_STEP: f64 = 3.0;
/// Cost of a discontinuity of the ridge (a change beyond the acceleration
/// bound, to any speed), z-units: more than two bounded steps of the
/// largest size, and a frame or two of evidence at the new speed (a
/// confident frame's ridge stands 6–15 z above the row) pay it back, while
/// a single noise peak in a confident stretch (2–4 z) cannot, out and back.
const JUMP_COST: f64 = 4.0;
/// A jump's speeds are read from the track's rows this far from it, s:
/// beyond the 25 ms either side that the speed score leaves out (rows
/// there come from windows straddling the step), within a frame hop.
const JUMP_GAP_S: f64 = 0.025;
const JUMP_READ_S: f64 = 0.1;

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
    let mut rp = RealFftPlanner::<f64>::new();
    let lo_rpm = opts.min_rpm / GUARD_FACTOR;
    let hi_rpm = opts.max_rpm * GUARD_FACTOR;

    // Stages 1–3: the envelope, the first pass's spectra and comb.
    let sig = Signals::prepare(samples, fs_hz, orders, opts.max_rpm, hi_rpm, &mut rp);
    let duration_s = sig.duration_s;
    let n_frames = (duration_s / opts.hop_s).floor() as usize + 1;
    let grid = SpeedGrid::new(lo_rpm, hi_rpm, GRID_REL_STEP);
    let n_grid = grid.speed_rpm.len();
    let first = first_pass(
        &sig,
        orders,
        &grid,
        (n_frames, opts.hop_s),
        opts.known_fault,
        opts.window_revolutions,
        &mut rp,
    );

    // Stage 4: the ridge, then the comb with one window per frame, sized
    // for the speed found there, and its ridges inside [min_rpm, max_rpm]
    // and free to leave it.
    let j0 = grid.index_of(opts.min_rpm);
    let j1 = grid.index_of(opts.max_rpm);
    let core = &grid.speed_rpm[j0..=j1];
    let max_step_rpm = opts.max_accel_rpm_per_s * opts.hop_s;
    let rule = Transition {
        max_step_rpm,
        penalty_per_rpm: PENALTY_AT_MAX_STEP / max_step_rpm,
        jump_cost: None,
    };
    let od_rule = Transition {
        jump_cost: Some(JUMP_COST),
        ..rule
    };
    let first_ridge = viterbi(&first.lik, n_grid, 0, &grid.speed_rpm, rule);
    let reference_rpm: Vec<f64> = first_ridge.iter().map(|&j| grid.speed_rpm[j]).collect();
    let windows = window_revolutions(
        &reference_rpm,
        opts.hop_s,
        first
            .comb
            .fault_families()
            .iter()
            .map(|f| f.order(orders))
            .fold(0.0, f64::max),
        (FIRST_PASS_REVOLUTIONS, opts.window_revolutions),
    );
    let mut lik = adaptive_likelihood(&AdaptiveInput {
        envelope: &sig.envelope,
        env_rate_hz: sig.env_rate_hz,
        env_max_hz: sig.env_max_hz,
        raw: &sig.raw_low,
        raw_rate_hz: sig.raw_rate_hz,
        raw_max_hz: sig.raw_cut_hz,
        orders,
        grid: &grid,
        reference_rpm: &reference_rpm,
        window_revolutions: &windows,
        shaft_revolutions: opts.window_revolutions,
        hop_s: opts.hop_s,
        known_fault: opts.known_fault,
    });
    zscore_rows(&mut lik, n_grid);
    let ridge: Vec<usize> = viterbi(&lik, n_grid, j0, core, rule)
        .into_iter()
        .map(|p| j0 + p)
        .collect();
    // Where the free ridge leaves the range with stronger evidence, the
    // in-range ridge follows a sub- or super-harmonic.
    let free_ridge = viterbi(&lik, n_grid, 0, &grid.speed_rpm, rule);
    let range = RangeCheck { core: (j0, j1) };
    let row = |f: usize| &lik[f * n_grid..(f + 1) * n_grid];
    let time_flags: Vec<RowFlag> = ridge
        .iter()
        .enumerate()
        .map(|(f, &j)| range.flag(row(f), j, free_ridge[f], confidence_of(row(f)[j] as f64)))
        .collect();
    // Each family's evidence at the ridge, frame by frame (first-pass TFRs).
    let ridge_evidence: Vec<[f32; 6]> = ridge
        .iter()
        .enumerate()
        .map(|(f, &j)| first.comb.family_evidence(&first.tfrs, f, j))
        .collect();
    let dominant = dominant_family(&first.comb, &ridge_evidence, &time_flags);
    // The fault family that explains the ridge in each frame: the comb
    // takes the best one per candidate, so it may change along the record.
    let frame_family: Vec<Family> = ridge_evidence
        .iter()
        .map(|ev| strongest_fault(&first.comb, ev))
        .collect();
    let shaft_evidence = shaft_corroboration(&ridge_evidence, &time_flags);
    let scale_rival = strongest_rival(&ScaleInput {
        lik: &lik,
        grid: &grid,
        ridge: &ridge,
        ridge_family: &frame_family,
        flags: &time_flags,
        core: (j0, j1),
        orders,
        families: first.comb.fault_families(),
    });
    drop(first);

    // Stage 5: the order-domain passes, from this ridge.
    let start_rpm: Vec<f64> = ridge
        .iter()
        .enumerate()
        .map(|(f, &j)| grid.sub_bin(row(f), j, (j0, j1)))
        .collect();
    let evidence: Vec<bool> = ridge
        .iter()
        .enumerate()
        .map(|(f, &j)| row(f)[j] as f64 >= Z_EVIDENT)
        .collect();
    let time_z: Vec<f64> = ridge
        .iter()
        .enumerate()
        .map(|(f, &j)| row(f)[j] as f64)
        .collect();
    let anchor_reach: Vec<f64> = windows
        .iter()
        .zip(&evidence)
        .map(|(&n, &e)| {
            if e && n >= opts.window_revolutions {
                HOLD_REACH
            } else {
                f64::INFINITY
            }
        })
        .collect();
    let jump_orders: Vec<f64> = (1..=FAULT_HARMONICS)
        .map(|h| h as f64 * dominant.order(orders))
        .collect();
    let od = iterate(
        &Passes {
            order: OrderInput {
                envelope: &sig.envelope,
                env_rate_hz: sig.env_rate_hz,
                raw: &sig.raw_low,
                raw_rate_hz: sig.raw_rate_hz,
                orders,
                grid: &grid,
                window_revolutions: opts.window_revolutions,
                hop_s: opts.hop_s,
                known_fault: opts.known_fault,
                anchor_rpm: &start_rpm,
                anchor_reach: &anchor_reach,
            },
            grid: &grid,
            core: (j0, j1),
            rule: od_rule,
            jump_signal: JumpSignal {
                envelope: &sig.envelope,
                rate_hz: sig.env_rate_hz,
                orders: &jump_orders,
            },
            time_z: &time_z,
        },
        &start_rpm,
        &evidence,
    );
    let ridge_z: Vec<f64> = od
        .ridge
        .iter()
        .enumerate()
        .map(|(f, &j)| {
            evidence_z(
                od.lik[f * n_grid + j] as f64,
                od.frame_rpm[f],
                start_rpm[f],
                time_z[f],
            )
        })
        .collect();

    // Stage 6: verdicts, rows, refinement.
    let verdicts = frame_verdicts(&VerdictInput {
        rpm: &od.frame_rpm,
        z: &ridge_z,
        ridge: &od.ridge,
        range_lik: &lik,
        range_ridge: &ridge,
        free_ridge: &free_ridge,
        range,
        hop_s: opts.hop_s,
    });
    let r = rows(
        &verdicts,
        &od.jumps,
        opts.hop_s,
        opts.output_rate_hz,
        duration_s,
    );
    let (speed_rpm, refinement_orders, fault_order_ratio) = match opts.refinement {
        Refinement::None => (r.rpm.clone(), Vec::new(), 1.0),
        Refinement::PhaseDemodulation => {
            let refined = refine(&RefineInput {
                envelope: &sig.env_spec,
                raw: &sig.raw_spec,
                orders,
                dominant,
                time_s: &r.time_s,
                coarse_rpm: &r.rpm,
                trusted: &r
                    .flags
                    .iter()
                    .map(|f| *f == RowFlag::Confident)
                    .collect::<Vec<_>>(),
                breaks: &r.breaks,
                duration_s,
            });
            (refined.speed_rpm, refined.orders, refined.fault_order_ratio)
        }
    };

    let jumps: Vec<Jump> = od
        .jumps
        .iter()
        .map(|j| Jump {
            time_s: j.time_s,
            before_rpm: row_speed_near(&r.time_s, &speed_rpm, j.time_s, Side::Before)
                .unwrap_or(j.before_rpm),
            after_rpm: row_speed_near(&r.time_s, &speed_rpm, j.time_s, Side::After)
                .unwrap_or(j.after_rpm),
        })
        .collect();
    let mut track = SpeedTrack {
        jumps,
        time_s: r.time_s,
        speed_rpm,
        confidence: r.confidence,
        flags: r.flags,
        fit: None,
        warnings: Vec::new(),
        diagnostics: TrackDiagnostics {
            envelope_band: sig.band,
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
    debug_assert!(track
        .flags
        .iter()
        .zip(&track.confidence)
        .all(|(f, &c)| (*f == RowFlag::Confident) == (c >= CONFIDENT)));
    if let Some(degree) = opts.fit_degree {
        match fit::fit_track(&track, degree) {
            Ok(f) => track.fit = Some(f),
            Err(e) => track.warnings.push(format!("no polynomial fit: {e}")),
        }
    }
    Ok(track)
}

/// Which side of a jump a speed is read on.
#[derive(Clone, Copy)]
enum Side {
    Before,
    After,
}

/// The track's speed at a jump's time `at_s`, seen from `side`: the line
/// through its rows with an estimate between [`JUMP_GAP_S`] and
/// [`JUMP_READ_S`] from the jump, evaluated at it. The rows closest to the
/// jump come from windows straddling the step; the line carries the slope
/// on either side (Eq. 25 falls 640 rpm/s after its step) up to the jump.
fn row_speed_near(time_s: &[f64], rpm: &[f64], at_s: f64, side: Side) -> Option<f64> {
    let (mut n, mut st, mut sv, mut stt, mut stv) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&t, &v) in time_s.iter().zip(rpm) {
        let d = match side {
            Side::Before => at_s - t,
            Side::After => t - at_s,
        };
        if v.is_finite() && (JUMP_GAP_S..=JUMP_READ_S).contains(&d) {
            let x = t - at_s;
            n += 1.0;
            st += x;
            sv += v;
            stt += x * x;
            stv += x * v;
        }
    }
    if n < 2.0 {
        return None;
    }
    let slope = (n * stv - st * sv) / (n * stt - st * st);
    Some((sv - slope * st) / n)
}
