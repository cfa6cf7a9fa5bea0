//! The sampled driver: sample times, derivatives at samples, interpolation
//! accuracy at output rates not commensurate with the step.

use std::cell::Cell;

use crate::common::{naive_rk4, Forced};
use axlebox::solver::{integrate_sampled, Method, OdeSystem, SolverError, DEFAULT_RK4_STEP_S};

/// A bearing-like band: 1 kHz natural frequency, driven at 1.3 kHz.
const FORCED: Forced = Forced {
    omega_rad_s: std::f64::consts::TAU * 1000.0,
    drive_rad_s: std::f64::consts::TAU * 1300.0,
};
const Y0: [f64; 2] = [1e-6, 0.0];
/// Simulated span, s (50 periods of the 1 kHz mode).
const SPAN_S: f64 = 0.05;

/// Every sample of a run, as owned values.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Owned {
    index: usize,
    t_s: f64,
    y: [f64; 2],
    dydt: [f64; 2],
}

fn run<S: OdeSystem<2>>(
    system: &S,
    method: &Method,
    t0_s: f64,
    fs_hz: f64,
    n: usize,
) -> Vec<Owned> {
    let mut out = Vec::with_capacity(n);
    integrate_sampled(system, method, Y0, t0_s, fs_hz, n, |s| {
        out.push(Owned {
            index: s.index,
            t_s: s.t_s,
            y: *s.y,
            dydt: *s.dydt,
        });
        Ok::<(), ()>(())
    })
    .expect("integration");
    out
}

fn methods() -> [Method; 2] {
    [Method::default(), Method::dormand_prince(1e-9, 1e-15)]
}

#[test]
fn samples_land_exactly_on_k_over_fs_with_rhs_at_the_sample() {
    let t0_s = 0.25;
    for method in methods() {
        for fs_hz in [512_000.0, 51_200.0, 44_100.0, 1_000_000.0] {
            let n = (0.01 * fs_hz) as usize;
            let samples = run(&FORCED, &method, t0_s, fs_hz, n);
            assert_eq!(samples.len(), n);
            for (k, s) in samples.iter().enumerate() {
                assert_eq!(s.index, k);
                assert_eq!(
                    s.t_s,
                    t0_s + k as f64 / fs_hz,
                    "{method:?} fs {fs_hz} k {k}"
                );
                let mut f = [0.0; 2];
                FORCED.rhs(s.t_s, &s.y, &mut f);
                // Bitwise: reused end derivatives are f at exactly this
                // (t, y), interpolated ones are evaluated there.
                assert_eq!(s.dydt, f, "{method:?} fs {fs_hz} k {k}");
            }
        }
    }
}

/// Agreement with the naive Vec-based oracle, relative to the amplitude:
/// the same arithmetic in a different association order, so a few ulps per
/// step accumulated over 25 600 steps.
const ORACLE_TOL: f64 = 1e-10;

#[test]
fn rk4_at_step_rate_matches_naive_oracle() {
    let n_steps = (SPAN_S / DEFAULT_RK4_STEP_S).round() as usize;
    let oracle = naive_rk4(&FORCED, Y0, 0.0, DEFAULT_RK4_STEP_S, n_steps);
    let samples = run(&FORCED, &Method::default(), 0.0, 512_000.0, n_steps + 1);
    let scale = oracle.iter().map(|y| y[0].abs()).fold(0.0, f64::max);
    let worst = samples
        .iter()
        .zip(&oracle)
        .map(|(s, o)| (s.y[0] - o[0]).abs())
        .fold(0.0, f64::max);
    println!("rk4 vs oracle: worst |Δx| / max|x| = {:.3e}", worst / scale);
    assert!(worst <= ORACLE_TOL * scale);
}

/// Worst error against the closed form over all samples, per component.
fn worst_error(samples: &[Owned]) -> [f64; 2] {
    let mut worst = [0.0f64; 2];
    for s in samples {
        let exact = FORCED.exact(Y0, s.t_s);
        for i in 0..2 {
            worst[i] = worst[i].max((s.y[i] - exact[i]).abs());
        }
    }
    worst
}

