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

mod stages;

use stages::stages;
pub use stages::{dopri5_step, Dopri5Step};

use super::dense::Dopri5Dense;
use super::grid::Grid;
use super::initial_step::initial_step;
use super::method::DopriParams;
use super::power::{pow, Powers};
use super::sampled::{check_state, Stepper};
use super::stats::Tally;
use super::switch::{locate, Switch};
use super::{OdeSystem, SolverError};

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
