//! The model's fault edges as the solver sees them
//! ([`OdeSystem::piece`]): the label changes exactly where the contact
//! force jumps, for every fault kind under both variants, so a step the
//! solver ends on a switch never holds part of the other side; and no step
//! is long enough to hold a whole passage over the fault.

mod model_support;

use axlebox::model::{BearingModel, FaultKind, Side, Variant, STATE_LEN};
use axlebox::simulation::{
    default_integrator, Simulation, SimulationSpec, DEFAULT_DOPRI_MAX_STEP_S,
};
use axlebox::solver::{Method, OdeSystem};
use axlebox::speed::SpeedSpec;
use model_support::eq25_model;

/// Inner ring pushed down onto the outer ring by this much, m: deeper than
/// a 1 mm fault's 11 µm drop, so a roller in the lower half stays in
/// contact over the fault and its load changes there rather than vanishing
/// in both pieces.
const PRESS_M: f64 = 5e-5;

/// Scan step, s: well under the ≥ 19 µs a roller takes to cross a 0.2 mm
/// outer fault at 2000 rpm, so no edge pair hides between two probes.
const SCAN_STEP_S: f64 = 1e-6;

/// Edges examined per fault.
const EDGES: usize = 12;
/// Longest scan for them, s: a roller meets a fault edge every few
/// milliseconds at ~1000 rpm, so a second holds hundreds.
const SCAN_SPAN_S: f64 = 1.0;

/// Smallest jump of the right outer ring's vertical acceleration that
/// counts as a fault edge's, m/s²: a roller's load changing by the drop's
/// share (thousands of m/s² here); the continuous part changes by far less
/// than 1e-6 of it between adjacent doubles of t.
const EDGE_JUMP_M_S2: f64 = 1.0;
/// Largest change of that acceleration between two adjacent doubles of t on
/// the same side of an edge, as a fraction of the edge's jump.
const SMOOTH_FRACTION: f64 = 1e-6;

/// Adjacent doubles (lo, hi) with piece(lo) = piece(`t_a`) ≠ piece(hi).
fn bracket(m: &BearingModel, t_a: f64, t_b: f64) -> (f64, f64) {
    let p = m.piece(t_a);
    let (mut lo, mut hi) = (t_a, t_b);
    loop {
        let mid = lo + 0.5 * (hi - lo);
        // Adjacent doubles: the midpoint rounds onto one of them.
        if mid <= lo || mid >= hi {
            return (lo, hi);
        }
        if m.piece(mid) == p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
}

#[test]
fn only_a_faulty_bearing_has_switches() {
    for variant in Variant::BOTH {
        assert!(!eq25_model(variant, FaultKind::None, Side::Right).has_switches());
        for kind in [FaultKind::Outer, FaultKind::Inner, FaultKind::Roller] {
            assert!(
                eq25_model(variant, kind, Side::Right).has_switches(),
                "{kind:?}"
            );
        }
    }
}

#[test]
fn the_piece_changes_exactly_where_the_contact_force_jumps() {
    let a_y = Side::Right.dofs().outer_y.velocity();
    for variant in Variant::BOTH {
        for kind in [FaultKind::Outer, FaultKind::Inner, FaultKind::Roller] {
            let m = eq25_model(variant, kind, Side::Right);
            // 2 s into Eq. 25: the shaft turns at ~1000 rpm.
            let t0_s = 2.0;
            let mut y = m.equilibrium(t0_s).expect("equilibrium");
            y[Side::Right.dofs().inner_y.position()] -= PRESS_M;
            let accel = |t_s: f64| {
                let mut dydt = [0.0; STATE_LEN];
                m.rhs(t_s, &y, &mut dydt);
                dydt[a_y]
            };
            let (mut t, mut found, mut jumps) = (t0_s, 0, 0);
            while found < EDGES {
                assert!(
                    t < t0_s + SCAN_SPAN_S,
                    "{variant:?} {kind:?}: too few edges"
                );
                let next = t + SCAN_STEP_S;
                if m.piece(next) != m.piece(t) {
                    let (lo, hi) = bracket(&m, t, next);
                    assert_eq!(lo.next_up(), hi);
                    let before = (accel(lo) - accel(lo.next_down())).abs();
                    let jump = (accel(hi) - accel(lo)).abs();
                    let after = (accel(hi.next_up()) - accel(hi)).abs();
                    // A label one double off the force would put the jump
                    // before or after the bracket.
                    if before.max(jump).max(after) >= EDGE_JUMP_M_S2 {
                        jumps += 1;
                        assert!(
                            before <= SMOOTH_FRACTION * jump && after <= SMOOTH_FRACTION * jump,
                            "{variant:?} {kind:?} at {lo} s: jump {jump:e}, \
                             before {before:e}, after {after:e}"
                        );
                    }
                    found += 1;
                }
                t = next;
            }
            assert!(jumps > 0, "{variant:?} {kind:?}: no edge moved the force");
            println!("{variant:?} {kind:?}: {jumps} of {EDGES} edges moved the force");
        }
    }
}

/// Dormand–Prince's step cap of a 7.5 s Eq. 25 run (2000 rpm at most) of
/// `fault` with `width_mm`, as the simulation runs it.
fn effective_cap_s(fault: FaultKind, width_mm: f64, method: Method) -> Option<f64> {
    let spec = SimulationSpec {
        bearing: "crh-axlebox".into(),
        variant: Variant::Paper,
        fault,
        fault_size_mm: width_mm,
        fault_bearing: Side::Right,
        fault_angle_deg: None,
        speed: SpeedSpec::Eq25,
        duration_s: 7.5,
        fs_hz: 51_200.0,
        integrator: method,
        noise: None,
        seed: 0,
    };
    match Simulation::new(&spec).expect("spec").spec().integrator {
        Method::DormandPrince { max_step_s, .. } => Some(max_step_s),
        Method::Rk4 { .. } => None,
    }
}

#[test]
fn the_step_cap_stays_under_the_shortest_fault_passage() {
    let cases_cap_s = DEFAULT_DOPRI_MAX_STEP_S;
    // 0.2 mm outer fault at 2000 rpm: a roller is over it for 19.1 µs, less
    // than the cases' 20 µs cap, which is lowered to 0.9 of it.
    let cap = effective_cap_s(FaultKind::Outer, 0.2, default_integrator()).unwrap();
    assert!((cap - 0.9 * 19.107e-6).abs() < 1e-9, "{cap}");
    // Longer passages (1 mm: 95.5 µs) and a healthy bearing keep the cap,
    // and so does an explicit cap already under the passage.
    let kept = effective_cap_s(FaultKind::Outer, 1.0, default_integrator()).unwrap();
    assert_eq!(kept, cases_cap_s);
    let healthy = effective_cap_s(FaultKind::None, 1.0, default_integrator()).unwrap();
    assert_eq!(healthy, cases_cap_s);
    let mut tight = default_integrator();
    if let Method::DormandPrince { max_step_s, .. } = &mut tight {
        *max_step_s = 5e-6;
    }
    assert_eq!(effective_cap_s(FaultKind::Outer, 0.2, tight), Some(5e-6));
    // With no cap at all, the passage sets it.
    let uncapped = effective_cap_s(FaultKind::Inner, 0.2, Method::dormand_prince(1e-4, 1e-12));
    assert!(
        (uncapped.unwrap() - 0.9 * 25.177e-6).abs() < 1e-9,
        "{uncapped:?}"
    );
    // RK4 does not look for edges; its method is left alone.
    assert_eq!(
        effective_cap_s(FaultKind::Outer, 0.2, Method::default()),
        None
    );
}
