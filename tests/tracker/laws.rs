//! The tracker on synthetic records whose speed law is known in closed
//! form: a linear chirp at Eq. 25's pace and beyond, a speed step, and a
//! run-up from standstill through slow speeds. Each record is an outer-race
//! impulse train (BPFO of the CRH axle box, 1 % slip) through the paper's
//! resonator at 0 dB SNR, with weak shaft lines (`common`).
//!
//! Scored as the replication scores the Eq. 25 cases
//! ([`axlebox::tracker::score`]): rows whose true speed exceeds 20 % of the
//! top, the first and last 5 % of the record and 25 ms either side of a
//! jump left out. The last test shows the same score failing on tracks
//! that are wrong by a known amount.

use crate::common::{Recipe, FS_HZ};
use axlebox::bearing::Preset;
use axlebox::speed::{SpeedProfile, Tabulated};
use axlebox::tracker::score::score_track;
use axlebox::tracker::{track, Family, Jump, RowFlag, SpeedTrack, TrackerOptions, CONFIDENT};

/// Bound on the relative RMS speed error over the scored rows: the bound
/// of the replication's speed checks (`cases/*.toml`, `bound = 0.01`).
const MAX_REL_RMS: f64 = 0.01;
/// Share of the scored rows that must be confident: nine in ten, so a
/// track may flag the frames where windows straddle a corner of the law.
const MIN_CONFIDENT_SHARE: f64 = 0.9;
/// A true jump must be located within this, s: two rows of the 200 rows/s
/// track, a tenth of the 0.1 s frame hop.
const MAX_JUMP_ERROR_S: f64 = 0.01;
/// A jump's reported speeds within this of the truth, relative: the rows
/// either side are read 25–100 ms from the step and extrapolated to it.
const MAX_JUMP_SPEED_ERROR: f64 = 0.03;
/// Chirp rate, rpm/s: beyond Eq. 25's steepest 1257 rpm/s.
const CHIRP_RPM_PER_S: f64 = 1500.0;
/// A confident row of the run-up must lie within this of the truth,
/// relative. Looser than the RMS bound: at 300–500 rpm a 3-revolution
/// window spans 0.36–0.6 s, over which this run-up gains 40–70 % of its
/// speed (measured worst row: 6.5 % at 454 rpm); yet far tighter than a
/// copied value (the speed 0.5 s earlier or later differs by 30–60 %
/// there).
const MAX_CONFIDENT_ROW_ERROR: f64 = 0.1;

/// Knot spacing of [`law`], s.
const KNOT_STEP_S: f64 = 0.01;

/// Piecewise-linear speed law through `(time s, speed rpm)` knots. A table
/// is interpolated by a monotone cubic, which is linear through collinear
/// knots: each segment gets one every [`KNOT_STEP_S`], so the law is
/// linear but within 10 ms of each corner.
fn law(corners: &[(f64, f64)]) -> SpeedProfile {
    let mut knots = vec![corners[0]];
    for w in corners.windows(2) {
        let ((t0, v0), (t1, v1)) = (w[0], w[1]);
        let n = ((t1 - t0) / KNOT_STEP_S).ceil().max(1.0) as usize;
        knots.extend((1..=n).map(|k| {
            let a = k as f64 / n as f64;
            (t0 + a * (t1 - t0), v0 + a * (v1 - v0))
        }));
    }
    let (t, v): (Vec<f64>, Vec<f64>) = knots.into_iter().unzip();
    SpeedProfile::Tabulated(Tabulated::new(t, v).expect("increasing knots"))
}

fn run(profile: SpeedProfile, duration_s: f64, seed: u64) -> (SpeedTrack, SpeedProfile) {
    let o = Preset::CrhAxlebox.geometry().orders();
    let mut r = Recipe::new(profile, duration_s, o.bpfo);
    r.seed = seed;
    let opts = TrackerOptions {
        known_fault: Some(Family::Outer),
        ..TrackerOptions::default()
    };
    let t = track(&r.samples(), FS_HZ, &o, &opts).expect("track");
    (t, r.profile)
}

