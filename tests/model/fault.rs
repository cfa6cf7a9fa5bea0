//! Fault geometry (Eqs. 10, 12, 14) by hand, and the fault rules as the
//! right-hand side applies them, checked at the ground-truth passage times.

use std::f64::consts::{PI, TAU};

use axlebox::bearing::Family;
use axlebox::model::{
    fault_depth_m, BearingModel, Fault, ModelParams, PassageContact, Side, Variant,
    LOAD_ZONE_CENTRE_RAD,
};
use axlebox::solver::OdeSystem;
use axlebox::speed::{Eq25, Eq25Variant, SpeedProfile};

/// Depth by the printed formula r_g − √(r_g² − (L0/2)²) agrees with the
/// cancellation-free form to round-off of the printed one (~1e-16 × r_g).
const DEPTH_ABS_TOL_M: f64 = 1e-17;
/// Passage times are bisected to 1e-12 s; at ≤ 2000 rpm the angle error is
/// then ≤ 2.1e-10 rad.
const PASSAGE_ANGLE_TOL_RAD: f64 = 1e-9;

fn model(kind: Option<Family>, variant: Variant, speed: SpeedProfile) -> BearingModel {
    BearingModel::new(
        ModelParams::crh_axlebox(),
        Fault::new(kind, 1e-3),
        variant,
        speed,
    )
    .unwrap()
}

#[test]
fn depth_is_9_44_micrometres_for_a_1_mm_fault() {
    let rg = 13.25e-3;
    let printed = rg - (rg * rg - 0.25e-6f64).sqrt();
    let depth = fault_depth_m(1e-3, rg);
    assert!(
        (depth - printed).abs() < DEPTH_ABS_TOL_M,
        "{depth} vs {printed}"
    );
    // Hand value: 13.25 − √(175.5625 − 0.25) = 13.25 − 13.240563 mm.
    assert!((depth - 9.437e-6).abs() < 1e-9, "{depth}");
    for kind in [
        Some(Family::Outer),
        Some(Family::Inner),
        Some(Family::Roller),
    ] {
        let m = model(
            kind,
            Variant::Paper,
            SpeedProfile::Constant { speed_rpm: 0.0 },
        );
        assert_eq!(m.fault_geometry().depth_m, depth);
    }
}

#[test]
fn arcs_and_inside_outside_at_hand_worked_angles() {
    // (kind, radius the arc is measured on, mm).
    for (kind, radius_mm) in [
        (Some(Family::Outer), 120.0),
        (Some(Family::Inner), 65.0),
        (Some(Family::Roller), 13.25),
    ] {
        let m = model(
            kind,
            Variant::Paper,
            SpeedProfile::Constant { speed_rpm: 0.0 },
        );
        let g = m.fault_geometry();
        let half = (0.5f64 / radius_mm).asin();
        assert!((g.arc_rad - 2.0 * half).abs() < 1e-15, "{kind:?}");
        // Just inside and just outside the half arc (±1 %).
        assert_eq!(g.depth_at(0.99 * half), g.depth_m, "{kind:?}");
        assert_eq!(g.depth_at(-0.99 * half), g.depth_m, "{kind:?}");
        assert_eq!(g.depth_at(1.01 * half), 0.0, "{kind:?}");
        assert_eq!(g.depth_at(PI), 0.0, "{kind:?}");
    }
    // The outer arc of 1 mm at R = 120 mm: 2·asin(1/240) = 8.3334e-3 rad.
    let m = model(
        Some(Family::Outer),
        Variant::Paper,
        SpeedProfile::Constant { speed_rpm: 0.0 },
    );
    assert!((m.fault_geometry().arc_rad - 8.33336e-3).abs() < 1e-8);
}

