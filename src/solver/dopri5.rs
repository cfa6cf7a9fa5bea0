//! Adaptive Dormand–Prince 5(4) with FSAL, PI step control and dense output.
//!
//! # References
//! - J. R. Dormand, P. J. Prince, "A family of embedded Runge–Kutta
//!   formulae", *J. Comput. Appl. Math.* 6 (1980) 19–26 (the tableau).
//! - E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential
//!   Equations I: Nonstiff Problems*, 2nd ed., Springer 1993: Sec. II.4
//!   (error norm Eq. 4.11, step control Eq. 4.13, starting step size),
//!   Sec. II.5 Table 5.2 (DOPRI5), and the PI ("Lund-stabilised") controller
//!   of their `dopri5` code, Sec. IV.2 of Vol. II.
//! - L. F. Shampine, "Some practical Runge–Kutta formulas", *Math. Comp.* 46
//!   (1986) 135–150 (dense output, see [`super::dense`]).

use super::dense::Dopri5Dense;
use super::grid::Grid;
use super::initial_step::initial_step;
use super::method::DopriParams;
use super::power::{pow, Powers};
use super::sampled::{check_state, Stepper};
use super::stats::Tally;
use super::switch::{locate, Switch};
use super::{OdeSystem, SolverError};

// Dormand & Prince (1980), Table 2 "RK5(4)7M"; HNW I, Table 5.2.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// 5th-order weights = row 7 (FSAL): b = a7·.
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error weights b − b̂ (5th minus embedded 4th order).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Safety factor on the optimal step (HNW I, Eq. 4.13: 0.8–0.9).
const SAFETY: f64 = 0.9;
/// Smallest step ratio per step: a rejection shrinks by at most 5×, so a run
/// of rejections at a discontinuity homes in geometrically without
/// collapsing the step in one go (HNW's `dopri5` default fac1 = 0.2).
const MIN_RATIO: f64 = 0.2;
/// Largest step ratio per step (HNW's `dopri5` default fac2 = 10).
const MAX_RATIO: f64 = 10.0;
/// PI-controller weight on the previous error (HNW's `dopri5` β = 0.04).
const BETA: f64 = 0.04;
/// Exponent on the current error: 1/(q+1) − 0.75 β with q = 4.
const ALPHA: f64 = 0.2 - 0.75 * BETA;
/// Floor on the remembered error so one near-zero error cannot inflate the
/// next step by the PI term (HNW's `dopri5`: 1e-4).
const MIN_PREV_ERR: f64 = 1e-4;
/// Last-step stretch: a step that would end within 1 % of the last sample
/// time is stretched to it, avoiding a sliver of a final step (HNW's `dopri5`).
const LAST_STEP_STRETCH: f64 = 0.01;
/// Round-off step floor, in units of ε·|t|: below it t + h cannot advance
/// t by a meaningful amount.
const ROUNDOFF_STEPS: f64 = 16.0;

/// The stages of one DOPRI5 trial step from `t_a` to `t_b`.
///
/// `k[0]` must hold f(t_a, y_a) on entry; on return `k[1..7]` hold the other
/// stages (`k[6]` = f(t_b, y_new), the next step's k₁), `y_new` the 5th-order
/// solution and `y_err` the difference to the embedded 4th-order one.
/// Six right-hand-side evaluations.
#[inline(always)]
fn stages<S: OdeSystem<N>, const N: usize>(
    system: &S,
    t_a: f64,
    t_b: f64,
    y_a: &[f64; N],
    k: &mut [[f64; N]; 7],
    y_new: &mut [f64; N],
    y_err: &mut [f64; N],
) {
    let h = t_b - t_a;
    let mut s = [0.0; N];
    for i in 0..N {
        s[i] = y_a[i] + h * A21 * k[0][i];
    }
    system.rhs(t_a + C2 * h, &s, &mut k[1]);
    for i in 0..N {
        s[i] = y_a[i] + h * (A31 * k[0][i] + A32 * k[1][i]);
    }
    system.rhs(t_a + C3 * h, &s, &mut k[2]);
    for i in 0..N {
        s[i] = y_a[i] + h * (A41 * k[0][i] + A42 * k[1][i] + A43 * k[2][i]);
    }
    system.rhs(t_a + C4 * h, &s, &mut k[3]);
    for i in 0..N {
        s[i] = y_a[i] + h * (A51 * k[0][i] + A52 * k[1][i] + A53 * k[2][i] + A54 * k[3][i]);
    }
    system.rhs(t_a + C5 * h, &s, &mut k[4]);
    for i in 0..N {
        s[i] = y_a[i]
            + h * (A61 * k[0][i] + A62 * k[1][i] + A63 * k[2][i] + A64 * k[3][i] + A65 * k[4][i]);
    }
    system.rhs(t_b, &s, &mut k[5]);
    for i in 0..N {
        y_new[i] =
            y_a[i] + h * (B1 * k[0][i] + B3 * k[2][i] + B4 * k[3][i] + B5 * k[4][i] + B6 * k[5][i]);
    }
    let (head, tail) = k.split_at_mut(6);
    system.rhs(t_b, y_new, &mut tail[0]);
    let k7 = &tail[0];
    for i in 0..N {
        y_err[i] = h
            * (E1 * head[0][i]
                + E3 * head[2][i]
                + E4 * head[3][i]
                + E5 * head[4][i]
                + E6 * head[5][i]
                + E7 * k7[i]);
    }
}

