//! The model's fault edges as the solver sees them
//! ([`OdeSystem::piece`]): the label changes exactly where the contact
//! force jumps, for every fault kind under both variants, so a step the
//! solver ends on a switch never holds part of the other side; and no step
//! is long enough to hold a whole passage over the fault.

use crate::common::eq25_model;
use axlebox::bearing::Family;
use axlebox::model::{BearingModel, Side, Variant, STATE_LEN};
use axlebox::model::{Fault, ModelParams};
use axlebox::simulation::{default_integrator, DEFAULT_DOPRI_MAX_STEP_S};
use axlebox::solver::{integrate_sampled, Method, OdeSystem};
use axlebox::speed::{Eq25, Eq25Variant, SpeedProfile};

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
        assert!(!eq25_model(variant, None, Side::Right).has_switches());
        for kind in [
            Some(Family::Outer),
            Some(Family::Inner),
            Some(Family::Roller),
        ] {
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
        for kind in [
            Some(Family::Outer),
            Some(Family::Inner),
            Some(Family::Roller),
        ] {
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

/// How far a step's length t_b − t_a can sit from the step asked for, s:
/// an ulp of t near 3 s is 4.4e-16 s.
const STEP_ROUNDING_S: f64 = 1e-15;

/// The longest accepted step of `span_s` (start, length) of an Eq. 25 run
/// with a `fault` of size `size_m` on the right bearing, integrated by
/// `method` and sampled at 51.2 kHz, and the model's shortest piece over
/// it, s.
fn longest_step_and_shortest_piece_s(
    fault: Option<Family>,
    size_m: f64,
    method: Method,
    (t0_s, duration_s): (f64, f64),
) -> (f64, f64) {
    let fault = match fault {
        None => Fault::healthy(),
        kind => Fault::new(kind, size_m),
    };
    let model = BearingModel::new(
        ModelParams::crh_axlebox(),
        fault,
        Variant::Paper,
        SpeedProfile::Eq25(Eq25::new(Eq25Variant::Literal)),
    )
    .expect("model");
    let y0 = model.equilibrium(t0_s).expect("equilibrium");
    let fs_hz = 51_200.0;
    let n = (duration_s * fs_hz) as usize;
    let stats = integrate_sampled(&model, &method, y0, t0_s, fs_hz, n, |_| Ok::<_, ()>(()))
        .expect("integrates");
    let t1_s = t0_s + (n - 1) as f64 / fs_hz;
    (stats.max_step_s, model.shortest_piece_s(t0_s, t1_s))
}

#[test]
fn no_step_is_longer_than_the_shortest_fault_passage() {
    // Around the 2000 rpm peak of Eq. 25 (t = 3 s): a roller is over a
    // 0.2 mm outer fault for 19.1 µs, less than the cases' 20 µs cap, and
    // over a 0.2 mm inner fault for 25.2 µs.
    let around_peak = (2.95, 0.1);
    let (longest, piece) = longest_step_and_shortest_piece_s(
        Some(Family::Outer),
        2e-4,
        default_integrator(),
        around_peak,
    );
    assert!((piece - 19.107e-6).abs() < 1e-9, "{piece}");
    assert!(longest < piece, "{longest} s against {piece} s");
    // The cap is what held it (0.9 of the passage; a step is t_b − t_a,
    // exact to an ulp of t).
    assert!(
        (longest - 0.9 * piece).abs() < 1e-15,
        "{longest} s against {piece} s"
    );
    // With no cap at all, the passage alone bounds the step.
    let (longest, piece) = longest_step_and_shortest_piece_s(
        Some(Family::Inner),
        2e-4,
        Method::dormand_prince(3e-4, 1e-12),
        around_peak,
    );
    assert!((piece - 25.177e-6).abs() < 1e-9, "{piece}");
    assert!(longest < piece, "{longest} s against {piece} s");
    // A longer passage (1 mm: 95.5 µs) leaves the cases' cap in force, and
    // a healthy bearing has no pieces.
    let (longest, piece) = longest_step_and_shortest_piece_s(
        Some(Family::Outer),
        1e-3,
        default_integrator(),
        around_peak,
    );
    assert!((piece - 95.53e-6).abs() < 1e-8, "{piece}");
    assert!(
        longest <= DEFAULT_DOPRI_MAX_STEP_S + STEP_ROUNDING_S,
        "{longest}"
    );
    let (_, piece) =
        longest_step_and_shortest_piece_s(None, 1e-3, default_integrator(), around_peak);
    assert_eq!(piece, f64::INFINITY);
}