/// At each passage the named roller, and only it, is over the fault; a
/// quarter pitch later no roller is.
#[test]
fn rhs_applies_the_depth_exactly_at_the_passages() {
    let speed = SpeedProfile::Eq25(Eq25::new(Eq25Variant::Literal));
    let cases = [
        (Some(Family::Outer), Variant::Paper),
        (Some(Family::Outer), Variant::Consistent),
        (Some(Family::Inner), Variant::Paper),
        (Some(Family::Inner), Variant::Consistent),
    ];
    for (kind, variant) in cases {
        let m = model(kind, variant, speed.clone());
        let y = [0.0; 24];
        let events = m.fault_passages(2.0, 2.2);
        // ≥ 1280 rpm · BPFO (≥ 7.08) over 0.2 s: at least 30 passages.
        assert!(events.len() >= 30, "{kind:?} {variant:?}: {}", events.len());
        for e in &events {
            let c = m.contacts(e.time_s, &y, Side::Right);
            for i in 0..c.count {
                let expected = if i + 1 == e.roller {
                    m.fault_geometry().depth_m
                } else {
                    0.0
                };
                assert_eq!(
                    c.fault_depth_m[i],
                    expected,
                    "{kind:?} {variant:?} roller {}",
                    i + 1
                );
            }
            // The other bearing is healthy.
            let other = m.contacts(e.time_s, &y, Side::Left);
            assert!(other.fault_depth_m.iter().all(|&d| d == 0.0));
        }
        // Half-way between two passages nobody is over the fault.
        for w in events.windows(2) {
            let mid = 0.5 * (w[0].time_s + w[1].time_s);
            let c = m.contacts(mid, &y, Side::Right);
            assert!(
                c.fault_depth_m.iter().all(|&d| d == 0.0),
                "{kind:?} {variant:?}"
            );
        }
    }
}

#[test]
fn roller_defect_meets_both_races_once_per_spin() {
    let speed = SpeedProfile::Constant { speed_rpm: 1200.0 };
    for variant in Variant::BOTH {
        let m = model(Some(Family::Roller), variant, speed.clone());
        let bsf = m.params().geometry.orders().bsf;
        let events = m.fault_passages(0.0, 0.5);
        let f_shaft_hz = 20.0;
        // Alternating inner/outer race contacts, 1/(2·BSF·f) apart, all roller 1.
        for w in events.windows(2) {
            assert!((w[1].time_s - w[0].time_s - 1.0 / (2.0 * bsf * f_shaft_hz)).abs() < 1e-9);
            assert_ne!(w[0].contact, w[1].contact);
        }
        assert!(events.iter().all(|e| e.roller == 1));
        assert_eq!(events[0].contact, PassageContact::InnerRace);
        let y = [0.0; 24];
        for e in &events {
            let c = m.contacts(e.time_s, &y, Side::Right);
            assert_eq!(
                c.fault_depth_m[0],
                m.fault_geometry().depth_m,
                "{variant:?}"
            );
            assert!(c.fault_depth_m[1..].iter().all(|&d| d == 0.0));
            if variant == Variant::Paper && e.contact == PassageContact::OuterRace {
                // The paper's rule uses roller 1's position: it is at the bottom.
                let theta = c.angle_rad[0].rem_euclid(TAU);
                assert!((theta - LOAD_ZONE_CENTRE_RAD).abs() < PASSAGE_ANGLE_TOL_RAD);
            }
        }
    }
}

/// Passage spacing at constant speed: BPFO, BPFI (both readings) per shaft rev.
#[test]
fn passage_rates_are_the_characteristic_orders() {
    let speed = SpeedProfile::Constant { speed_rpm: 600.0 };
    let f_shaft_hz = 10.0;
    for (kind, variant) in [
        (Some(Family::Outer), Variant::Paper),
        (Some(Family::Inner), Variant::Paper),
        (Some(Family::Inner), Variant::Consistent),
    ] {
        let m = model(kind, variant, speed.clone());
        let o = m.params().geometry.orders();
        let order = if kind == Some(Family::Outer) {
            o.bpfo
        } else {
            o.bpfi
        };
        let events = m.fault_passages(0.0, 1.0);
        // A 1 s span holds ⌊rate⌋ or ⌈rate⌉ events, depending on the phase.
        let rate = order * f_shaft_hz;
        assert!(
            (events.len() as f64 - rate).abs() < 1.0,
            "{kind:?} {variant:?}: {}",
            events.len()
        );
        for w in events.windows(2) {
            assert!((w[1].time_s - w[0].time_s - 1.0 / (order * f_shaft_hz)).abs() < 1e-9);
        }
        // Consecutive passages are by consecutive rollers.
        let n0 = m.params().geometry.rollers;
        for w in events.windows(2) {
            let step = (w[1].roller + n0 - w[0].roller) % n0;
            assert!(step == 1 || step == n0 - 1, "{kind:?} {variant:?}: {step}");
        }
    }
}