/// One fixed DOPRI5 step, for fixed-step use and for testing the formulas.
#[derive(Debug, Clone, Copy)]
pub struct Dopri5Step<const N: usize> {
    /// 5th-order solution at t + h.
    pub y: [f64; N],
    /// 5th-order minus embedded 4th-order solution (the local error estimate).
    pub y_err: [f64; N],
    /// Stages k₁ … k₇ (k₇ = f(t + h, y)).
    pub k: [[f64; N]; 7],
    /// The step's dense output.
    pub dense: Dopri5Dense<N>,
}

/// One DOPRI5 step of length `h_s` from (`t_s`, `y`), given `k1` = f(t_s, y).
pub fn dopri5_step<S: OdeSystem<N>, const N: usize>(
    system: &S,
    t_s: f64,
    h_s: f64,
    y: &[f64; N],
    k1: &[f64; N],
) -> Dopri5Step<N> {
    let mut k = [[0.0; N]; 7];
    k[0] = *k1;
    let mut y_new = [0.0; N];
    let mut y_err = [0.0; N];
    stages(system, t_s, t_s + h_s, y, &mut k, &mut y_new, &mut y_err);
    Dopri5Step {
        y: y_new,
        y_err,
        dense: Dopri5Dense::new(y, &y_new, &k, h_s),
        k,
    }
}

/// RMS of `e` scaled by atol + rtol·max(|y_a|, |y_b|) (HNW I, Eq. 4.11).
#[inline(always)]
fn error_norm<const N: usize>(
    e: &[f64; N],
    y_a: &[f64; N],
    y_b: &[f64; N],
    p: &DopriParams<N>,
) -> f64 {
    let mut sum = 0.0;
    for i in 0..N {
        let sk = p.atol[i] + p.rtol * y_a[i].abs().max(y_b[i].abs());
        let r = e[i] / sk;
        sum += r * r;
    }
    (sum / N as f64).sqrt()
}

/// The adaptive stepper behind [`super::integrate_sampled`].
pub(crate) struct Dopri5Stepper<const N: usize> {
    params: DopriParams<N>,
    runaway_bound: f64,
    t_a: f64,
    y_a: [f64; N],
    t_b: f64,
    y_b: [f64; N],
    /// Stages of the current step; k[0] = f(t_a), k[6] = f(t_b).
    k: [[f64; N]; 7],
    y_err: [f64; N],
    h_next: f64,
    /// (previous accepted error)^β, cached for the PI term.
    prev_err_pow: f64,
    /// The previous trial was rejected: do not grow the step right after.
    after_reject: bool,
    dense: Dopri5Dense<N>,
    dense_ready: bool,
    /// The system labels its pieces ([`OdeSystem::has_switches`]).
    switches: bool,
    /// The piece of f at `t_a` (0 without switches).
    piece_a: u64,
    /// Where the next step starts when the current one ended just before a
    /// switch: the first double after it.
    restart_s: Option<f64>,
}

impl<const N: usize> Dopri5Stepper<N> {
    /// A stepper sitting at (t0, y0) with f0 = f(t0, y0) already evaluated.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new<S: OdeSystem<N>>(
        system: &S,
        params: DopriParams<N>,
        runaway_bound: f64,
        t0_s: f64,
        y0: &[f64; N],
        f0: &[f64; N],
        tally: &mut Tally,
    ) -> Self {
        let h_next = match params.initial_step_s {
            Some(h) => h.min(params.max_step_s),
            None => initial_step(system, &params, t0_s, y0, f0, tally),
        };
        let mut k = [[0.0; N]; 7];
        k[6] = *f0;
        let switches = system.has_switches();
        Dopri5Stepper {
            params,
            runaway_bound,
            t_a: t0_s,
            y_a: *y0,
            t_b: t0_s,
            y_b: *y0,
            k,
            y_err: [0.0; N],
            h_next,
            prev_err_pow: pow(MIN_PREV_ERR, BETA),
            after_reject: false,
            dense: Dopri5Dense::new(y0, y0, &[[0.0; N]; 7], 0.0),
            dense_ready: false,
            switches,
            piece_a: if switches { system.piece(t0_s) } else { 0 },
            restart_s: None,
        }
    }

    /// Moves the step start to `t_s` (the first double after a switch) with
    /// the state held, and evaluates k₁ and the piece there.
    #[inline(always)]
    fn restart<S: OdeSystem<N>>(&mut self, system: &S, t_s: f64, tally: &mut Tally) {
        self.t_a = t_s;
        system.rhs(t_s, &self.y_a, &mut self.k[0]);
        tally.evals(1);
        self.piece_a = system.piece(t_s);
    }

    /// The switch a trial step to `t_b` would cross, if any.
    #[inline(always)]
    fn switch_before<S: OdeSystem<N>>(&self, system: &S, t_b: f64) -> Option<Switch> {
        if self.switches && system.piece(t_b) != self.piece_a {
            Some(locate(system, self.t_a, t_b, self.piece_a))
        } else {
            None
        }
    }
}

