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
//! Each case simulates 60 s of the model (about a minute of CPU), so the
//! tests are `#[ignore]`d; run them with `cargo test --release --test
//! tracker_simulated -- --ignored --nocapture`.

mod tracker_common;

use std::path::Path;

use axlebox::analysis::{analyze, AnalysisOptions};
use axlebox::case::load_case;
use axlebox::model::Variant;
use axlebox::replication::simulate_channel;
use axlebox::speed::SpeedProfile;
use axlebox::tracker::{track, Family, TrackerOptions};
use indicatif::ProgressBar;
use tracker_common::rel_rms_error;

/// The contract's bound on the relative RMS speed error and on the fitted
/// quartic (speed above 20 % of its maximum, first and last 5 % excluded).
const MAX_REL_RMS: f64 = 0.01;
/// The contract's bound on the 1× fault order found with the estimated speed.
const MAX_ORDER_ERROR: f64 = 0.005;

/// The case's record as the replication builds it: the analysed channel
/// with its noise, the true speed and the 1× fault order.
fn simulate(case: &str, variant: Variant) -> (Vec<f64>, f64, SpeedProfile, f64) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(case);
    let case = load_case(&path).expect("case");
    assert!(case.simulation.noise.is_some(), "the case adds noise");
    let mut spec = case.simulation;
    spec.variant = variant;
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
#[ignore = "simulates 60 s of the model (about a minute of CPU)"]
fn paper_inner_quartic() {
    check_known("exp-inner-quartic.toml", Variant::Paper, Family::Inner);
}

#[test]
#[ignore = "simulates 60 s of the model (about a minute of CPU)"]
fn paper_outer_quartic() {
    check_known("exp-outer-quartic.toml", Variant::Paper, Family::Outer);
}

/// The consistent variant's inner fault turns with the shaft: its strong
/// shaft-rate modulation puts envelope lines at 1×, 2×, 3× the shaft, which
/// are the BPFI comb of a speed 9.92 × lower. The ±1× sidebands around the
/// BPFI harmonics tie those lines to the true speed (before the comb
/// scored them, the ridge followed the slow reading: 90 % error).
#[test]
#[ignore = "simulates 60 s of the model (about a minute of CPU)"]
fn consistent_inner_quartic() {
    check_known("exp-inner-quartic.toml", Variant::Consistent, Family::Inner);
}

#[test]
#[ignore = "simulates 60 s of the model (about a minute of CPU)"]
fn consistent_outer_quartic() {
    check_known("exp-outer-quartic.toml", Variant::Consistent, Family::Outer);
}