#[test]
fn hermite_rk4_output_is_as_accurate_as_the_steps() {
    let h = DEFAULT_RK4_STEP_S;
    let at_nodes = worst_error(&run(
        &FORCED,
        &Method::default(),
        0.0,
        512_000.0,
        (SPAN_S * 512_000.0) as usize + 1,
    ));
    // Interpolating noisy nodes: h00 + h01 = 1 carries the node error once;
    // the slope terms (|h10|, |h11| ≤ 4/27·h) carry the derivative error,
    // at most ω times the state error for this system; the interpolant
    // itself adds at most h⁴/384·max|x⁗| (x only; v's own bound is ω× that).
    let w = FORCED.omega_rad_s;
    let margin = 1.0 + 2.0 * 4.0 / 27.0 * h * w;
    let hermite = h.powi(4) / 384.0 * FORCED.max_fourth_derivative(Y0);
    let bound = [
        margin * at_nodes[0].max(at_nodes[1] / w) + hermite,
        margin * at_nodes[1].max(at_nodes[0] * w) + hermite * w * 1.3,
    ];
    for fs_hz in [51_200.0, 44_100.0] {
        let n = (SPAN_S * fs_hz) as usize;
        let worst = worst_error(&run(&FORCED, &Method::default(), 0.0, fs_hz, n));
        println!(
            "fs {fs_hz}: worst error x {:.3e} m (nodes {:.3e}, Hermite bound {hermite:.3e}), v {:.3e} m/s (nodes {:.3e})",
            worst[0], at_nodes[0], worst[1], at_nodes[1]
        );
        assert!(worst[0] <= bound[0], "x: {:e} > {:e}", worst[0], bound[0]);
        assert!(worst[1] <= bound[1], "v: {:e} > {:e}", worst[1], bound[1]);
    }
}

/// Worst DOPRI5 error at the 44.1 kHz samples per unit rtol, relative to
/// the amplitude. Over these 50 periods the oscillator's phase error grows
/// by about one tolerance per period (observed 52–55 × rtol); 100 allows
/// for that linear growth and fails an output that ignores the tolerance.
const DOPRI_ERROR_PER_RTOL: f64 = 100.0;
/// Largest spread of error/rtol across four decades of tolerance. Dense
/// output that added its own error floor would break proportionality at
/// tight tolerances; observed spread 1.06.
const DOPRI_PROPORTIONALITY_SPREAD: f64 = 2.0;

#[test]
fn dopri5_dense_samples_match_closed_form() {
    let fs_hz = 44_100.0;
    let mut ratios = Vec::new();
    for rtol in [1e-6, 1e-8, 1e-10] {
        // atol far below the 1 µm amplitude: the relative tolerance rules.
        let method = Method::dormand_prince(rtol, 1e-6 * rtol);
        let samples = run(&FORCED, &method, 0.0, fs_hz, (SPAN_S * fs_hz) as usize);
        let worst = worst_error(&samples)[0];
        let amp = samples.iter().map(|s| s.y[0].abs()).fold(0.0, f64::max);
        let ratio = worst / amp / rtol;
        println!(
            "dopri5 rtol {rtol:e}, 44.1 kHz: worst |Δx| / max|x| = {:.3e} = {ratio:.1} rtol",
            worst / amp
        );
        assert!(ratio <= DOPRI_ERROR_PER_RTOL, "rtol {rtol:e}: {ratio} rtol");
        ratios.push(ratio);
    }
    let spread = ratios.iter().cloned().fold(0.0, f64::max)
        / ratios.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(spread <= DOPRI_PROPORTIONALITY_SPREAD, "spread {spread}");
}

/// Records the latest time `rhs` was called at.
struct Watched {
    inner: Forced,
    latest_t_s: Cell<f64>,
}

impl OdeSystem<2> for Watched {
    fn rhs(&self, t_s: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        self.latest_t_s.set(self.latest_t_s.get().max(t_s));
        self.inner.rhs(t_s, y, dydt);
    }
}

