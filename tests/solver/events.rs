//! Non-smooth systems (contact switching, a forcing edge), divergence and
//! step-size underflow, and the case-file form of [`Method`].

use std::f64::consts::{PI, TAU};

use axlebox::solver::{
    integrate_sampled, Atol, Method, OdeSystem, SolverError, Stats, DEFAULT_RK4_STEP_S,
};

/// Oscillator with a one-sided contact spring that engages for x < 0:
/// ẍ = −ω₁² x for x ≥ 0 and −ω₂² x for x < 0 (ω₂ = 10 ω₁: a contact 99×
/// stiffer than the free spring, like a roller meeting a race).
struct OneSided {
    free_rad_s: f64,
    contact_rad_s: f64,
}

impl OdeSystem<2> for OneSided {
    fn rhs(&self, _t_s: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        let w = if y[0] < 0.0 {
            self.contact_rad_s
        } else {
            self.free_rad_s
        };
        dydt[0] = y[1];
        dydt[1] = -w * w * y[0];
    }
}

impl OneSided {
    /// Exact state from x = `amp`, ẋ = 0 at t = 0: quarter-period free,
    /// then alternating contact half-waves (π/ω₂) and free half-waves (π/ω₁),
    /// energy conserved across each switch.
    fn exact(&self, amp: f64, t_s: f64) -> [f64; 2] {
        let (w1, w2) = (self.free_rad_s, self.contact_rad_s);
        let first_switch = PI / (2.0 * w1);
        if t_s < first_switch {
            return [amp * (w1 * t_s).cos(), -amp * w1 * (w1 * t_s).sin()];
        }
        let period = PI / w1 + PI / w2;
        let phase = (t_s - first_switch).rem_euclid(period);
        let speed = amp * w1;
        if phase < PI / w2 {
            [
                -speed / w2 * (w2 * phase).sin(),
                -speed * (w2 * phase).cos(),
            ]
        } else {
            let tau = phase - PI / w2;
            [amp * (w1 * tau).sin(), speed * (w1 * tau).cos()]
        }
    }
}

const CONTACT: OneSided = OneSided {
    free_rad_s: TAU * 100.0,
    contact_rad_s: TAU * 1000.0,
};
/// Initial lift, m (a bearing-clearance scale).
const AMP_M: f64 = 1e-5;

/// Worst scaled error max(|Δx|, |Δv|/ω₂)/amplitude over the samples, and stats.
fn contact_run(method: &Method, fs_hz: f64, span_s: f64) -> (f64, Vec<[f64; 2]>, Stats) {
    let mut worst = 0.0f64;
    let mut states = Vec::new();
    let n = (span_s * fs_hz) as usize + 1;
    let stats = integrate_sampled(&CONTACT, method, [AMP_M, 0.0], 0.0, fs_hz, n, |s| {
        let e = CONTACT.exact(AMP_M, s.t_s);
        let err = (s.y[0] - e[0])
            .abs()
            .max((s.y[1] - e[1]).abs() / CONTACT.contact_rad_s);
        worst = worst.max(err / AMP_M);
        states.push(*s.y);
        Ok::<(), ()>(())
    })
    .expect("integration");
    (worst, states, stats)
}

/// Relative accuracy required of both methods on the contact problem. The
/// force is continuous but its slope jumps at every switch (36 here), where
/// the local error estimate is unreliable: RK4 at 512 kHz stays at ~1e-9 of
/// the amplitude, DOPRI5 at rtol 1e-9 at ~3e-7 (observed). 1e-5 admits both
/// and still fails any mishandled switch, which would cost O(1) in phase.
const CONTACT_TOL: f64 = 1e-5;

