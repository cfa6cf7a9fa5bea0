//! Static equilibrium of both variants: it converges, the accelerations
//! vanish, each ring's forces balance, and the roller loads are those docs/paper-notes.md
//! reports (~400 N paper; ~19.6 kN with the load through the rollers).

use axlebox::bearing::Family;
use axlebox::model::{
    BearingModel, Fault, LoadPath, ModelParams, ModelRules, ShaftCoupling, Side, Variant,
    EQUILIBRIUM_RELATIVE_FORCE_TOL,
};
use axlebox::solver::OdeSystem;
use axlebox::speed::{Eq25, Eq25Variant, SpeedProfile};

/// |q̈|/g at equilibrium: the residual force (≤ 1e-9·(F + m_c g) ≈ 2.3e-5 N)
/// over the lightest mass (1 kg) is ≤ 2.3e-6 g.
const ACCEL_OVER_G_TOL: f64 = 2.5e-6;
/// Ring balances hold to the equilibrium's residual force, N.
const BALANCE_TOL_N: f64 = 1e-4;

fn model(rules: ModelRules, fault: Fault, speed: SpeedProfile) -> BearingModel {
    BearingModel::with_rules(ModelParams::crh_axlebox(), fault, rules, speed).unwrap()
}

fn at_rest(rules: ModelRules) -> BearingModel {
    model(
        rules,
        Fault::healthy(),
        SpeedProfile::Constant { speed_rpm: 0.0 },
    )
}

/// Vertical contact resultant F_y of the right bearing at equilibrium, N.
fn roller_resultant_n(m: &BearingModel) -> f64 {
    let y = m.equilibrium(0.0).unwrap();
    m.contacts(0.0, &y, Side::Right).force_y_n
}

#[test]
fn converges_with_vanishing_accelerations_for_every_fault_and_variant() {
    let eq25 = SpeedProfile::Eq25(Eq25::new(Eq25Variant::Literal));
    for variant in Variant::BOTH {
        for kind in [
            None,
            Some(Family::Outer),
            Some(Family::Inner),
            Some(Family::Roller),
        ] {
            // At rest and mid-profile (rollers elsewhere, unbalance force on).
            for (speed, t0) in [
                (SpeedProfile::Constant { speed_rpm: 0.0 }, 0.0),
                (eq25.clone(), 3.3),
            ] {
                let m = model(variant.rules(), Fault::new(kind, 1e-3), speed);
                let eq = m.solve_equilibrium(t0).unwrap();
                assert!(eq.residual_n <= eq.tolerance_n);
                assert!(eq.tolerance_n <= EQUILIBRIUM_RELATIVE_FORCE_TOL * 23_000.0);
                let mut dydt = [0.0; 24];
                m.rhs(t0, &eq.state, &mut dydt);
                let g = m.params().load.gravity_m_per_s2;
                let worst = dydt[12..].iter().fold(0.0f64, |w, a| w.max(a.abs())) / g;
                assert!(
                    worst < ACCEL_OVER_G_TOL,
                    "{variant:?} {kind:?} t0 = {t0}: {worst:e}"
                );
                assert!(eq.state[12..].iter().all(|&v| v == 0.0));
            }
        }
    }
}

/// What balances, per ring, in each variant (docs/model.md).
#[test]
fn ring_forces_balance() {
    for variant in Variant::BOTH {
        let m = at_rest(variant.rules());
        let y = m.equilibrium(0.0).unwrap();
        let p = m.params();
        let (cos_in, cos_out) = m.contact_projections();
        let (k, k1, k2) = (
            p.shaft.shaft_stiffness_n_per_m,
            p.rings.inner_ring_stiffness_n_per_m,
            p.rings.outer_ring_stiffness_n_per_m,
        );
        let f = p.load.axle_load_n;
        for side in Side::BOTH {
            let d = side.dofs();
            let c = m.contacts(0.0, &y, side);
            let (y1, y2, yb) = (
                y[d.inner_y.position()],
                y[d.outer_y.position()],
                y[d.resonator_y.position()],
            );
            // The resonator carries no static load.
            assert!((yb - y2).abs() < 1e-15);
            let (inner, outer) = match variant {
                // K1 y1 = −F_y cos(α−β);  K2 y2 = (F + F_y) cos(α+β).
                Variant::Paper => (
                    k1 * y1 + c.force_y_n * cos_in,
                    k2 * y2 - (f + c.force_y_n) * cos_out,
                ),
                // F + K1 y1 + K (y1 − y_c) = −F_y cos(α−β);  K2 y2 = F_y cos(α+β).
                Variant::Consistent => (
                    f + k1 * y1 + k * (y1 - y[1]) + c.force_y_n * cos_in,
                    k2 * y2 - c.force_y_n * cos_out,
                ),
            };
            assert!(
                inner.abs() < BALANCE_TOL_N,
                "{variant:?} {side:?} inner {inner}"
            );
            assert!(
                outer.abs() < BALANCE_TOL_N,
                "{variant:?} {side:?} outer {outer}"
            );
        }
        // The shaft's weight hangs on its two springs.
        let shaft =
            k * (2.0 * y[1] - y[3] - y[8]) + p.shaft.shaft_mass_kg * p.load.gravity_m_per_s2;
        assert!(shaft.abs() < BALANCE_TOL_N, "{variant:?} shaft {shaft}");
    }
}

/// docs/paper-notes.md: the rollers carry only ~400 N of the 20 250 N (~2 %) (paper);
/// "applying F through the inner rings puts ~19.6 kN through the rollers";
/// "the energy-consistent [coupling] raises the roller load to ~1.7 kN".
/// Those figures are rounded to two digits: 2 % agreement.
const NOTED_REL_TOL: f64 = 0.02;

#[test]
fn roller_loads_match_notes() {
    let paper = Variant::Paper.rules();
    let cases = [
        ("paper", paper, 400.0),
        (
            "load through the rollers",
            ModelRules {
                load_path: LoadPath::InnerRing,
                ..paper
            },
            19_600.0,
        ),
        (
            "reciprocal coupling",
            ModelRules {
                coupling: ShaftCoupling::Reciprocal,
                ..paper
            },
            1_700.0,
        ),
    ];
    for (name, rules, notes_n) in cases {
        let fy = -roller_resultant_n(&at_rest(rules));
        println!("{name}: |F_y| = {fy:.1} N (paper notes ~{notes_n} N)");
        assert!((fy / notes_n - 1.0).abs() < NOTED_REL_TOL, "{name}: {fy}");
    }
    // The consistent variant carries F and half the shaft weight, less what
    // K1 takes: (F + m_c g/2 − K1|y1|)/cos(α − β).
    let m = at_rest(Variant::Consistent.rules());
    let y = m.equilibrium(0.0).unwrap();
    let p = m.params();
    let expected = (p.load.axle_load_n
        + 0.5 * p.shaft.shaft_mass_kg * p.load.gravity_m_per_s2
        + p.rings.inner_ring_stiffness_n_per_m * y[3])
        / m.contact_projections().0;
    let fy = -m.contacts(0.0, &y, Side::Right).force_y_n;
    println!(
        "consistent: |F_y| = {fy:.1} N, Σ P = {:.1} N",
        m.contacts(0.0, &y, Side::Right).total_load_n()
    );
    assert!((fy - expected).abs() < BALANCE_TOL_N, "{fy} vs {expected}");
}
