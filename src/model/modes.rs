//! Linear modes about a state: eigenvalues of the numerically linearised
//! right-hand side.

use nalgebra::SMatrix;

use crate::solver::OdeSystem;

use super::{BearingModel, STATE_LEN};

/// Central-difference steps of the linearisation: positions (m) small against
/// contact approaches (~1e-8 m), velocities (m/s) arbitrary since the
/// right-hand side is linear in them.
const POSITION_STEP_M: f64 = 1e-12;
const VELOCITY_STEP_M_PER_S: f64 = 1e-6;

/// One oscillatory mode of the linearised model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LinearMode {
    /// Damped natural frequency Im λ / 2π, Hz.
    pub damped_frequency_hz: f64,
    /// Undamped natural frequency |λ| / 2π, Hz.
    pub natural_frequency_hz: f64,
    /// Damping ratio −Re λ / |λ|.
    pub damping_ratio: f64,
}

impl BearingModel {
    /// ∂f/∂y of the right-hand side at (`t_s`, `y`) by central differences.
    pub fn jacobian(&self, t_s: f64, y: &[f64; STATE_LEN]) -> SMatrix<f64, STATE_LEN, STATE_LEN> {
        let mut jac = SMatrix::<f64, STATE_LEN, STATE_LEN>::zeros();
        let (mut fp, mut fm) = ([0.0; STATE_LEN], [0.0; STATE_LEN]);
        for j in 0..STATE_LEN {
            let h = if j < STATE_LEN / 2 {
                POSITION_STEP_M
            } else {
                VELOCITY_STEP_M_PER_S
            };
            let (mut yp, mut ym) = (*y, *y);
            yp[j] += h;
            ym[j] -= h;
            self.rhs(t_s, &yp, &mut fp);
            self.rhs(t_s, &ym, &mut fm);
            for i in 0..STATE_LEN {
                jac[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        jac
    }

    /// Oscillatory modes of the linearisation at (`t_s`, `y`), by increasing
    /// damped frequency (overdamped, real eigenvalues are left out).
    pub fn linear_modes(&self, t_s: f64, y: &[f64; STATE_LEN]) -> Vec<LinearMode> {
        let eig = self.jacobian(t_s, y).complex_eigenvalues();
        let mut modes: Vec<LinearMode> = eig
            .iter()
            .filter(|l| l.im > 0.0)
            .map(|l| {
                let magnitude = l.norm();
                LinearMode {
                    damped_frequency_hz: l.im / std::f64::consts::TAU,
                    natural_frequency_hz: magnitude / std::f64::consts::TAU,
                    damping_ratio: -l.re / magnitude,
                }
            })
            .collect();
        modes.sort_by(|a, b| a.damped_frequency_hz.total_cmp(&b.damped_frequency_hz));
        modes
    }
}
