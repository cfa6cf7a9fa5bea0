//! The tacholess tracker on synthetic records with known speed
//! (run-up, run-down, sinusoidal oscillation, the paper's Sec. 4.2
//! rise–hold–fall quartic; outer, inner and roller faults; 0 dB SNR; 1 %
//! slip).

use crate::common::{rel_rms_error, z_quantiles, Recipe, FS_HZ};
use axlebox::analysis::{analyze, AnalysisOptions};
use axlebox::bearing::Preset;
use axlebox::speed::{Polynomial, Sinusoid, SpeedProfile, Tabulated};
use axlebox::tracker::{track, TrackerOptions};

/// The contract's bound on the relative RMS speed error (speed above 20 %
/// of its maximum, first and last 5 % excluded).
const MAX_REL_RMS: f64 = 0.01;
/// The contract's bound on the 1× fault order found with the estimated speed.
const MAX_ORDER_ERROR: f64 = 0.005;
/// Share of rows that must be confident on the deeply modulated inner
/// record: half, well below the 89 % the comb reaches and well above the
/// 25 % it reached when the envelope's shaft lines needed raw ones.
const MIN_CONFIDENT_DEEP_MODULATION: f64 = 0.5;
/// Length of the paper's Sec. 4.2 records, s.
const QUARTIC_S: f64 = 60.0;
/// Sec. 4.2.1, rpm (t in s): f(t) = −0.002 t⁴ + 0.2535 t³ − 11.7572 t² +
/// 232.4658 t − 2.0618e−4.
const OUTER_QUARTIC_RPM: [f64; 5] = [-0.002, 0.2535, -11.7572, 232.4658, -2.0618e-4];
/// Sec. 4.2.2, rpm (t in s): f(t) = −0.0028 t⁴ + 0.3423 t³ − 14.3913 t² +
/// 251.987 t − 6.0213e−4.
const INNER_QUARTIC_RPM: [f64; 5] = [-0.0028, 0.3423, -14.3913, 251.987, -6.0213e-4];

fn ramp(from_rpm: f64, to_rpm: f64, duration_s: f64) -> SpeedProfile {
    SpeedProfile::Tabulated(Tabulated::new(vec![0.0, duration_s], vec![from_rpm, to_rpm]).unwrap())
}

/// One of the paper's fitted quartics over [`QUARTIC_S`].
fn papers_quartic(coefficients_rpm: [f64; 5]) -> SpeedProfile {
    SpeedProfile::Polynomial(Polynomial::new(coefficients_rpm.to_vec(), QUARTIC_S).unwrap())
}

fn check(name: &str, recipe: &Recipe, opts: &TrackerOptions) -> axlebox::tracker::SpeedTrack {
    let orders = Preset::CrhAxlebox.geometry().orders();
    let x = recipe.samples();
    let t = track(&x, FS_HZ, &orders, opts).expect("track");
    let err = rel_rms_error(&t.time_s, &t.speed_rpm, &recipe.profile, recipe.duration_s);
    println!(
        "{name}: relative RMS speed error {:.4} %, confident {:.1} %, {}, family {:?}, scale rival {:?}, shaft evidence {:.2}, band {:?}, warnings {:?}",
        100.0 * err,
        100.0 * t.confident_fraction(),
        z_quantiles(&t.diagnostics.ridge_z),
        t.diagnostics.dominant_family,
        t.diagnostics.scale_rival,
        t.diagnostics.shaft_evidence,
        t.diagnostics.envelope_band,
        t.warnings
    );
    assert!(err <= MAX_REL_RMS, "{name}: {:.3} % > 1 %", 100.0 * err);
    // The analysis (axlebox::signal) under the estimated speed: the line at
    // the fault order must come out within 0.5 %.
    let analysis = analyze(
        &x,
        FS_HZ,
        &t.to_profile(),
        &orders,
        &AnalysisOptions::default(),
    )
    .expect("analysis");
    let peak = analysis
        .faults
        .iter()
        .flat_map(|f| f.harmonics.iter())
        .find(|h| ((h.expected_order - recipe.fault_order) / recipe.fault_order).abs() < 1e-9)
        .expect("the fault order is one of the analysed harmonics");
    let found = peak.found_order;
    let order_err = (found - recipe.fault_order) / recipe.fault_order;
    println!(
        "{name}: fault order with the estimated speed {found:.4} (true {:.4}, {:+.4} %, significant {})",
        recipe.fault_order,
        100.0 * order_err,
        peak.significant
    );
    assert!(peak.significant, "{name}: fault line not significant");
    assert!(
        order_err.abs() <= MAX_ORDER_ERROR,
        "{name}: order off by {:.3} %",
        100.0 * order_err
    );
    t
}