#[test]
fn one_sided_contact_rk4_and_dopri_agree_with_closed_form() {
    let span_s = 0.1; // ~18 contact cycles
    let fs_hz = 51_200.0;
    let (rk4_err, rk4_y, rk4_stats) = contact_run(&Method::default(), fs_hz, span_s);
    let dopri = Method::dormand_prince(1e-9, 1e-9 * AMP_M);
    let (dp_err, dp_y, dp_stats) = contact_run(&dopri, fs_hz, span_s);
    println!("rk4: error {rk4_err:.3e} of amplitude, {rk4_stats:?}");
    println!("dopri5: error {dp_err:.3e} of amplitude, {dp_stats:?}");
    assert!(rk4_err < CONTACT_TOL);
    assert!(dp_err < CONTACT_TOL);
    let disagreement = rk4_y
        .iter()
        .zip(&dp_y)
        .map(|(a, b)| (a[0] - b[0]).abs() / AMP_M)
        .fold(0.0, f64::max);
    println!("rk4 vs dopri5: worst |Δx| = {disagreement:.3e} of amplitude");
    assert!(disagreement < 2.0 * CONTACT_TOL);
    // Each switch makes the controller overshoot and retreat.
    assert!(dp_stats.rejected > 0, "{dp_stats:?}");
    assert!(dp_stats.steps < rk4_stats.steps);
}

/// Undamped oscillator hit by a force step at `edge_s` (a fault edge:
/// a depth jumping from 0 to its full value): ẍ + ω² x = a·H(t − t_e).
struct Edge {
    omega_rad_s: f64,
    accel_m_s2: f64,
    edge_s: f64,
}

impl OdeSystem<2> for Edge {
    fn rhs(&self, t_s: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        let push = if t_s >= self.edge_s {
            self.accel_m_s2
        } else {
            0.0
        };
        dydt[0] = y[1];
        dydt[1] = push - self.omega_rad_s.powi(2) * y[0];
    }
}

impl Edge {
    /// Exact state from rest at x = 0.
    fn exact(&self, t_s: f64) -> [f64; 2] {
        if t_s < self.edge_s {
            return [0.0, 0.0];
        }
        let w = self.omega_rad_s;
        let (s, c) = (w * (t_s - self.edge_s)).sin_cos();
        let x_static = self.accel_m_s2 / (w * w);
        [x_static * (1.0 - c), x_static * w * s]
    }
}

/// Margin on RK4's first-order error bound at a force edge (below), for
/// the smooth-part RK4 error (~1e-9 of the amplitude) and sampling.
const EDGE_RK4_MARGIN: f64 = 1.1;
/// Relative accuracy of DOPRI5 on the force-step problem at rtol 1e-9: it
/// shrinks its step onto the edge (to round-off), so the edge costs about
/// one tolerance; 1e-6 leaves three decades for the smooth-part error.
const EDGE_DOPRI_TOL: f64 = 1e-6;

#[test]
fn force_edge_dopri_rejects_and_homes_in_rk4_stays_close() {
    let sys = Edge {
        omega_rad_s: TAU * 1000.0,
        accel_m_s2: 9.81,
        // Off any step grid, like a fault edge met at an arbitrary angle.
        edge_s: 0.003_141_592_7,
    };
    let x_static = sys.accel_m_s2 / sys.omega_rad_s.powi(2);
    let fs_hz = 44_100.0;
    let n = 441; // 10 ms
    let worst = |method: &Method| {
        let mut worst = 0.0f64;
        let stats = integrate_sampled(&sys, method, [0.0, 0.0], 0.0, fs_hz, n, |s| {
            let e = sys.exact(s.t_s);
            worst = worst.max((s.y[0] - e[0]).abs() / x_static);
            Ok::<(), ()>(())
        })
        .expect("integration");
        (worst, stats)
    };
    let (rk4_err, _) = worst(&Method::default());
    let (dp_err, dp_stats) = worst(&Method::dormand_prince(1e-9, 1e-9 * x_static));
    println!("edge: rk4 error {rk4_err:.3e}, dopri5 error {dp_err:.3e} of x_static, {dp_stats:?}");
    // A step straddling the edge at fraction φ sees the force at its
    // later stages only (weights 1/6, 2/3, 1/6 at 0, h/2, h): the impulse is
    // off by a·h·|φ − 1/6| or a·h·|φ − 5/6|, at most a·h/3. That velocity
    // error rings on with amplitude (a·h/3)/ω = (ωh/3)·x_static: RK4 is
    // first order at an edge, as docs/paper-notes.md ("Numerics") says of the fault edge.
    let rk4_bound = EDGE_RK4_MARGIN * sys.omega_rad_s * DEFAULT_RK4_STEP_S / 3.0;
    assert!(rk4_err < rk4_bound, "{rk4_err:e} ≥ {rk4_bound:e}");
    assert!(dp_err < EDGE_DOPRI_TOL);
    assert!(dp_stats.rejected >= 3, "{dp_stats:?}");
    assert!(
        dp_stats.min_step_s < 1e-3 * dp_stats.mean_step_s,
        "{dp_stats:?}"
    );
}