#[test]
fn linear_chirp_of_1500_rpm_per_s() {
    // 400 → 3400 rpm in 2 s, held 0.5 s either side.
    let (lo, hi, ramp_s) = (400.0, 3400.0, 2.0);
    assert_eq!((hi - lo) / ramp_s, CHIRP_RPM_PER_S);
    let profile = law(&[(0.0, lo), (0.5, lo), (0.5 + ramp_s, hi), (3.0, hi)]);
    let (t, truth) = run(profile, 3.0, 11);
    let s = score_track(&t, &truth, 3.0);
    println!(
        "chirp: rel RMS {:.3} %, confident {:.1} % of {} rows, no estimate {:.1} %",
        100.0 * s.rel_rms,
        100.0 * s.confident_share,
        s.scored_rows,
        100.0 * s.no_estimate_share
    );
    assert!(s.rel_rms <= MAX_REL_RMS, "{:.3} %", 100.0 * s.rel_rms);
    assert!(s.confident_share >= MIN_CONFIDENT_SHARE);
    assert!(
        t.jumps.is_empty(),
        "a chirp has no jump: {}",
        jumps_text(&t.jumps)
    );
}

#[test]
fn step_of_minus_400_rpm_is_a_located_jump() {
    let step_s = 2.0;
    let profile = law(&[
        (0.0, 1800.0),
        (step_s, 1800.0),
        (step_s + 1e-6, 1400.0),
        (4.0, 1400.0),
    ]);
    let (t, truth) = run(profile, 4.0, 12);
    let s = score_track(&t, &truth, 4.0);
    println!(
        "step: rel RMS {:.3} %, confident {:.1} %, jumps {}",
        100.0 * s.rel_rms,
        100.0 * s.confident_share,
        jumps_text(&t.jumps)
    );
    assert!(s.rel_rms <= MAX_REL_RMS, "{:.3} %", 100.0 * s.rel_rms);
    assert!(s.confident_share >= MIN_CONFIDENT_SHARE);
    assert_eq!(s.jumps.len(), 1, "one true jump");
    let err_s = s.jumps[0].error_s.expect("the step is found");
    assert!(
        err_s.abs() <= MAX_JUMP_ERROR_S,
        "located {:+.1} ms off",
        1e3 * err_s
    );
    assert_eq!(s.spurious_jumps, 0, "{}", jumps_text(&t.jumps));
    let j = t.jumps[0];
    for (got, want) in [(j.before_rpm, 1800.0), (j.after_rpm, 1400.0)] {
        assert!(
            ((got - want) / want).abs() <= MAX_JUMP_SPEED_ERROR,
            "{got:.0} rpm against {want}"
        );
    }
}