impl<const N: usize> Stepper<N> for Dopri5Stepper<N> {
    #[inline(always)]
    fn advance<S: OdeSystem<N>, E>(
        &mut self,
        system: &S,
        grid: &Grid,
        tally: &mut Tally,
    ) -> Result<(), SolverError<E>> {
        self.y_a = self.y_b;
        self.dense_ready = false;
        match self.restart_s.take() {
            // k₇ = f(t_b) is the previous piece's: start afresh past the switch.
            Some(t_after) => self.restart(system, t_after, tally),
            None => {
                self.t_a = self.t_b;
                self.k[0] = self.k[6];
            }
        }
        let p = self.params;
        let h_floor = p
            .min_step_s
            .max(ROUNDOFF_STEPS * f64::EPSILON * self.t_a.abs());
        loop {
            let h_try = self.h_next.min(p.max_step_s).max(h_floor);
            let mut t_b = grid.step_end(self.t_a, self.t_a + h_try, LAST_STEP_STRETCH);
            let switch = self.switch_before(system, t_b);
            if let Some(s) = switch {
                if s.before_s <= self.t_a {
                    // The switch is right after t_a: no step to take before it.
                    self.restart(system, s.after_s, tally);
                    continue;
                }
                t_b = s.before_s;
            }
            let h = t_b - self.t_a;
            // Compare the request, not t_b − t_a, which rounding can leave
            // a hair above the floor forever; a step cut short by a switch
            // is not at the floor for being short.
            let at_floor = h_try <= h_floor || (switch.is_none() && h <= h_floor);
            stages(
                system,
                self.t_a,
                t_b,
                &self.y_a,
                &mut self.k,
                &mut self.y_b,
                &mut self.y_err,
            );
            let err = error_norm(&self.y_err, &self.y_a, &self.y_b, &p);
            if !err.is_finite() {
                // A non-finite trial: the step may have jumped into a region
                // where f blows up. Shrink hard; only when even the smallest
                // step fails is it divergence.
                tally.reject(6);
                if at_floor {
                    check_state(t_b, &self.y_b, self.runaway_bound)?;
                    // State finite but the estimate not: report the estimate.
                    let (component, value) = self
                        .y_err
                        .iter()
                        .copied()
                        .enumerate()
                        .find(|(_, v)| !v.is_finite())
                        .unwrap_or((0, err));
                    return Err(SolverError::Diverged {
                        time_s: t_b,
                        component,
                        value,
                    });
                }
                self.h_next = h * MIN_RATIO;
                self.after_reject = true;
                continue;
            }
            // err^α now, and err^β too if the step is accepted: one
            // logarithm for both.
            let err_powers = Powers::new(err);
            let err_ratio = err_powers.pow(ALPHA);
            if err <= 1.0 {
                check_state(t_b, &self.y_b, self.runaway_bound)?;
                let fac = (err_ratio / self.prev_err_pow / SAFETY)
                    .clamp(1.0 / MAX_RATIO, 1.0 / MIN_RATIO);
                let mut h_new = h / fac;
                if self.after_reject {
                    h_new = h_new.min(h);
                }
                self.prev_err_pow = if err >= MIN_PREV_ERR {
                    err_powers.pow(BETA)
                } else {
                    pow(MIN_PREV_ERR, BETA)
                };
                self.after_reject = false;
                self.h_next = match switch {
                    // A step cut short says nothing of the step the next
                    // piece allows: resume with the request.
                    Some(_) => h_try,
                    None => h_new,
                };
                self.restart_s = switch.map(|s| s.after_s);
                self.t_b = t_b;
                tally.accept(h, 6);
                return Ok(());
            }
            tally.reject(6);
            if at_floor {
                return Err(SolverError::StepUnderflow {
                    time_s: self.t_a,
                    step_s: h / (err_ratio / SAFETY).min(1.0 / MIN_RATIO),
                    min_step_s: h_floor,
                });
            }
            self.h_next = h / (err_ratio / SAFETY).min(1.0 / MIN_RATIO);
            self.after_reject = true;
        }
    }

    fn t_b(&self) -> f64 {
        self.t_b
    }

    fn end(&self) -> (&[f64; N], &[f64; N]) {
        (&self.y_b, &self.k[6])
    }

    #[inline(always)]
    fn interpolate(&mut self, t_s: f64, out: &mut [f64; N]) {
        let h = self.t_b - self.t_a;
        if !self.dense_ready {
            // Built lazily: steps with no sample inside never pay for it.
            self.dense = Dopri5Dense::new(&self.y_a, &self.y_b, &self.k, h);
            self.dense_ready = true;
        }
        self.dense.eval((t_s - self.t_a) / h, out);
    }
}
