//! Switches located by the adaptive solver ([`OdeSystem::piece`]): an
//! oscillator driven by a square wave, whose every edge is a jump of the
//! force like a roller meeting a fault edge, against its closed form.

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
