//! The two variants differ only where docs/model.md says: each of the four
//! rules changes only the accelerations of the equations it edits, and the
//! reciprocal coupling conserves energy where the one-way one does not.

use crate::common::{perturbed, rk4};
use axlebox::bearing::Family;
use axlebox::model::{
    BearingModel, Fault, FaultKinematics, LoadPath, ModelParams, ModelRules, ShaftCoupling, Side,
    Unbalance, Variant,
};
use axlebox::solver::OdeSystem;
use axlebox::speed::{Eq25, Eq25Variant, SpeedProfile};

/// Eq. 25's oscillating stage: ω̇ ≠ 0, so the exact unbalance's ω̇ terms count.
const T_MID_S: f64 = 3.3;

fn eq25() -> SpeedProfile {
    SpeedProfile::Eq25(Eq25::new(Eq25Variant::Literal))
}

fn model(rules: ModelRules, kind: Option<Family>) -> BearingModel {
    BearingModel::with_rules(
        ModelParams::crh_axlebox(),
        Fault::new(kind, 1e-3),
        rules,
        eq25(),
    )
    .unwrap()
}

/// A generic state: the consistent equilibrium (every roller set loaded)
/// moved off it a little.
fn state() -> [f64; 24] {
    let m = model(Variant::Consistent.rules(), None);
    perturbed(&m.equilibrium(T_MID_S).unwrap(), 2e-8, 1e-4)
}

/// Indices of dy/dt where two models differ (bitwise) at the same (t, y).
fn differing(a: &BearingModel, b: &BearingModel, t: f64, y: &[f64; 24]) -> Vec<usize> {
    let (mut da, mut db) = ([0.0; 24], [0.0; 24]);
    a.rhs(t, y, &mut da);
    b.rhs(t, y, &mut db);
    (0..24)
        .filter(|&i| da[i].to_bits() != db[i].to_bits())
        .collect()
}

// dy/dt indices of the accelerations (12 + DOF index).
const SHAFT: [usize; 2] = [12, 13];
const INNER_RINGS: [usize; 4] = [14, 15, 19, 20];
const Y_RINGS: [usize; 4] = [15, 17, 20, 22];
const RINGS: [usize; 8] = [14, 15, 16, 17, 19, 20, 21, 22];

#[test]
fn each_rule_changes_only_its_equations() {
    let y = state();
    let paper = Variant::Paper.rules();
    let cases: [(&str, ModelRules, Option<Family>, &[usize]); 8] = [
        (
            "coupling",
            ModelRules {
                coupling: ShaftCoupling::Reciprocal,
                ..paper
            },
            Some(Family::Outer),
            &INNER_RINGS,
        ),
        (
            "load path",
            ModelRules {
                load_path: LoadPath::InnerRing,
                ..paper
            },
            Some(Family::Outer),
            &Y_RINGS,
        ),
        (
            "unbalance",
            ModelRules {
                unbalance: Unbalance::ExactAngle,
                ..paper
            },
            Some(Family::Outer),
            &SHAFT,
        ),
        (
            "kinematics/healthy",
            ModelRules {
                kinematics: FaultKinematics::Physical,
                ..paper
            },
            None,
            &[],
        ),
        (
            "kinematics/outer",
            ModelRules {
                kinematics: FaultKinematics::Physical,
                ..paper
            },
            Some(Family::Outer),
            &[],
        ),
        (
            "kinematics/inner",
            ModelRules {
                kinematics: FaultKinematics::Physical,
                ..paper
            },
            Some(Family::Inner),
            &RINGS,
        ),
        (
            "kinematics/roller",
            ModelRules {
                kinematics: FaultKinematics::Physical,
                ..paper
            },
            Some(Family::Roller),
            &RINGS,
        ),
        (
            "all four",
            Variant::Consistent.rules(),
            Some(Family::Inner),
            &[12, 13, 14, 15, 16, 17, 19, 20, 21, 22],
        ),
    ];
    for (name, rules, kind, expected) in cases {
        let a = model(paper, kind);
        let b = model(rules, kind);
        assert_eq!(differing(&a, &b, T_MID_S, &y), expected.to_vec(), "{name}");
    }
    // Velocities (dy/dt[0..12]) and the resonators (18, 23) never differ.
}

#[test]
fn unbalance_forces_are_the_documented_formulas() {
    // A large eccentricity makes the unbalance visible against round-off.
    let e_m = 1e-3;
    let y = state();
    let speed = eq25();
    let s = speed.state(T_MID_S);
    let (w, a, phi) = (s.speed_rad_s, s.accel_rad_s2, s.angle_rad);
    for (unbalance, fx, fy) in [
        (
            Unbalance::PaperPhase,
            w * w * (w * T_MID_S).cos(),
            w * w * (w * T_MID_S).sin(),
        ),
        (
            Unbalance::ExactAngle,
            w * w * phi.cos() + a * phi.sin(),
            w * w * phi.sin() - a * phi.cos(),
        ),
    ] {
        let rules = ModelRules {
            unbalance,
            ..Variant::Paper.rules()
        };
        let mut p = ModelParams::crh_axlebox();
        p.shaft.shaft_eccentricity_m = e_m;
        let with = BearingModel::with_rules(p, Fault::healthy(), rules, speed.clone()).unwrap();
        p.shaft.shaft_eccentricity_m = 0.0;
        let without = BearingModel::with_rules(p, Fault::healthy(), rules, speed.clone()).unwrap();
        let (mut d1, mut d0) = ([0.0; 24], [0.0; 24]);
        with.rhs(T_MID_S, &y, &mut d1);
        without.rhs(T_MID_S, &y, &mut d0);
        // The shaft acceleration gains e·(…) exactly (m_c cancels); the
        // tolerance is the round-off of the ~1e1 m/s² acceleration terms.
        assert!(
            (d1[12] - d0[12] - e_m * fx).abs() < 1e-9 * w * w,
            "{unbalance:?} x"
        );
        assert!(
            (d1[13] - d0[13] - e_m * fy).abs() < 1e-9 * w * w,
            "{unbalance:?} y"
        );
    }
}

