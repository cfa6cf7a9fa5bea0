//! Static equilibrium: the positions at which every force balances, with the
//! velocities zero and the shaft at the profile's speed and angle at t0.
//!
//! The twelve position equations r(q) = M·q̈(q) = 0 (forces, N) are solved by
//! damped Newton: a central-difference Jacobian of the right-hand side itself
//! (so the solution is an equilibrium of exactly the equations integrated),
//! nalgebra's LU, a backtracking line search on ‖r‖, and a
//! Levenberg–Marquardt fallback (J + λ·diag|J|) when no step along the Newton
//! direction decreases ‖r‖. The contact law P = K_t·δ^(10/9) is C¹ at δ = 0
//! (P′ → 0), so Newton converges quadratically once the set of loaded rollers
//! settles.
//!
//! # References
//! - J. E. Dennis, R. B. Schnabel, *Numerical Methods for Unconstrained
//!   Optimization and Nonlinear Equations*, SIAM 1996, Ch. 6 (backtracking
//!   line search) and Sec. 10.2 (Levenberg–Marquardt).

use nalgebra::{SMatrix, SVector};

use crate::solver::OdeSystem;

use super::{BearingModel, Dof, ModelError, DOF_COUNT, STATE_LEN};

/// Convergence: every residual force below this fraction of the model's
/// force scale (F + m_c·g). Round-off in the force sums (~1e4 N terms) is
/// ~1e-12 N, i.e. ~1e-16 of the scale; 1e-9 leaves three decades of margin
/// and is far below any dynamic force of interest (~1 N).
pub const EQUILIBRIUM_RELATIVE_FORCE_TOL: f64 = 1e-9;
/// Position step of the central-difference Jacobian, m: small against the
/// smallest contact approach of interest (~1e-8 m) so truncation is ~1e-8
/// relative, large against the ulp of the positions (~1e-21 m at 1e-5 m).
const JACOBIAN_STEP_M: f64 = 1e-12;
/// Newton iterations before giving up (each includes its line search).
const MAX_ITERATIONS: usize = 200;
/// Armijo sufficient-decrease constant of the line search.
const ARMIJO: f64 = 1e-4;
/// Shortest line-search step before switching to the LM fallback.
const MIN_STEP_FRACTION: f64 = 1.0 / 1024.0;
/// LM damping: first value, growth and decay factors, ceiling.
const LM_START: f64 = 1e-6;
const LM_FACTOR: f64 = 10.0;
const LM_MAX: f64 = 1e8;

/// The LM damping after a failed step (no Newton step, or no decrease along
/// it): first [`LM_START`], then [`LM_FACTOR`] times more; `None` once it
/// would pass [`LM_MAX`] and the search gives up.
fn raised_damping(lambda: f64) -> Option<f64> {
    let raised = if lambda == 0.0 {
        LM_START
    } else {
        lambda * LM_FACTOR
    };
    (raised <= LM_MAX).then_some(raised)
}

type Positions = SVector<f64, DOF_COUNT>;

/// A converged static equilibrium.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibrium {
    /// State: positions solved, velocities zero.
    pub state: [f64; STATE_LEN],
    /// Largest residual force, N.
    pub residual_n: f64,
    /// Tolerance it met, N.
    pub tolerance_n: f64,
    /// Newton iterations taken.
    pub iterations: usize,
}

impl BearingModel {
    /// Mass of each DOF, kg, in state order.
    pub fn dof_masses_kg(&self) -> [f64; DOF_COUNT] {
        let p = self.params();
        let (mc, m1, m2, mb) = (
            p.shaft.shaft_mass_kg,
            p.rings.inner_ring_mass_kg,
            p.rings.outer_ring_mass_kg,
            p.resonator.resonator_mass_kg,
        );
        Dof::ALL.map(|d| match d {
            Dof::XC | Dof::YC => mc,
            Dof::XR1 | Dof::YR1 | Dof::XL1 | Dof::YL1 => m1,
            Dof::XR2 | Dof::YR2 | Dof::XL2 | Dof::YL2 => m2,
            Dof::YRB | Dof::YLB => mb,
        })
    }

