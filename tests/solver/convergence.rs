//! Order of convergence against closed-form solutions.

use crate::common::{fitted_order, max_abs_diff, sci, Damped, Forced};
use axlebox::solver::{dopri5_step, integrate_sampled, Method, OdeSystem, Stats};

/// Allowed distance of a fitted order from the theoretical one. The step
/// ranges below keep ωh in the asymptotic regime (ωh ≤ 0.3) and errors far
/// above round-off, where the leading error term dominates to within a few
/// percent; 0.15 admits that and still tells order 4 from 3 or 5.
const ORDER_TOL: f64 = 0.15;

/// Natural frequency of both test oscillators, rad/s (10 Hz).
const OMEGA_RAD_S: f64 = std::f64::consts::TAU * 10.0;
const DAMPED: Damped = Damped {
    omega_rad_s: OMEGA_RAD_S,
    zeta: 0.05,
};
const FORCED: Forced = Forced {
    omega_rad_s: OMEGA_RAD_S,
    drive_rad_s: std::f64::consts::TAU * 13.0,
};
const Y0: [f64; 2] = [1.0, 0.0];
/// Span of the convergence runs, s: ten periods of the 10 Hz oscillator.
const SPAN_S: f64 = 1.0;

/// Output rate of the convergence runs, Hz: 100 samples over the span.
/// Errors are the worst over all samples: an error measured at one instant
/// of an oscillation can pass near zero by phase and fake the order.
const FS_HZ: f64 = 100.0;

/// Worst scaled error max(|Δx|, |Δv|/ω) over the samples t = 0, 1/FS_HZ, …, SPAN_S, and the stats.
fn worst_error<S: OdeSystem<2>>(
    system: &S,
    exact: impl Fn(f64) -> [f64; 2],
    method: &Method,
) -> (f64, Stats) {
    let mut worst = 0.0f64;
    let n = (SPAN_S * FS_HZ) as usize + 1;
    let stats = integrate_sampled(system, method, Y0, 0.0, FS_HZ, n, |s| {
        let e = exact(s.t_s);
        // Scaled so both components count alike: |Δx| and |Δv|/ω.
        worst = worst.max(
            (s.y[0] - e[0])
                .abs()
                .max((s.y[1] - e[1]).abs() / OMEGA_RAD_S),
        );
        Ok::<(), ()>(())
    })
    .expect("integration");
    (worst, stats)
}

fn rk4_order<S: OdeSystem<2>>(system: &S, exact: impl Fn(f64) -> [f64; 2]) -> f64 {
    let steps = [200u32, 400, 800, 1600];
    let h: Vec<f64> = steps.iter().map(|n| SPAN_S / *n as f64).collect();
    let err: Vec<f64> = h
        .iter()
        .map(|h| worst_error(system, &exact, &Method::rk4(*h)).0)
        .collect();
    for w in err.windows(2) {
        println!("rk4 error ratio on halving h: {:.3}", w[0] / w[1]);
    }
    fitted_order(&h, &err)
}

#[test]
fn rk4_converges_at_order_four_on_damped_oscillator() {
    let order = rk4_order(&DAMPED, |t| DAMPED.exact(Y0, t));
    println!("rk4 damped observed order {order:.4}");
    assert!((order - 4.0).abs() < ORDER_TOL, "order {order}");
}

#[test]
fn rk4_converges_at_order_four_on_forced_oscillator() {
    let order = rk4_order(&FORCED, |t| FORCED.exact(Y0, t));
    println!("rk4 forced observed order {order:.4}");
    assert!((order - 4.0).abs() < ORDER_TOL, "order {order}");
}

/// Fixed-step DOPRI5 (the 5th-order solution, FSAL reused) over the span:
/// worst error over all step ends.
fn dopri_fixed<S: OdeSystem<2>>(system: &S, exact: impl Fn(f64) -> [f64; 2], n_steps: u32) -> f64 {
    let h = SPAN_S / n_steps as f64;
    let mut y = Y0;
    let mut k1 = [0.0; 2];
    system.rhs(0.0, &y, &mut k1);
    let mut worst = 0.0f64;
    for j in 0..n_steps {
        let step = dopri5_step(system, j as f64 * h, h, &y, &k1);
        y = step.y;
        k1 = step.k[6];
        worst = worst.max(max_abs_diff(&y, &exact((j + 1) as f64 * h)));
    }
    worst
}

#[test]
fn dopri5_fixed_step_converges_at_order_five() {
    let steps = [300u32, 600, 1200, 2400];
    let h: Vec<f64> = steps.iter().map(|n| SPAN_S / *n as f64).collect();
    let runs: [(&str, &dyn Fn(u32) -> f64); 2] = [
        ("damped", &|n| {
            dopri_fixed(&DAMPED, |t| DAMPED.exact(Y0, t), n)
        }),
        ("forced", &|n| {
            dopri_fixed(&FORCED, |t| FORCED.exact(Y0, t), n)
        }),
    ];
    for (name, run) in runs {
        let err: Vec<f64> = steps.iter().map(|n| run(*n)).collect();
        let order = fitted_order(&h, &err);
        println!(
            "dopri5 fixed {name}: errors {}, order {order:.4}",
            sci(&err)
        );
        assert!((order - 5.0).abs() < ORDER_TOL, "{name}: order {order}");
    }
}