/// Energy of the undamped, β = 0 model with the consistent load path: kinetic
/// + springs + contact potential K_t·(9/19)·δ^(19/9)·cos α + gravity + load.
fn energy_j(m: &BearingModel, y: &[f64; 24]) -> f64 {
    let p = m.params();
    let masses = m.dof_masses_kg();
    let kinetic: f64 = (0..12)
        .map(|j| 0.5 * masses[j] * y[12 + j] * y[12 + j])
        .sum();
    let (k, k1, k2, kb) = (
        p.shaft.shaft_stiffness_n_per_m,
        p.rings.inner_ring_stiffness_n_per_m,
        p.rings.outer_ring_stiffness_n_per_m,
        p.resonator.resonator_stiffness_n_per_m,
    );
    let sq = |v: f64| v * v;
    let springs = 0.5 * k * (sq(y[0] - y[2]) + sq(y[1] - y[3]) + sq(y[0] - y[7]) + sq(y[1] - y[8]))
        + 0.5 * k1 * (sq(y[2]) + sq(y[3]) + sq(y[7]) + sq(y[8]))
        + 0.5 * k2 * (sq(y[4]) + sq(y[5]) + sq(y[9]) + sq(y[10]))
        + 0.5 * kb * (sq(y[6] - y[5]) + sq(y[11] - y[10]));
    let (cos_in, cos_out) = m.contact_projections();
    assert_eq!(cos_in, cos_out, "needs β = 0");
    let kt = p.contact.contact_stiffness_n_per_m_10_9;
    let contact: f64 = Side::BOTH
        .iter()
        .map(|&side| {
            let c = m.contacts(0.0, y, side);
            c.deflection_m[..c.count]
                .iter()
                .filter(|&&d| d > 0.0)
                .map(|&d| kt * 9.0 / 19.0 * d.powf(19.0 / 9.0) * cos_in)
                .sum::<f64>()
        })
        .sum();
    let gravity = p.shaft.shaft_mass_kg * p.load.gravity_m_per_s2 * y[1];
    let load = match m.rules().load_path {
        LoadPath::InnerRing => p.load.axle_load_n * (y[3] + y[8]),
        LoadPath::OuterRing => -p.load.axle_load_n * cos_out * (y[5] + y[10]),
    };
    kinetic + springs + contact + gravity + load
}

/// Rollers entering and leaving contact (δ^(19/9) is only C²) make RK4's
/// energy error converge irregularly (found: 7.7e-5, 7.9e-5, 2.3e-5, 2.0e-6
/// relative at 0.5, 1, 2, 4 MHz over 2 ms). So the test is convergence: for
/// the reciprocal coupling the change shrinks ≥ 10× from h = 1/1.024 MHz to
/// 1/4.096 MHz and ends below 1e-5; for the one-way coupling it converges
/// to a finite change (found 0.137) that is no integration error.
const CONVERGENCE_FACTOR_MIN: f64 = 10.0;
const ENERGY_CONSERVED_REL_TOL: f64 = 1e-5;
const ENERGY_CHANGED_REL_MIN: f64 = 0.1;
/// Integrated span, s.
const ENERGY_SPAN_S: f64 = 2e-3;

#[test]
fn reciprocal_coupling_conserves_energy_one_way_does_not() {
    let mut p = ModelParams::crh_axlebox();
    p.contact.half_cone_angle_rad = 0.0;
    p.shaft.shaft_damping_n_s_per_m = 0.0;
    p.rings.inner_ring_damping_n_s_per_m = 0.0;
    p.rings.outer_ring_damping_n_s_per_m = 0.0;
    p.resonator.resonator_damping_n_s_per_m = 0.0;
    let speed = SpeedProfile::Constant { speed_rpm: 0.0 };
    for coupling in [ShaftCoupling::Reciprocal, ShaftCoupling::OneWay] {
        let rules = ModelRules {
            coupling,
            ..Variant::Consistent.rules()
        };
        let m = BearingModel::with_rules(p, Fault::healthy(), rules, speed.clone()).unwrap();
        let eq = m.equilibrium(0.0).unwrap();
        let mut y0 = perturbed(&eq, 3e-7, 1e-3);
        // Excite the shaft–ring springs too.
        y0[1] += 2e-6;
        let e_eq = energy_j(&m, &eq);
        let e0 = energy_j(&m, &y0);
        let change = |rate_hz: f64| {
            let mut y = y0;
            let steps = (ENERGY_SPAN_S * rate_hz).round() as usize;
            rk4(&m, 0.0, &mut y, 1.0 / rate_hz, steps, |_, _, _| {});
            ((energy_j(&m, &y) - e0) / (e0 - e_eq)).abs()
        };
        let (coarse, fine) = (change(1_024_000.0), change(4_096_000.0));
        println!(
            "{coupling:?}: relative energy change {coarse:e} (1.024 MHz), {fine:e} (4.096 MHz)"
        );
        match coupling {
            ShaftCoupling::Reciprocal => {
                assert!(fine < ENERGY_CONSERVED_REL_TOL, "{fine}");
                assert!(coarse > CONVERGENCE_FACTOR_MIN * fine, "{coarse} {fine}");
            }
            ShaftCoupling::OneWay => {
                assert!(fine > ENERGY_CHANGED_REL_MIN, "{fine}");
                assert!((coarse / fine - 1.0).abs() < 0.01, "{coarse} {fine}");
            }
        }
    }
}