    /// The force scale F + m_c·g, N (1 N if both are zero).
    pub fn force_scale_n(&self) -> f64 {
        let p = self.params();
        let s = p.load.axle_load_n + p.shaft.shaft_mass_kg * p.load.gravity_m_per_s2;
        if s > 0.0 {
            s
        } else {
            1.0
        }
    }

    /// Residual forces m_j·q̈_j, N, at positions `q` with zero velocities.
    pub fn static_residual_n(&self, t_s: f64, q: &[f64; DOF_COUNT]) -> [f64; DOF_COUNT] {
        let mut y = [0.0; STATE_LEN];
        y[..DOF_COUNT].copy_from_slice(q);
        let mut dydt = [0.0; STATE_LEN];
        self.rhs(t_s, &y, &mut dydt);
        let m = self.dof_masses_kg();
        std::array::from_fn(|j| m[j] * dydt[DOF_COUNT + j])
    }

    /// The static equilibrium state at `t0_s` (positions, zero velocities).
    pub fn equilibrium(&self, t0_s: f64) -> Result<[f64; STATE_LEN], ModelError> {
        self.solve_equilibrium(t0_s).map(|e| e.state)
    }

    /// The static equilibrium with its convergence record.
    pub fn solve_equilibrium(&self, t0_s: f64) -> Result<Equilibrium, ModelError> {
        let tolerance_n = EQUILIBRIUM_RELATIVE_FORCE_TOL * self.force_scale_n();
        let residual = |q: &Positions| Positions::from(self.static_residual_n(t0_s, &(*q).into()));
        let mut q = Positions::zeros();
        let mut r = residual(&q);
        let mut lambda = 0.0;
        for iteration in 0..MAX_ITERATIONS {
            let worst = r.amax();
            if !worst.is_finite() {
                break;
            }
            if worst <= tolerance_n {
                let mut state = [0.0; STATE_LEN];
                state[..DOF_COUNT].copy_from_slice(q.as_slice());
                return Ok(Equilibrium {
                    state,
                    residual_n: worst,
                    tolerance_n,
                    iterations: iteration,
                });
            }
            let jac = self.static_jacobian(t0_s, &q);
            let mut system = jac;
            if lambda > 0.0 {
                for j in 0..DOF_COUNT {
                    system[(j, j)] += lambda * jac[(j, j)].abs();
                }
            }
            let Some(step) = system.lu().solve(&(-r)) else {
                match raised_damping(lambda) {
                    Some(raised) => lambda = raised,
                    None => break,
                }
                continue;
            };
            let norm = r.norm();
            let mut fraction = 1.0;
            let mut accepted = None;
            while fraction >= MIN_STEP_FRACTION {
                let trial = q + step * fraction;
                let r_trial = residual(&trial);
                if r_trial.norm() <= (1.0 - ARMIJO * fraction) * norm {
                    accepted = Some((trial, r_trial));
                    break;
                }
                fraction *= 0.5;
            }
            match accepted {
                Some((q_new, r_new)) => {
                    q = q_new;
                    r = r_new;
                    lambda = if lambda <= LM_START {
                        0.0
                    } else {
                        lambda / LM_FACTOR
                    };
                }
                None => match raised_damping(lambda) {
                    Some(raised) => lambda = raised,
                    None => break,
                },
            }
        }
        Err(ModelError::EquilibriumNotConverged {
            time_s: t0_s,
            iterations: MAX_ITERATIONS,
            residual_n: r.amax(),
            tolerance_n,
        })
    }

    /// ∂r/∂q by central differences, N/m.
    fn static_jacobian(&self, t_s: f64, q: &Positions) -> SMatrix<f64, DOF_COUNT, DOF_COUNT> {
        let mut jac = SMatrix::<f64, DOF_COUNT, DOF_COUNT>::zeros();
        for j in 0..DOF_COUNT {
            let mut plus: [f64; DOF_COUNT] = (*q).into();
            let mut minus = plus;
            plus[j] += JACOBIAN_STEP_M;
            minus[j] -= JACOBIAN_STEP_M;
            let (rp, rm) = (
                self.static_residual_n(t_s, &plus),
                self.static_residual_n(t_s, &minus),
            );
            for i in 0..DOF_COUNT {
                jac[(i, j)] = (rp[i] - rm[i]) / (2.0 * JACOBIAN_STEP_M);
            }
        }
        jac
    }
}