/// ẏ₀ = 0, ẏ₁ = λ y₁: exponential growth in component 1 only.
struct Growth {
    rate_per_s: f64,
}

impl OdeSystem<2> for Growth {
    fn rhs(&self, _t_s: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        dydt[0] = 0.0;
        dydt[1] = self.rate_per_s * y[1];
    }
}

fn diverged_at(err: SolverError<String>) -> (f64, usize, f64) {
    match err {
        SolverError::Diverged {
            time_s,
            component,
            value,
        } => (time_s, component, value),
        other => panic!("expected Diverged, got {other:?}"),
    }
}

#[test]
fn exponential_blow_up_is_caught_within_one_step_of_the_bound_crossing() {
    let sys = Growth { rate_per_s: 50.0 };
    let bound: f64 = 1e6;
    let crossing_s = bound.ln() / sys.rate_per_s;
    let step_s = 1e-3;
    let methods = [
        Method::Rk4 {
            step_s,
            runaway_bound: bound,
        },
        Method::DormandPrince {
            rtol: 1e-8,
            atol: Atol::Scalar(1e-8),
            max_step_s: step_s,
            initial_step_s: None,
            min_step_s: 0.0,
            runaway_bound: bound,
        },
    ];
    for method in methods {
        let err = integrate_sampled(&sys, &method, [1.0, 1.0], 0.0, 100.0, 101, |_| {
            Ok::<(), String>(())
        })
        .unwrap_err();
        let message = err.to_string();
        let (time_s, component, value) = diverged_at(err);
        println!("{method:?}: {message} (exact crossing {crossing_s:.6} s)");
        assert_eq!(component, 1);
        assert!(value > bound);
        // The first step end beyond the crossing: never before it, at most
        // one (max) step after it.
        assert!(
            time_s >= crossing_s && time_s <= crossing_s + step_s,
            "{time_s}"
        );
        assert!(message.contains("t = 0.27"), "{message}");
    }
}

/// ẏ₀ = −1, ẏ₁ = y₀^1.5: a Hertz-like contact law fed a negative
/// deflection yields NaN once y₀ < 0, i.e. after t = 1 s.
struct HertzNaN;

impl OdeSystem<2> for HertzNaN {
    fn rhs(&self, _t_s: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        dydt[0] = -1.0;
        dydt[1] = y[0].powf(1.5);
    }
}

#[test]
fn nan_producing_system_is_reported_at_the_right_time() {
    let step_s = 1e-3;
    for method in [
        Method::rk4(step_s),
        Method::DormandPrince {
            rtol: 1e-6,
            atol: Atol::PerComponent(vec![1e-9, 1e-9]),
            max_step_s: step_s,
            initial_step_s: Some(1e-4),
            min_step_s: 0.0,
            runaway_bound: 1e6,
        },
    ] {
        let err = integrate_sampled(&HertzNaN, &method, [1.0, 0.0], 0.0, 10.0, 21, |_| {
            Ok::<(), String>(())
        })
        .unwrap_err();
        let message = err.to_string();
        let (time_s, component, value) = diverged_at(err);
        println!("{method:?}: {message}");
        assert_eq!(component, 1);
        assert!(value.is_nan());
        // The first step end at or after the onset (1 s), within one step;
        // 1e-9 of a step for the rounding of the node times t0 + j·h.
        assert!(
            time_s >= 1.0 - 1e-12 && time_s <= 1.0 + step_s * (1.0 + 1e-9),
            "{time_s}"
        );
    }
}

