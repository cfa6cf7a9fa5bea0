//! Switches located by the adaptive solver ([`OdeSystem::piece`]): an
//! oscillator driven by a square wave, whose every edge is a jump of the
//! force like a roller meeting a fault edge, against its closed form; and
//! a train of short pulses, which the solver steps over unseen unless the
//! system bounds its pieces ([`OdeSystem::shortest_piece_s`]).

use std::f64::consts::TAU;

use axlebox::solver::{integrate_sampled, Method, OdeSystem, Stats};

/// ẍ + ω² x = a·q(t), q switching 0 → 1 → 0 … at t₀ + k·T/2.
#[derive(Clone, Copy)]
struct SquareDriven {
    omega_rad_s: f64,
    accel_m_s2: f64,
    first_edge_s: f64,
    half_period_s: f64,
    /// Whether the solver is told where the edges are.
    labels: Labels,
}

#[derive(Clone, Copy, PartialEq)]
enum Labels {
    Given,
    Withheld,
}

impl SquareDriven {
    /// Edges passed by `t_s`.
    fn edges(&self, t_s: f64) -> u64 {
        if t_s < self.first_edge_s {
            0
        } else {
            ((t_s - self.first_edge_s) / self.half_period_s).floor() as u64 + 1
        }
    }

    fn force(&self, edges: u64) -> f64 {
        if edges % 2 == 1 {
            self.accel_m_s2
        } else {
            0.0
        }
    }

    /// Exact state at `t_s` from rest at x = 0: a free oscillation about
    /// the static offset of each piece, continuous across the edges.
    fn exact(&self, t_s: f64) -> [f64; 2] {
        let w = self.omega_rad_s;
        let (mut x, mut v, mut t) = (0.0, 0.0, 0.0);
        let mut k = 0;
        loop {
            let edge = self.first_edge_s + k as f64 * self.half_period_s;
            let end = edge.min(t_s);
            let offset = self.force(k) / (w * w);
            let (s, c) = (w * (end - t)).sin_cos();
            let (dx, dv) = (x - offset, v);
            x = offset + dx * c + dv / w * s;
            v = -dx * w * s + dv * c;
            t = end;
            if end == t_s {
                return [x, v];
            }
            k += 1;
        }
    }
}

impl OdeSystem<2> for SquareDriven {
    fn rhs(&self, t_s: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        dydt[0] = y[1];
        dydt[1] = self.force(self.edges(t_s)) - self.omega_rad_s.powi(2) * y[0];
    }

    fn has_switches(&self) -> bool {
        self.labels == Labels::Given
    }

    fn piece(&self, t_s: f64) -> u64 {
        self.edges(t_s)
    }
}

/// 1 kHz oscillator, a 9.81 m/s² square wave at 137 Hz (edges every
/// 3.65 ms, off any step or sample grid), 50 ms sampled at 44.1 kHz.
const SYSTEM: SquareDriven = SquareDriven {
    omega_rad_s: TAU * 1000.0,
    accel_m_s2: 9.81,
    first_edge_s: 0.001_234_567,
    half_period_s: 0.5 / 137.0,
    labels: Labels::Given,
};
const FS_HZ: f64 = 44_100.0;
const SAMPLES: usize = 2205;
/// Tolerance of the runs, relative.
const RTOL: f64 = 1e-8;
/// Worst error allowed with the edges located, in units of the static
/// offset a/ω²: the edges cost nothing, so the smooth-part error of a
/// 1e-8 tolerance (tens of steps per period, 27 edges) stays near 1e-7.
const LOCATED_TOL: f64 = 1e-6;

fn x_static_m(system: &SquareDriven) -> f64 {
    system.accel_m_s2 / system.omega_rad_s.powi(2)
}

fn method(system: &SquareDriven) -> Method {
    Method::dormand_prince(RTOL, RTOL * x_static_m(system))
}

fn run(system: &SquareDriven) -> (f64, Stats) {
    let x_static = x_static_m(system);
    let mut worst = 0.0f64;
    let stats = integrate_sampled(
        system,
        &method(system),
        [0.0, 0.0],
        0.0,
        FS_HZ,
        SAMPLES,
        |s| {
            let e = system.exact(s.t_s);
            worst = worst.max((s.y[0] - e[0]).abs() / x_static);
            Ok::<(), ()>(())
        },
    )
    .expect("integration");
    (worst, stats)
}

