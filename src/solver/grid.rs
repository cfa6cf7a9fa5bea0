//! The output grid: the sample times, and where a step end snaps onto
//! one.

use super::SolverError;

/// Largest distance, as a fraction of the step, by which a step end is moved
/// onto a sample time. Sample times t₀ + k/fs and RK4 nodes t₀ + j·h that
/// coincide in exact arithmetic differ by a few ulps in floating point;
/// moving the step end by ≤ 1 ppm of a step makes them identical, so the
/// sample reuses the step's end state and derivative, at no cost in accuracy.
pub(crate) const SNAP_FRACTION: f64 = 1e-6;

/// The output times t₀ + k/fs, k = 0..n.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Grid {
    t0_s: f64,
    fs_hz: f64,
    pub(crate) n_samples: usize,
    t_last_s: f64,
}

impl Grid {
    pub(crate) fn new<E>(t0_s: f64, fs_hz: f64, n_samples: usize) -> Result<Self, SolverError<E>> {
        if !t0_s.is_finite() {
            return Err(SolverError::invalid(
                "t0_s",
                format!("must be finite (got {t0_s})"),
            ));
        }
        if !(fs_hz > 0.0 && fs_hz.is_finite()) {
            return Err(SolverError::invalid(
                "fs_hz",
                format!("must be positive and finite (got {fs_hz} Hz)"),
            ));
        }
        let grid = Grid {
            t0_s,
            fs_hz,
            n_samples,
            t_last_s: t0_s,
        };
        Ok(Grid {
            t_last_s: grid.time(n_samples.saturating_sub(1)),
            ..grid
        })
    }

    /// Sample time k, computed afresh (never accumulated).
    #[inline]
    pub(crate) fn time(&self, k: usize) -> f64 {
        self.t0_s + k as f64 / self.fs_hz
    }

    /// The end of a step from `t_a` that would end at `t_b`: the last sample
    /// time if `t_b` is within `stretch`·h of it or beyond it, else the
    /// nearest sample time if within [`SNAP_FRACTION`]·h, else `t_b`.
    #[inline]
    pub(crate) fn step_end(&self, t_a: f64, t_b: f64, stretch: f64) -> f64 {
        let h = t_b - t_a;
        if t_b + stretch * h >= self.t_last_s {
            return self.t_last_s;
        }
        // Nearest index by truncation of x + ½ (x > 0 here: t_b > t_a ≥ t₀);
        // `round` is a libm call on baseline x86-64, this one instruction.
        let k = ((t_b - self.t0_s) * self.fs_hz + 0.5) as usize;
        if k < self.n_samples {
            let t_k = self.time(k);
            if t_k > t_a && (t_k - t_b).abs() <= SNAP_FRACTION * h {
                return t_k;
            }
        }
        t_b
    }
}