/// Error of one DOPRI5 step from the exact state at `t0`, in the scaled norm
/// max(|Δx|, |Δv|/ω): at fraction `theta` via the dense output, or at the
/// step end (`None`).
fn one_step_error<S: OdeSystem<2>>(
    system: &S,
    exact: impl Fn(f64) -> [f64; 2],
    omega_rad_s: f64,
    t0: f64,
    h: f64,
    theta: Option<f64>,
) -> f64 {
    let y_start = exact(t0);
    let mut k1 = [0.0; 2];
    system.rhs(t0, &y_start, &mut k1);
    let step = dopri5_step(system, t0, h, &y_start, &k1);
    let (y, t) = match theta {
        Some(theta) => {
            let mut y = [0.0; 2];
            step.dense.eval(theta, &mut y);
            (y, t0 + theta * h)
        }
        None => (step.y, t0 + h),
    };
    let e = exact(t);
    (y[0] - e[0]).abs().max((y[1] - e[1]).abs() / omega_rad_s)
}

#[test]
fn dopri5_dense_output_is_fourth_order_inside_a_step() {
    // One step from the exact state: the dense output's local error is
    // O(h⁵) (a 4th-order extension, local order 5), the step end's O(h⁶).
    // ωh from 0.25 down to 0.03.
    let h = [0.004, 0.002, 0.001, 0.0005];
    let t0 = 0.3;
    let damped = |t| DAMPED.exact(Y0, t);
    let forced = |t| FORCED.exact(Y0, t);
    let w = OMEGA_RAD_S;
    for theta in [0.3, 0.5, 0.8] {
        let runs: [(&str, &dyn Fn(f64) -> f64); 2] = [
            ("damped", &|h| {
                one_step_error(&DAMPED, damped, w, t0, h, Some(theta))
            }),
            ("forced", &|h| {
                one_step_error(&FORCED, forced, w, t0, h, Some(theta))
            }),
        ];
        for (name, run) in runs {
            let err: Vec<f64> = h.iter().map(|h| run(*h)).collect();
            let local = fitted_order(&h, &err);
            println!(
                "dense {name} θ = {theta}: errors {}, local order {local:.4}",
                sci(&err)
            );
            assert!(
                (local - 5.0).abs() < ORDER_TOL,
                "{name} θ {theta}: local order {local}"
            );
        }
    }
    // The step end on the homogeneous oscillator, whose one-step error is
    // |R(iωh) − e^{iωh}|·|y| whatever the phase (R the stability polynomial,
    // error term (ωh)⁶/3600). On the forced one the homogeneous and forced
    // error terms partly cancel at some phases, hiding the h⁶ term.
    let err_end: Vec<f64> = h
        .iter()
        .map(|h| one_step_error(&DAMPED, damped, w, t0, *h, None))
        .collect();
    let local = fitted_order(&h, &err_end);
    println!("step end: errors {}, local order {local:.4}", sci(&err_end));
    assert!(
        (local - 6.0).abs() < ORDER_TOL,
        "step end local order {local}"
    );
}

#[test]
fn dopri5_dense_output_endpoints_match_the_step() {
    let y_start = [0.7, -3.0];
    let mut k1 = [0.0; 2];
    FORCED.rhs(0.1, &y_start, &mut k1);
    let step = dopri5_step(&FORCED, 0.1, 0.01, &y_start, &k1);
    let (mut at0, mut at1) = ([0.0; 2], [0.0; 2]);
    step.dense.eval(0.0, &mut at0);
    step.dense.eval(1.0, &mut at1);
    assert_eq!(at0, y_start);
    // r₁ + r₂ = y_a + (y_b − y_a): equal to y_b up to one rounding.
    assert!(max_abs_diff(&at1, &step.y) <= 4.0 * f64::EPSILON * 3.0);
}

/// Allowed distance of the fitted slope of log(error) against log(tolerance)
/// from 1. With local extrapolation the propagated 5th-order solution's
/// error scales as h⁵ while the controller holds the 4th-order estimate
/// (∝ h⁵) at the tolerance, so the global error is proportional to the
/// tolerance (HNW I, Sec. II.4, "tolerance proportionality") — but only
/// roughly, since loose tolerances leave the asymptotic regime; ±0.2 holds
/// that rough proportionality and excludes e.g. the h⁴/h⁵ = tol^(4/5) slope
/// an unextrapolated pair would show only at its lower edge.
const TOL_SLOPE_TOL: f64 = 0.2;
/// Largest worst-case global error (scaled norm) per unit tolerance. The
/// controller bounds the error per step, not the global error, so some
/// excess over the tolerance is expected (observed ≈ 1.8 here over ten
/// periods); 10 allows for that and still fails a controller that does not
/// track the tolerance.
const MAX_ERROR_PER_TOL: f64 = 10.0;

#[test]
fn dopri5_error_follows_tolerance() {
    let tols = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];
    let mut errs = Vec::new();
    for tol in tols {
        let (err, stats) = worst_error(
            &DAMPED,
            |t| DAMPED.exact(Y0, t),
            &Method::dormand_prince(tol, tol),
        );
        println!(
            "tol {tol:.0e}: worst error {err:.3e}, steps {}, rejected {}, evals {}, mean step {:.3e} s",
            stats.steps, stats.rejected, stats.rhs_evals, stats.mean_step_s
        );
        if let Some(prev) = errs.last() {
            assert!(err < *prev, "error did not fall at tol {tol:e}");
        }
        assert!(
            err < MAX_ERROR_PER_TOL * tol,
            "error {err:e} at tol {tol:e}"
        );
        errs.push(err);
    }
    let slope = fitted_order(&tols, &errs);
    println!("slope of log error against log tol: {slope:.3}");
    assert!((slope - 1.0).abs() < TOL_SLOPE_TOL, "slope {slope}");
}