#[test]
fn located_edges_cost_no_rejection_and_stay_accurate() {
    let (located_err, located) = run(&SYSTEM);
    let (homed_err, homed) = run(&SquareDriven {
        labels: Labels::Withheld,
        ..SYSTEM
    });
    // The same oscillation with no edge at all, from the static offset: the
    // rejections the controller makes on a smooth solution (~3 %).
    let no_edge = SquareDriven {
        first_edge_s: 1.0,
        ..SYSTEM
    };
    let smooth = integrate_sampled(
        &no_edge,
        &method(&no_edge),
        [x_static_m(&no_edge), 0.0],
        0.0,
        FS_HZ,
        SAMPLES,
        |_| Ok::<(), ()>(()),
    )
    .expect("integration");
    let edges = SYSTEM.edges(SAMPLES as f64 / FS_HZ);
    println!(
        "{edges} edges; located: error {located_err:.2e}, {located:?}; \
         homed in by error control: error {homed_err:.2e}, {homed:?}; \
         no edges: {smooth:?}"
    );
    assert!(located_err < LOCATED_TOL, "{located_err:e}");
    // No step straddles an edge, so an edge costs no rejection beyond the
    // smooth solution's; homing in costs several per edge.
    assert!(located.rejected <= smooth.rejected + edges, "{located:?}");
    assert!(homed.rejected >= smooth.rejected + 3 * edges, "{homed:?}");
    // One evaluation per edge (k₁ past it) replaces the rejected trials and
    // the short steps after them.
    assert!(
        located.rhs_evals < homed.rhs_evals,
        "{located:?} vs {homed:?}"
    );
    assert!(located_err <= homed_err, "{located_err:e} vs {homed_err:e}");
}

/// ẍ = a during pulses of width w every T (from t₁), else 0; labelled
/// like a roller over a fault: 1 on a pulse, 0 off it, so a step holding a
/// whole pulse shows the same label at both ends.
struct PulseDriven {
    accel_m_s2: f64,
    first_pulse_s: f64,
    period_s: f64,
    width_s: f64,
    /// Whether the system tells the solver how short a piece can be.
    bound: Bound,
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum Bound {
    Given,
    Withheld,
}

impl PulseDriven {
    fn on(&self, t_s: f64) -> bool {
        t_s >= self.first_pulse_s && (t_s - self.first_pulse_s) % self.period_s < self.width_s
    }

    /// Exact velocity at `t_s` from rest: a times the time spent on pulses.
    fn velocity_m_s(&self, t_s: f64) -> f64 {
        if t_s < self.first_pulse_s {
            return 0.0;
        }
        let since = t_s - self.first_pulse_s;
        let whole = (since / self.period_s).floor();
        let partial = (since - whole * self.period_s).min(self.width_s);
        self.accel_m_s2 * (whole * self.width_s + partial)
    }
}

impl OdeSystem<2> for PulseDriven {
    fn rhs(&self, t_s: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        dydt[0] = y[1];
        dydt[1] = if self.on(t_s) { self.accel_m_s2 } else { 0.0 };
    }

    fn has_switches(&self) -> bool {
        true
    }

    fn piece(&self, t_s: f64) -> u64 {
        u64::from(self.on(t_s))
    }

    fn shortest_piece_s(&self, _t0_s: f64, _t1_s: f64) -> f64 {
        match self.bound {
            Bound::Given => self.width_s.min(self.period_s - self.width_s),
            Bound::Withheld => f64::INFINITY,
        }
    }
}

/// How far a step's length t_b − t_a can sit from the step asked for, s:
/// an ulp of t at 0.2 s is 2.8e-17 s.
const STEP_ROUNDING_S: f64 = 1e-15;
/// Velocity error allowed with every pulse integrated, in pulses: f is
/// constant on each piece, so only rounding remains (6e-12 measured).
const PULSE_ROUNDING: f64 = 1e-9;

/// Velocity error at the end of 0.2 s (27 pulses of 100 µs every 7.3 ms)
/// sampled at 100 Hz, in units of one pulse's velocity change, and the
/// integrator's figures.
fn pulse_run(bound: Bound) -> (f64, Stats) {
    let system = PulseDriven {
        accel_m_s2: 1.0,
        first_pulse_s: 0.001_234_5,
        period_s: 0.0073,
        width_s: 1e-4,
        bound,
    };
    let (fs_hz, samples) = (100.0, 21);
    let mut last = (0.0, 0.0);
    let stats = integrate_sampled(
        &system,
        &Method::dormand_prince(1e-6, 1e-12),
        [0.0, 0.0],
        0.0,
        fs_hz,
        samples,
        |s| {
            last = (s.t_s, s.y[1]);
            Ok::<(), ()>(())
        },
    )
    .expect("integration");
    let pulse_m_s = system.accel_m_s2 * system.width_s;
    (
        (last.1 - system.velocity_m_s(last.0)).abs() / pulse_m_s,
        stats,
    )
}

#[test]
fn no_step_holds_a_whole_piece_when_the_system_bounds_them() {
    // Between pulses f is constant, so the error control lets the step
    // grow tenfold a step: without the bound a step soon spans a whole
    // pulse, both ends off it, and the pulse is lost.
    let (withheld_err, withheld) = pulse_run(Bound::Withheld);
    assert!(withheld.max_step_s > 1e-4, "{withheld:?}");
    assert!(
        withheld_err >= 1.0,
        "a pulse should have been missed: {withheld_err}"
    );
    // With it, every step is under 0.9 of the pulse and every pulse is
    // integrated whole (the velocity is exact to rounding).
    let (given_err, given) = pulse_run(Bound::Given);
    assert!(given.max_step_s <= 0.9e-4 + STEP_ROUNDING_S, "{given:?}");
    assert!(given_err < PULSE_ROUNDING, "{given_err}");
}