#[test]
fn run_up_from_standstill_says_where_it_cannot_estimate() {
    // At rest 0.5 s, then 150 → 1500 rpm in 4 s.
    let profile = law(&[(0.0, 0.0), (0.5, 0.0), (0.5 + 1e-6, 150.0), (4.5, 1500.0)]);
    let (t, truth) = run(profile, 4.5, 13);
    let s = score_track(&t, &truth, 4.5);
    println!(
        "run-up: rel RMS {:.3} %, confident {:.1} %, no estimate {:.1} %",
        100.0 * s.rel_rms,
        100.0 * s.confident_share,
        100.0 * s.no_estimate_share
    );
    assert!(s.rel_rms <= MAX_REL_RMS, "{:.3} %", 100.0 * s.rel_rms);
    assert!(s.confident_share >= MIN_CONFIDENT_SHARE);
    let mut at_rest = 0;
    for i in 0..t.time_s.len() {
        let (time, v, c) = (t.time_s[i], t.speed_rpm[i], t.confidence[i]);
        let want = truth.speed_rpm(time);
        // No estimate is NaN at confidence 0, flagged so.
        if v.is_nan() {
            assert_eq!(c, 0.0, "row {time:.3} s");
            assert_eq!(t.flags[i], RowFlag::NoEstimate, "row {time:.3} s");
        }
        // The shaft at rest is at rest or has no estimate; never confident.
        if want == 0.0 {
            at_rest += 1;
            assert!(
                v.is_nan() || v <= t_min_rpm(),
                "at rest, row {time:.3} s reads {v:.0} rpm"
            );
            assert!(c < CONFIDENT, "at rest, row {time:.3} s is confident");
        }
        // A confident row is the shaft's speed, not a number copied from
        // elsewhere in the record.
        if t.flags[i] == RowFlag::Confident {
            assert!(
                ((v - want) / want).abs() <= MAX_CONFIDENT_ROW_ERROR,
                "row {time:.3} s: {v:.0} rpm, true {want:.0}"
            );
        }
    }
    assert!(at_rest > 0, "the record starts at rest");
}

/// The lowest speed the default options look for, rpm.
fn t_min_rpm() -> f64 {
    TrackerOptions::default().min_rpm
}

#[test]
fn the_score_fails_a_wrong_track() {
    let step_s = 2.0;
    let truth = law(&[
        (0.0, 1800.0),
        (step_s, 1800.0),
        (step_s + 1e-6, 1400.0),
        (4.0, 1400.0),
    ]);
    let time_s: Vec<f64> = (0..=800).map(|i| i as f64 * 0.005).collect();
    let make = |scale: f64, jump_at_s: f64| SpeedTrack {
        speed_rpm: time_s
            .iter()
            .map(|&x| scale * if x < jump_at_s { 1800.0 } else { 1400.0 })
            .collect(),
        confidence: vec![1.0; time_s.len()],
        flags: vec![RowFlag::Confident; time_s.len()],
        jumps: vec![Jump {
            time_s: jump_at_s,
            before_rpm: 1800.0 * scale,
            after_rpm: 1400.0 * scale,
        }],
        time_s: time_s.clone(),
        ..template_track()
    };
    // The exact track passes, so the failures below are the errors' doing.
    let right = score_track(&make(1.0, step_s), &truth, 4.0);
    let located = right.jumps[0].error_s.expect("the exact jump is found");
    assert!(right.rel_rms <= 1e-9 && located.abs() <= 1e-5, "{right:?}");
    // 2 % off everywhere: the RMS check fails.
    let scaled = score_track(&make(1.02, step_s), &truth, 4.0);
    assert!(scaled.rel_rms > MAX_REL_RMS, "{}", scaled.rel_rms);
    // The jump reported 40 ms late: located, but outside the bound.
    let late = score_track(&make(1.0, step_s + 0.04), &truth, 4.0);
    let err = late.jumps[0].error_s.expect("within the match window");
    assert!(err.abs() > MAX_JUMP_ERROR_S, "{err}");
    // Rows flagged: the confidence check fails.
    let mut unsure = make(1.0, step_s);
    unsure
        .flags
        .iter_mut()
        .for_each(|f| *f = RowFlag::LowConfidence);
    assert!(score_track(&unsure, &truth, 4.0).confident_share < MIN_CONFIDENT_SHARE);
}

/// A real track's diagnostics, to build hand-made tracks on.
fn template_track() -> SpeedTrack {
    let (t, _) = run(SpeedProfile::Constant { speed_rpm: 1500.0 }, 1.0, 14);
    t
}

fn jumps_text(jumps: &[Jump]) -> String {
    let parts: Vec<String> = jumps
        .iter()
        .map(|j| {
            format!(
                "{:.3} s {:.0}→{:.0} rpm",
                j.time_s, j.before_rpm, j.after_rpm
            )
        })
        .collect();
    format!("[{}]", parts.join(", "))
}
