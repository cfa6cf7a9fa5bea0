//! Classic fixed-step fourth-order Runge–Kutta.
//!
//! # References
//! - E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential
//!   Equations I: Nonstiff Problems*, 2nd ed., Springer 1993, Sec. II.1,
//!   Table 1.2 (left: "the" Runge–Kutta method).

use super::dense::hermite_cubic;
use super::grid::{Grid, SNAP_FRACTION};
use super::sampled::{check_state, Stepper};
use super::stats::Tally;
use super::{OdeSystem, SolverError};

/// One RK4 step of length `h_s` from (`t_s`, `y`), given `k1` = f(t_s, y).
///
/// Returns y(t_s + h_s). Four right-hand-side evaluations, the first supplied
/// by the caller (it is the previous step's end derivative).
pub fn rk4_step<S: OdeSystem<N>, const N: usize>(
    system: &S,
    t_s: f64,
    h_s: f64,
    y: &[f64; N],
    k1: &[f64; N],
) -> [f64; N] {
    let mut y_end = [0.0; N];
    let mut scratch = [[0.0; N]; 4];
    step_between(system, t_s, t_s + h_s, y, k1, &mut y_end, &mut scratch);
    y_end
}

/// RK4 from `t_a` to `t_b`; the last stage is evaluated at `t_b` exactly so a
/// step end snapped to a sample time is that time, not `t_a + h` rounded.
#[inline]
fn step_between<S: OdeSystem<N>, const N: usize>(
    system: &S,
    t_a: f64,
    t_b: f64,
    y: &[f64; N],
    k1: &[f64; N],
    y_end: &mut [f64; N],
    scratch: &mut [[f64; N]; 4],
) {
    let h = t_b - t_a;
    let half = 0.5 * h;
    let t_mid = t_a + half;
    let [stage, k2, k3, k4] = scratch;
    for i in 0..N {
        stage[i] = y[i] + half * k1[i];
    }
    system.rhs(t_mid, stage, k2);
    for i in 0..N {
        stage[i] = y[i] + half * k2[i];
    }
    system.rhs(t_mid, stage, k3);
    for i in 0..N {
        stage[i] = y[i] + h * k3[i];
    }
    system.rhs(t_b, stage, k4);
    let sixth = h / 6.0;
    for i in 0..N {
        y_end[i] = y[i] + sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
}

/// RK4 on the fixed grid t₀ + j·h, with step ends snapped onto nearby sample
/// times and the last step shortened to end on the last sample.
///
/// The two step ends live in a double buffer whose roles swap each step, so
/// advancing copies no state.
pub(crate) struct Rk4Stepper<const N: usize> {
    step_s: f64,
    t0_s: f64,
    /// Index of the next nominal grid point.
    next_node: u64,
    runaway_bound: f64,
    t_a: f64,
    t_b: f64,
    /// States at the two ends; `end` indexes the step end.
    y: [[f64; N]; 2],
    /// Derivatives at the two ends.
    f: [[f64; N]; 2],
    end: usize,
    scratch: [[f64; N]; 4],
}

impl<const N: usize> Rk4Stepper<N> {
    /// A stepper sitting at (t0, y0) with f0 = f(t0, y0) already evaluated.
    pub(crate) fn new(
        step_s: f64,
        runaway_bound: f64,
        t0_s: f64,
        y0: &[f64; N],
        f0: &[f64; N],
    ) -> Self {
        Rk4Stepper {
            step_s,
            t0_s,
            next_node: 1,
            runaway_bound,
            t_a: t0_s,
            t_b: t0_s,
            y: [*y0; 2],
            f: [*f0; 2],
            end: 1,
            scratch: [[0.0; N]; 4],
        }
    }
}

/// (start, end) of a double buffer: shared start, mutable end.
#[inline]
fn split<const N: usize>(buf: &mut [[f64; N]; 2], end: usize) -> (&[f64; N], &mut [f64; N]) {
    let [first, second] = buf;
    if end == 1 {
        (first, second)
    } else {
        (second, first)
    }
}

impl<const N: usize> Stepper<N> for Rk4Stepper<N> {
    #[inline(always)]
    fn advance<S: OdeSystem<N>, E>(
        &mut self,
        system: &S,
        grid: &Grid,
        tally: &mut Tally,
    ) -> Result<(), SolverError<E>> {
        self.t_a = self.t_b;
        self.end ^= 1;
        // Nodes are t0 + j·h, never a running sum, so 3.84 M steps do not
        // drift by accumulated rounding.
        let node = self.t0_s + self.next_node as f64 * self.step_s;
        self.next_node += 1;
        self.t_b = grid.step_end(self.t_a, node, SNAP_FRACTION);
        let (y_a, y_b) = split(&mut self.y, self.end);
        let (f_a, f_b) = split(&mut self.f, self.end);
        step_between(system, self.t_a, self.t_b, y_a, f_a, y_b, &mut self.scratch);
        check_state(self.t_b, y_b, self.runaway_bound)?;
        // The end derivative is the next step's k1 and the Hermite slope.
        system.rhs(self.t_b, y_b, f_b);
        tally.accept(self.t_b - self.t_a, 4);
        Ok(())
    }

    fn t_b(&self) -> f64 {
        self.t_b
    }

    fn end(&self) -> (&[f64; N], &[f64; N]) {
        (&self.y[self.end], &self.f[self.end])
    }

    #[inline]
    fn interpolate(&mut self, t_s: f64, out: &mut [f64; N]) {
        let h = self.t_b - self.t_a;
        let theta = (t_s - self.t_a) / h;
        let (a, b) = (self.end ^ 1, self.end);
        hermite_cubic(
            &self.y[a], &self.f[a], &self.y[b], &self.f[b], h, theta, out,
        );
    }
}
