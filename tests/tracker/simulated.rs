//! The tracker on the simulator's own output for the paper's Sec. 4.2
//! quartic cases (60 s at 51.2 kHz, 0 dB noise that follows the speed).
//!
//! The paper variant's inner-race rule moves every roller at the fault's
//! rate and its one-way coupling keeps the shaft out of the bearing, so the
//! record holds one unmodulated BPFI comb and nothing else: that comb is
//! the 2×BSF comb at 1.73 × the speed and the BPFO comb at 1.40 ×, and no
//! line in the record tells the readings apart. Told the fault family (the
//! paper's speed curves come from seeded-fault records), the tracker must
//! meet the contract; not told, it must flag the track as ambiguous rather
//! than give a confident speed.
//!
//! The full 60 s costs about a minute of CPU per case, so each test
//! simulates [`SIM_DURATION_S`] of its quartic from [`SIM_START_S`] on
//! (the quartic re-expanded about that time): the stretch where the inner
//! case's speed climbs to its top, where the tracker erred most on the
//! full records. The full records are tracked by the replication
//! (`replicate all`).

use std::path::Path;

use crate::common::rel_rms_error;
use axlebox::analysis::{analyze, AnalysisOptions};
use axlebox::case::load_case;
use axlebox::model::Variant;
use axlebox::replication::simulate_channel;
use axlebox::speed::{SpeedProfile, SpeedSpec};
use axlebox::tracker::{track, Family, TrackerOptions};
use indicatif::ProgressBar;

/// The contract's bound on the relative RMS speed error and on the fitted
/// quartic (speed above 20 % of its maximum, first and last 5 % excluded).
const MAX_REL_RMS: f64 = 0.01;
/// The contract's bound on the 1× fault order found with the estimated speed.
const MAX_ORDER_ERROR: f64 = 0.005;

/// Where in the case's 60 s the simulated stretch starts, s.
const SIM_START_S: f64 = 38.0;
/// Length of the simulated stretch, s: 38–48 s holds the inner case's
/// climb to its 1923 rpm top (and the outer case's slow fall), some 60
/// windows of 6 revolutions; the four cases run in about 8 s of CPU.
const SIM_DURATION_S: f64 = 10.0;

/// Coefficients (highest power first) of p(t + t0) for p's `coefficients`:
/// the k-th coefficient of the shifted polynomial is p⁽ᵏ⁾(t0) / k!.
fn shifted(coefficients: &[f64], t0: f64) -> Vec<f64> {
    // Ascending powers, then repeated synthetic division by (t − t0).
    let mut c: Vec<f64> = coefficients.iter().rev().copied().collect();
    let n = c.len();
    for k in 0..n {
        for j in (k..n - 1).rev() {
            c[j] += t0 * c[j + 1];
        }
    }
    c.reverse();
    c
}

/// The case's record as the replication builds it, over the stretch
/// [`SIM_START_S`] + [`SIM_DURATION_S`]: the analysed channel with its
/// noise, the true speed and the 1× fault order.
fn simulate(case: &str, variant: Variant) -> (Vec<f64>, f64, SpeedProfile, f64) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(case);
    let case = load_case(&path).expect("case");
    assert!(case.simulation.noise.is_some(), "the case adds noise");
    let mut spec = case.simulation;
    spec.variant = variant;
    let SpeedSpec::Polynomial {
        coefficients_rpm,
        below_zero,
    } = &spec.speed
    else {
        panic!("the quartic cases' speed is a polynomial");
    };
    spec.speed = SpeedSpec::Polynomial {
        coefficients_rpm: shifted(coefficients_rpm, SIM_START_S),
        below_zero: *below_zero,
    };
    spec.duration_s = SIM_DURATION_S;
    let (x, sim) =
        simulate_channel(&spec, case.analysis.channel, &ProgressBar::hidden()).expect("run");
    let fs = spec.fs_hz;
    let o = sim.orders();
    let fault_order = axlebox::simulation::expected_fault_order(spec.fault, variant, &o)
        .expect("a faulty bearing");
    (x, fs, sim.speed().clone(), fault_order)
}

