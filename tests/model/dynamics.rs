//! Time responses (with the test-oracle RK4): rest stays at rest, a healthy
//! bearing at constant speed repeats with the roller-pass period
//! 1/(BPFO·f_shaft), and a fault raises the level by orders of magnitude.

use crate::common::rk4;
use axlebox::bearing::Family;
use axlebox::model::{BearingModel, Fault, ModelParams, Variant};
use axlebox::speed::SpeedProfile;

const SPEED_RPM: f64 = 1200.0;
const F_SHAFT_HZ: f64 = SPEED_RPM / 60.0;
/// Steps per roller-pass period: h ≈ 1.95 µs ≈ the paper's 1/512000 s, and an
/// integer number of steps per period so samples a period apart align.
const STEPS_PER_PASS: usize = 3616;
/// Periods skipped as transient, then compared, per variant. Paper: the ring
/// modes decay with ζ ≈ 0.011 at 3.2 kHz (e-fold 4.5 ms) and the rings do not
/// feel the shaft, so 14 periods (0.1 s) leave ~e^-22. Consistent: the rings
/// also feel the overdamped shaft mode, e-fold C/(2K) = 68 ms, so 28 periods
/// (0.2 s) leave e^-2.9 of its (small) start.
fn settle_and_total_passes(variant: Variant) -> (usize, usize) {
    match variant {
        Variant::Paper => (14, 28),
        Variant::Consistent => (28, 42),
    }
}

fn model(variant: Variant, fault: Fault, eccentricity_m: f64) -> BearingModel {
    let mut p = ModelParams::crh_axlebox();
    p.shaft.shaft_eccentricity_m = eccentricity_m;
    BearingModel::new(
        p,
        fault,
        variant,
        SpeedProfile::Constant {
            speed_rpm: SPEED_RPM,
        },
    )
    .unwrap()
}

/// Right outer-ring vertical acceleration at every step, m/s².
fn outer_y_accel(m: &BearingModel, h: f64, steps: usize) -> Vec<f64> {
    let mut y = m.equilibrium(0.0).unwrap();
    let mut out = Vec::with_capacity(steps);
    rk4(m, 0.0, &mut y, h, steps, |t, y, dydt| {
        out.push(m.outputs(t, y, dydt).right.outer_y_m_per_s2)
    });
    out
}

/// max |a(t + lag) − a(t)| over the settled part, relative to the settled
/// peak-to-peak of a.
fn mismatch(a: &[f64], start: usize, lag: usize) -> f64 {
    let settled = &a[start..];
    let (lo, hi) = settled
        .iter()
        .fold((f64::MAX, f64::MIN), |(l, h), &v| (l.min(v), h.max(v)));
    let worst = (start..a.len() - lag)
        .map(|i| (a[i + lag] - a[i]).abs())
        .fold(0.0, f64::max);
    worst / (hi - lo)
}

/// Settled response repeats to this fraction of its peak-to-peak one
/// roller-pass period later: what is left of the transient (see
/// [`settle_and_total_passes`]); the shaft's remnant in the consistent
/// variant changes by only 1 − e^(−T/68 ms) ≈ 10 % per period.
fn periodic_rel_tol(variant: Variant) -> f64 {
    match variant {
        Variant::Paper => 1e-6,
        Variant::Consistent => 1e-4,
    }
}
/// Half a period or one shaft revolution later it must differ by a finite
/// fraction (the roller set is not symmetric under those shifts).
const NOT_PERIODIC_REL_MIN: f64 = 0.1;

#[test]
fn healthy_bearing_repeats_with_the_roller_pass_period() {
    for variant in Variant::BOTH {
        // No unbalance: its shaft-frequency force is incommensurate with BPFO.
        let m = model(variant, Fault::healthy(), 0.0);
        let bpfo = m.params().geometry.orders().bpfo;
        let period_s = 1.0 / (bpfo * F_SHAFT_HZ);
        let h = period_s / STEPS_PER_PASS as f64;
        let (settle, total) = settle_and_total_passes(variant);
        let a = outer_y_accel(&m, h, total * STEPS_PER_PASS);
        let start = settle * STEPS_PER_PASS;
        let at_period = mismatch(&a, start, STEPS_PER_PASS);
        let at_half = mismatch(&a, start, STEPS_PER_PASS / 2);
        let shaft_rev = ((1.0 / F_SHAFT_HZ) / h).round() as usize;
        let at_rev = mismatch(&a, start, shaft_rev);
        let p2p = a[start..].iter().cloned().fold(f64::MIN, f64::max)
            - a[start..].iter().cloned().fold(f64::MAX, f64::min);
        println!(
            "{variant:?}: peak-to-peak {p2p:e} m/s², mismatch at T {at_period:e}, T/2 {at_half:e}, 1/f {at_rev:e}"
        );
        assert!(
            at_period < periodic_rel_tol(variant),
            "{variant:?}: {at_period}"
        );
        assert!(at_half > NOT_PERIODIC_REL_MIN, "{variant:?}: {at_half}");
        assert!(at_rev > NOT_PERIODIC_REL_MIN, "{variant:?}: {at_rev}");
    }
}

/// Starting from the equilibrium at rest, nothing moves.
#[test]
fn equilibrium_at_rest_stays_at_rest() {
    for variant in Variant::BOTH {
        let m = BearingModel::new(
            ModelParams::crh_axlebox(),
            Fault::new(Some(Family::Outer), 1e-3),
            variant,
            SpeedProfile::Constant { speed_rpm: 0.0 },
        )
        .unwrap();
        let eq = m.equilibrium(0.0).unwrap();
        let mut y = eq;
        let mut worst_accel = 0.0f64;
        rk4(&m, 0.0, &mut y, 1.0 / 512_000.0, 2000, |_, _, d| {
            worst_accel = worst_accel.max(d[12..].iter().fold(0.0, |w, v| w.max(v.abs())));
        });
        let drift = (0..12).map(|i| (y[i] - eq[i]).abs()).fold(0.0, f64::max);
        // Residual forces ≤ 2.3e-5 N on ≥ 1 kg: accelerations ≤ 2.3e-5 m/s²,
        // which move a DOF by < ½·a·t² ≈ 2e-10 m... in practice far less.
        assert!(worst_accel < 2.3e-5, "{variant:?}: {worst_accel}");
        assert!(drift < 1e-12, "{variant:?}: {drift}");
    }
}

/// docs/paper-notes.md, "A healthy bearing shows BPFO too": healthy max |a| ~3e-4 m/s² vs ~9 m/s² with an outer
/// fault (paper variant); the fault must raise the level by > 100×.
#[test]
fn outer_fault_raises_the_level() {
    let h = 1.0 / 512_000.0;
    let steps = 51_200; // 0.1 s: 14 roller passes over the fault
    let mut peaks = Vec::new();
    for variant in Variant::BOTH {
        for fault in [Fault::healthy(), Fault::new(Some(Family::Outer), 1e-3)] {
            let m = model(
                variant,
                fault,
                ModelParams::crh_axlebox().shaft.shaft_eccentricity_m,
            );
            let a = outer_y_accel(&m, h, steps);
            let peak = a[steps / 5..].iter().fold(0.0f64, |w, v| w.max(v.abs()));
            peaks.push(peak);
            println!("{variant:?} {:?}: max |a| = {peak:e} m/s²", fault.family);
        }
    }
    assert!(peaks[1] > 100.0 * peaks[0], "{peaks:?}");
    assert!(peaks[3] > 100.0 * peaks[2], "{peaks:?}");
}