/// The fitted quartic against the input curve, same metric and span.
fn check_fit(name: &str, t: &axlebox::tracker::SpeedTrack, recipe: &Recipe) {
    let fit = t.fit.as_ref().expect("fit asked for");
    let fitted: Vec<f64> = t.time_s.iter().map(|&x| fit.eval(x)).collect();
    let err = rel_rms_error(&t.time_s, &fitted, &recipe.profile, recipe.duration_s);
    println!(
        "{name}: fitted {} ; relative RMS vs input {:.4} %",
        fit.formula(),
        100.0 * err
    );
    assert!(err <= MAX_REL_RMS, "{name}: fit {:.3} % > 1 %", 100.0 * err);
}

#[test]
fn run_up_outer_fault() {
    let o = Preset::CrhAxlebox.geometry().orders();
    let r = Recipe::new(ramp(300.0, 3000.0, 12.0), 12.0, o.bpfo);
    check("run-up / outer", &r, &TrackerOptions::default());
}

#[test]
fn run_down_inner_fault() {
    let o = Preset::CrhAxlebox.geometry().orders();
    let mut r = Recipe::new(ramp(3000.0, 300.0, 12.0), 12.0, o.bpfi);
    r.modulation = Some((1.0, 0.5));
    r.seed = 2;
    check("run-down / inner", &r, &TrackerOptions::default());
}

#[test]
fn sinusoidal_oscillation_roller_fault() {
    let o = Preset::CrhAxlebox.geometry().orders();
    let profile = SpeedProfile::Sinusoid(Sinusoid::new(1500.0, 400.0, 0.25, 0.0).unwrap());
    let mut r = Recipe::new(profile, 12.0, 2.0 * o.bsf);
    r.modulation = Some((o.ftf, 0.5));
    r.seed = 3;
    check("sine / roller", &r, &TrackerOptions::default());
}

#[test]
fn papers_outer_quartic_rise_hold_fall_60_s() {
    let o = Preset::CrhAxlebox.geometry().orders();
    let mut r = Recipe::new(papers_quartic(OUTER_QUARTIC_RPM), QUARTIC_S, o.bpfo);
    r.seed = 4;
    let opts = TrackerOptions {
        fit_degree: Some(4),
        ..TrackerOptions::default()
    };
    let t = check("quartic / outer", &r, &opts);
    check_fit("quartic / outer", &t, &r);
}

#[test]
fn papers_inner_quartic_rise_hold_fall_60_s() {
    let o = Preset::CrhAxlebox.geometry().orders();
    let mut r = Recipe::new(papers_quartic(INNER_QUARTIC_RPM), QUARTIC_S, o.bpfi);
    r.modulation = Some((1.0, 0.5));
    r.seed = 5;
    let opts = TrackerOptions {
        fit_degree: Some(4),
        ..TrackerOptions::default()
    };
    let t = check("quartic / inner", &r, &opts);
    check_fit("quartic / inner", &t, &r);
}

/// The consistent model's inner fault, in synthetic form: impacts deeply
/// modulated once per revolution (the fault turning through the load zone)
/// and no shaft line in the raw signal. The envelope's strongest lines are
/// then the modulation's 1×, 2×, 3× shaft, which are also the BPFI comb of
/// a speed BPFI times lower; only the ±1× sidebands around the BPFI
/// harmonics tie them to the true speed (docs/validation_speed.md).
#[test]
fn deeply_modulated_inner_fault_without_shaft_lines() {
    let o = Preset::CrhAxlebox.geometry().orders();
    let mut r = Recipe::new(papers_quartic(INNER_QUARTIC_RPM), QUARTIC_S, o.bpfi);
    r.modulation = Some((1.0, 0.9));
    r.shaft_amplitude = 0.0;
    r.seed = 6;
    let opts = TrackerOptions {
        fit_degree: Some(4),
        known_fault: Some(axlebox::tracker::Family::Inner),
        ..TrackerOptions::default()
    };
    let t = check("quartic / inner, deep modulation", &r, &opts);
    check_fit("quartic / inner, deep modulation", &t, &r);
    // The speed is above --min-rpm over 97 % of the record, and the
    // sidebands and envelope shaft lines vouch for it there: without them
    // only 25 % of the rows came out confident (the rest flagged).
    assert!(
        t.confident_fraction() >= MIN_CONFIDENT_DEEP_MODULATION,
        "confident {:.1} %",
        100.0 * t.confident_fraction()
    );
}