#[test]
fn rhs_is_never_called_beyond_the_last_sample() {
    for method in methods() {
        let sys = Watched {
            inner: FORCED,
            latest_t_s: Cell::new(f64::NEG_INFINITY),
        };
        // 441 samples at 44.1 kHz end at 0.01 s − 1/44100: not on the grid.
        let fs_hz = 44_100.0;
        let n = 441;
        let samples = run(&sys, &method, 0.0, fs_hz, n);
        let t_last = samples.last().unwrap().t_s;
        assert_eq!(sys.latest_t_s.get(), t_last, "{method:?}");
    }
}

#[test]
fn zero_and_one_samples() {
    let calls = Cell::new(0);
    let stats = integrate_sampled(&FORCED, &Method::default(), Y0, 0.0, 1.0, 0, |_| {
        calls.set(calls.get() + 1);
        Ok::<(), ()>(())
    })
    .unwrap();
    assert_eq!((calls.get(), stats.steps, stats.rhs_evals), (0, 0, 0));
    let one = run(&FORCED, &Method::default(), 2.0, 10.0, 1);
    let mut f = [0.0; 2];
    FORCED.rhs(2.0, &Y0, &mut f);
    assert_eq!(
        one,
        vec![Owned {
            index: 0,
            t_s: 2.0,
            y: Y0,
            dydt: f
        }]
    );
}

#[test]
fn rk4_stats_count_steps_and_evaluations() {
    let n = 513; // 0 … 1 ms at 512 kHz: 512 steps
    let stats = integrate_sampled(&FORCED, &Method::default(), Y0, 0.0, 512_000.0, n, |_| {
        Ok::<(), ()>(())
    })
    .unwrap();
    assert_eq!(stats.steps, 512);
    assert_eq!(stats.rejected, 0);
    // f(t0) once, then 4 per step (k2, k3, k4 and the end derivative, which
    // is both the sample's dydt and the next k1): nothing per sample.
    assert_eq!(stats.rhs_evals, 1 + 4 * 512);
    let rel = |a: f64| (a / DEFAULT_RK4_STEP_S - 1.0).abs();
    assert!(rel(stats.min_step_s) < 1e-6 && rel(stats.max_step_s) < 1e-6);
    assert!(rel(stats.mean_step_s) < 1e-9);
}

#[test]
fn sink_errors_stop_the_run_and_propagate() {
    let calls = Cell::new(0);
    let err = integrate_sampled(&FORCED, &Method::default(), Y0, 0.0, 1000.0, 100, |s| {
        calls.set(calls.get() + 1);
        if s.index == 3 {
            Err(format!("disk full at sample {}", s.index))
        } else {
            Ok(())
        }
    })
    .unwrap_err();
    assert_eq!(calls.get(), 4);
    match &err {
        SolverError::Sink(msg) => assert_eq!(msg, "disk full at sample 3"),
        other => panic!("expected Sink, got {other:?}"),
    }
    assert_eq!(err.to_string(), "sample sink: disk full at sample 3");
}

#[test]
fn bad_parameters_are_typed_errors_naming_the_field() {
    let field = |method: Method, fs_hz: f64| -> &'static str {
        match integrate_sampled(&FORCED, &method, Y0, 0.0, fs_hz, 10, |_| Ok::<(), ()>(())) {
            Err(SolverError::Invalid { field, .. }) => field,
            other => panic!("expected Invalid, got {other:?}"),
        }
    };
    assert_eq!(field(Method::default(), 0.0), "fs_hz");
    assert_eq!(field(Method::default(), f64::NAN), "fs_hz");
    assert_eq!(field(Method::rk4(-1e-6), 1e3), "step_s");
    assert_eq!(field(Method::dormand_prince(0.0, 1e-9), 1e3), "rtol");
    assert_eq!(field(Method::dormand_prince(1e-6, 0.0), 1e3), "atol");
    let wrong_len = Method::DormandPrince {
        rtol: 1e-6,
        atol: axlebox::solver::Atol::PerComponent(vec![1e-9; 3]),
        max_step_s: 1.0,
        initial_step_s: None,
        min_step_s: 0.0,
        runaway_bound: 1e6,
    };
    assert_eq!(field(wrong_len, 1e3), "atol");
    let bad_bound = Method::Rk4 {
        step_s: 1e-6,
        runaway_bound: 0.0,
    };
    assert_eq!(field(bad_bound, 1e3), "runaway_bound");
}