#[test]
fn non_finite_initial_state_is_divergence_at_t0() {
    let err = integrate_sampled(
        &HertzNaN,
        &Method::default(),
        [1.0, f64::INFINITY],
        0.5,
        10.0,
        3,
        |_| Ok::<(), String>(()),
    )
    .unwrap_err();
    assert_eq!(diverged_at(err), (0.5, 1, f64::INFINITY));
}

#[test]
fn unreachable_tolerance_is_a_step_underflow_naming_the_time() {
    // A 1 kHz oscillator cannot be followed to 1e-10 with steps ≥ 0.1 ms.
    let sys = crate::common::Damped {
        omega_rad_s: TAU * 1000.0,
        zeta: 0.0,
    };
    let method = Method::DormandPrince {
        rtol: 1e-10,
        atol: Atol::Scalar(1e-10),
        max_step_s: 1.0,
        initial_step_s: None,
        min_step_s: 1e-3,
        runaway_bound: 1e6,
    };
    let err = integrate_sampled(&sys, &method, [1.0, 0.0], 0.25, 100.0, 10, |_| {
        Ok::<(), String>(())
    })
    .unwrap_err();
    let message = err.to_string();
    println!("{message}");
    match err {
        SolverError::StepUnderflow {
            time_s,
            step_s,
            min_step_s,
        } => {
            assert_eq!(time_s, 0.25);
            assert!(step_s < min_step_s && min_step_s == 1e-3);
        }
        other => panic!("expected StepUnderflow, got {other:?}"),
    }
    assert!(message.contains("t = 0.25"), "{message}");
}

#[test]
fn method_reads_from_case_file_toml() {
    let rk4: Method = toml::from_str("method = \"rk4\"\nstep_s = 1.953125e-6\n").unwrap();
    assert_eq!(rk4, Method::rk4(1.953125e-6));
    assert_eq!(rk4.runaway_bound(), axlebox::solver::DEFAULT_RUNAWAY_BOUND);
    let dp: Method = toml::from_str(
        "method = \"dormand-prince\"\nrtol = 1e-8\natol = [1e-12, 1e-9]\nmax_step_s = 1e-4\nrunaway_bound = 10.0\n",
    )
    .unwrap();
    assert_eq!(
        dp,
        Method::DormandPrince {
            rtol: 1e-8,
            atol: Atol::PerComponent(vec![1e-12, 1e-9]),
            max_step_s: 1e-4,
            initial_step_s: None,
            min_step_s: 0.0,
            runaway_bound: 10.0,
        }
    );
    let scalar: Method = toml::from_str(
        "method = \"dormand-prince\"\nrtol = 1e-8\natol = 1e-12\nmax_step_s = 1e-4\n",
    )
    .unwrap();
    assert!(matches!(scalar, Method::DormandPrince { atol: Atol::Scalar(a), .. } if a == 1e-12));
    let unknown =
        toml::from_str::<Method>("method = \"rk4\"\nstep_s = 1e-6\nstep_hz = 5\n").unwrap_err();
    assert!(unknown.to_string().contains("step_hz"), "{unknown}");
    let bad_kind = toml::from_str::<Method>("method = \"euler\"\nstep_s = 1e-6\n").unwrap_err();
    assert!(bad_kind.to_string().contains("euler"), "{bad_kind}");
    assert_eq!(Method::default(), Method::rk4(1.0 / 512_000.0));
}