/// Under Eq. 25 the bisected times satisfy the event equation k·φ(t) = target.
#[test]
fn passages_solve_the_angle_equation_under_variable_speed() {
    let speed = SpeedProfile::Eq25(Eq25::new(Eq25Variant::Literal));
    let m = model(Some(Family::Outer), Variant::Paper, speed.clone());
    let ftf = m.params().geometry.orders().ftf;
    let events = m.fault_passages(0.0, 7.5);
    let bpfo = m.params().geometry.orders().bpfo;
    let revolutions = speed.revolutions(7.5);
    assert!((events.len() as f64 - bpfo * revolutions).abs() <= 1.0);
    for e in &events {
        let cage = ftf * e.shaft_angle_rad;
        let roller_angle = cage + TAU * (e.roller - 1) as f64 / 17.0;
        let miss = (roller_angle - LOAD_ZONE_CENTRE_RAD).rem_euclid(TAU);
        let miss = miss.min(TAU - miss);
        assert!(miss < PASSAGE_ANGLE_TOL_RAD, "{e:?}: {miss}");
    }
    assert!(events.windows(2).all(|w| w[1].time_s > w[0].time_s));
    // Nothing turns before 0.2 s.
    assert!(events[0].time_s > 0.2);
}

/// Relative agreement of Σ P_i (cos θ_i, sin θ_i), summed here roller by
/// roller, with the resultant the roller loop sums in its lane order: the
/// two orders of ≤ 17 same-signed terms differ by a few ulp.
const SUM_ORDER_REL_TOL: f64 = 1e-13;

/// The per-roller diagnostics are the contact the right-hand side
/// integrates: the resultant is its force bit for bit (read back from the
/// outer ring's horizontal acceleration at zero outer-ring position and
/// velocity, where Eq. 2 leaves only F_x·cos(α + β)/m2), and the roller
/// loads add up to it.
#[test]
fn contacts_are_the_forces_the_right_hand_side_integrates() {
    let speed = SpeedProfile::Eq25(Eq25::new(Eq25Variant::Literal));
    for variant in Variant::BOTH {
        for kind in [
            Some(Family::Outer),
            Some(Family::Inner),
            Some(Family::Roller),
        ] {
            let m = model(kind, variant, speed.clone());
            let (_, cos_outer) = m.contact_projections();
            let inv_m2 = 1.0 / m.params().rings.outer_ring_mass_kg;
            let mut y = m.equilibrium(2.0).unwrap();
            // Outer rings at rest at the origin, the same approaches.
            for side in [Side::Right, Side::Left] {
                let d = side.dofs();
                for (inner, outer) in [(d.inner_x, d.outer_x), (d.inner_y, d.outer_y)] {
                    y[inner.position()] -= y[outer.position()];
                    y[outer.position()] = 0.0;
                }
            }
            let mut dydt = [0.0; 24];
            let mut loaded = 0;
            for k in 0..2000 {
                let t_s = 2.0 + 1e-5 * k as f64;
                m.rhs(t_s, &y, &mut dydt);
                for side in [Side::Right, Side::Left] {
                    let c = m.contacts(t_s, &y, side);
                    let what = format!("{variant:?} {kind:?} {side:?} t = {t_s}");
                    let want = dydt[side.dofs().outer_x.velocity()];
                    assert_eq!(
                        ((c.force_x_n * cos_outer) * inv_m2).to_bits(),
                        want.to_bits(),
                        "{what}"
                    );
                    let (mut fx, mut fy) = (0.0, 0.0);
                    for i in 0..c.count {
                        fx += c.load_n[i] * c.angle_rad[i].cos();
                        fy += c.load_n[i] * c.angle_rad[i].sin();
                    }
                    let scale = c.force_x_n.hypot(c.force_y_n);
                    assert!(
                        (fx - c.force_x_n).abs() <= SUM_ORDER_REL_TOL * scale
                            && (fy - c.force_y_n).abs() <= SUM_ORDER_REL_TOL * scale,
                        "{what}: ({fx}, {fy}) vs ({}, {})",
                        c.force_x_n,
                        c.force_y_n
                    );
                    loaded += c.loaded_rollers();
                }
            }
            assert!(loaded > 0, "{variant:?} {kind:?}: no roller loaded");
        }
    }
}