fn check_known(case: &str, variant: Variant, family: Family) {
    let (x, fs, truth, fault_order) = simulate(case, variant);
    let o = axlebox::bearing::Preset::CrhAxlebox.geometry().orders();
    let opts = TrackerOptions {
        fit_degree: Some(4),
        known_fault: Some(family),
        ..TrackerOptions::default()
    };
    let t = track(&x, fs, &o, &opts).expect("track");
    let d = x.len() as f64 / fs;
    let err = rel_rms_error(&t.time_s, &t.speed_rpm, &truth, d);
    let fit = t.fit.as_ref().expect("fit asked for");
    let fitted: Vec<f64> = t.time_s.iter().map(|&s| fit.eval(s)).collect();
    let fit_err = rel_rms_error(&t.time_s, &fitted, &truth, d);
    let analysis =
        analyze(&x, fs, &t.to_profile(), &o, &AnalysisOptions::default()).expect("analysis");
    let peak = analysis
        .faults
        .iter()
        .flat_map(|f| f.harmonics.iter())
        .find(|h| ((h.expected_order - fault_order) / fault_order).abs() < 1e-9)
        .expect("the fault order is analysed");
    let order_err = (peak.found_order - fault_order) / fault_order;
    println!(
        "{case} {variant:?} known {family:?}: speed {:.3} %, fit {:.3} % ({}), 1× {:.4} ({:+.4} %), confident {:.1} %, warnings {:?}",
        100.0 * err,
        100.0 * fit_err,
        fit.formula(),
        peak.found_order,
        100.0 * order_err,
        100.0 * t.confident_fraction(),
        t.warnings
    );
    assert!(err <= MAX_REL_RMS, "speed {:.3} % > 1 %", 100.0 * err);
    assert!(fit_err <= MAX_REL_RMS, "fit {:.3} % > 1 %", 100.0 * fit_err);
    assert!(
        order_err.abs() <= MAX_ORDER_ERROR,
        "order {:+.3} %",
        100.0 * order_err
    );

    // Not told the family: a correct track, or one with no confident row
    // and a warning.
    let blind = track(&x, fs, &o, &TrackerOptions::default()).expect("track");
    let blind_err = rel_rms_error(&blind.time_s, &blind.speed_rpm, &truth, d);
    println!(
        "{case} {variant:?} blind: speed {:.3} %, confident {:.1} %, family {:?}, shaft {:.2}, rival {:?}, warnings {:?}",
        100.0 * blind_err,
        100.0 * blind.confident_fraction(),
        blind.diagnostics.dominant_family,
        blind.diagnostics.shaft_evidence,
        blind.diagnostics.scale_rival,
        blind.warnings
    );
    assert!(
        blind_err <= MAX_REL_RMS
            || (blind.confident_fraction() == 0.0 && !blind.warnings.is_empty()),
        "blind track wrong ({:.1} %) yet not flagged",
        100.0 * blind_err
    );
}

#[test]
fn paper_inner_quartic() {
    check_known("exp-inner-quartic.toml", Variant::Paper, Family::Inner);
}

#[test]
fn paper_outer_quartic() {
    check_known("exp-outer-quartic.toml", Variant::Paper, Family::Outer);
}

/// The consistent variant's inner fault turns with the shaft: its strong
/// shaft-rate modulation puts envelope lines at 1×, 2×, 3× the shaft, which
/// are the BPFI comb of a speed 9.92 × lower. The ±1× sidebands around the
/// BPFI harmonics tie those lines to the true speed (before the comb
/// scored them, the ridge followed the slow reading: 90 % error).
#[test]
fn consistent_inner_quartic() {
    check_known("exp-inner-quartic.toml", Variant::Consistent, Family::Inner);
}

#[test]
fn consistent_outer_quartic() {
    check_known("exp-outer-quartic.toml", Variant::Consistent, Family::Outer);
}

#[test]
fn a_shifted_quartic_is_the_same_curve() {
    let p = [-0.0028, 0.3423, -14.3913, 251.987, -6.0213e-4];
    let q = shifted(&p, SIM_START_S);
    let eval = |c: &[f64], t: f64| c.iter().fold(0.0, |acc, &a| acc * t + a);
    for t in [0.0, 1.0, 4.5] {
        let (a, b) = (eval(&p, t + SIM_START_S), eval(&q, t));
        assert!((a - b).abs() <= 1e-9 * a.abs(), "{a} against {b} at {t} s");
    }
}
