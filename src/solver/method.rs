//! Which integrator to use and its parameters, as a case file names them.

use super::SolverError;

/// The paper's simulation rate, Hz: "MATLAB at a sampling frequency of
/// 512000 Hz" (Sec. 4.1). The default RK4 step is its reciprocal so the
/// default run steps exactly once per output sample of the paper.
pub const PAPER_SIMULATION_RATE_HZ: f64 = 512_000.0;

/// Default fixed RK4 step, s: one step per sample at
/// [`PAPER_SIMULATION_RATE_HZ`]. The bearing model's fastest linearised mode
/// (~15.3 kHz) gives |λ|h ≈ 0.19 there, well inside RK4's stability region.
pub const DEFAULT_RK4_STEP_S: f64 = 1.0 / PAPER_SIMULATION_RATE_HZ;

/// Default runaway bound on every state component (in the state's own SI
/// units). The bearing model's states are displacements (≲ 1e-3 m),
/// velocities (≲ 1 m/s) and angles (≲ 1e4 rad over a run), so 1e6 is far
/// beyond anything physical, yet an exponential blow-up reaches it hundreds
/// of e-foldings before f64 overflow (1.8e308): the error then names the time
/// the run left physics, not the time it finally overflowed.
pub const DEFAULT_RUNAWAY_BOUND: f64 = 1e6;

/// Smallest relative tolerance accepted. Below ~100 ε the embedded error
/// estimate is dominated by round-off and the controller chases noise.
pub const MIN_RTOL: f64 = 100.0 * f64::EPSILON;

fn default_runaway_bound() -> f64 {
    DEFAULT_RUNAWAY_BOUND
}

/// Absolute tolerance: one value for all components, or one per component
/// (state units), e.g. looser on velocities than on displacements.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(untagged)]
pub enum Atol {
    /// Same absolute tolerance for every component.
    Scalar(f64),
    /// One absolute tolerance per state component.
    PerComponent(Vec<f64>),
}

/// A time integrator and its parameters.
///
/// Case-file form (TOML): `method = "rk4"` with `step_s`, or
/// `method = "dormand-prince"` with `rtol`, `atol`, `max_step_s` and
/// optionally `initial_step_s`, `min_step_s`; both take an optional
/// `runaway_bound`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "method", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Method {
    /// Classic fixed-step fourth-order Runge–Kutta.
    Rk4 {
        /// Step, s.
        step_s: f64,
        /// Largest |component| accepted before the run is declared diverged.
        #[serde(default = "default_runaway_bound")]
        runaway_bound: f64,
    },
    /// Adaptive Dormand–Prince 5(4) with dense output.
    DormandPrince {
        /// Relative tolerance (dimensionless).
        rtol: f64,
        /// Absolute tolerance, state units.
        atol: Atol,
        /// Largest step, s.
        max_step_s: f64,
        /// First step, s; `None` picks one from the initial derivatives.
        initial_step_s: Option<f64>,
        /// Smallest step, s, below which the run fails with a step-size
        /// underflow; 0 means only the round-off limit (16 ε |t|) applies.
        #[serde(default)]
        min_step_s: f64,
        /// Largest |component| accepted before the run is declared diverged.
        #[serde(default = "default_runaway_bound")]
        runaway_bound: f64,
    },
}

impl Default for Method {
    /// RK4 at the paper's 512 kHz rate.
    fn default() -> Self {
        Method::rk4(DEFAULT_RK4_STEP_S)
    }
}

impl Method {
    /// RK4 with step `step_s` and the default runaway bound.
    pub fn rk4(step_s: f64) -> Self {
        Method::Rk4 {
            step_s,
            runaway_bound: DEFAULT_RUNAWAY_BOUND,
        }
    }

    /// Dormand–Prince with scalar tolerances, no step limits, automatic first
    /// step and the default runaway bound.
    pub fn dormand_prince(rtol: f64, atol: f64) -> Self {
        Method::DormandPrince {
            rtol,
            atol: Atol::Scalar(atol),
            max_step_s: f64::INFINITY,
            initial_step_s: None,
            min_step_s: 0.0,
            runaway_bound: DEFAULT_RUNAWAY_BOUND,
        }
    }

    /// The runaway bound of either method.
    pub fn runaway_bound(&self) -> f64 {
        match self {
            Method::Rk4 { runaway_bound, .. } | Method::DormandPrince { runaway_bound, .. } => {
                *runaway_bound
            }
        }
    }
}

/// Validated Dormand–Prince parameters for an `N`-dimensional system.
#[derive(Debug, Clone, Copy)]
pub(crate) struct DopriParams<const N: usize> {
    pub rtol: f64,
    pub atol: [f64; N],
    pub max_step_s: f64,
    pub initial_step_s: Option<f64>,
    pub min_step_s: f64,
}

pub(crate) fn check_runaway<E>(bound: f64) -> Result<f64, SolverError<E>> {
    // NaN fails `> 0.0`, so it is rejected too.
    if bound > 0.0 {
        Ok(bound)
    } else {
        Err(SolverError::invalid(
            "runaway_bound",
            format!("must be positive (got {bound})"),
        ))
    }
}

pub(crate) fn check_rk4_step<E>(step_s: f64) -> Result<f64, SolverError<E>> {
    if step_s > 0.0 && step_s.is_finite() {
        Ok(step_s)
    } else {
        Err(SolverError::invalid(
            "step_s",
            format!("must be positive and finite (got {step_s} s)"),
        ))
    }
}

pub(crate) fn check_dopri<const N: usize, E>(
    rtol: f64,
    atol: &Atol,
    max_step_s: f64,
    initial_step_s: Option<f64>,
    min_step_s: f64,
) -> Result<DopriParams<N>, SolverError<E>> {
    if !(MIN_RTOL..1.0).contains(&rtol) {
        return Err(SolverError::invalid(
            "rtol",
            format!("must lie in [{MIN_RTOL:e}, 1) (got {rtol})"),
        ));
    }
    let atol_arr: [f64; N] = match atol {
        Atol::Scalar(a) => [*a; N],
        Atol::PerComponent(v) => v.as_slice().try_into().map_err(|_| {
            SolverError::invalid(
                "atol",
                format!("has {} components but the system has {N} states", v.len()),
            )
        })?,
    };
    if let Some((i, a)) = atol_arr
        .iter()
        .enumerate()
        .find(|(_, a)| !(**a > 0.0 && a.is_finite()))
    {
        return Err(SolverError::invalid(
            "atol",
            format!("component {i} must be positive and finite (got {a})"),
        ));
    }
    // max_step_s may be +inf (no limit); NaN is rejected.
    if max_step_s.is_nan() || max_step_s <= 0.0 {
        return Err(SolverError::invalid(
            "max_step_s",
            format!("must be positive (got {max_step_s} s)"),
        ));
    }
    if !(min_step_s >= 0.0 && min_step_s < max_step_s) {
        return Err(SolverError::invalid(
            "min_step_s",
            format!("must be ≥ 0 and below max_step_s (got {min_step_s} s)"),
        ));
    }
    if let Some(h) = initial_step_s {
        if !(h > 0.0 && h.is_finite()) {
            return Err(SolverError::invalid(
                "initial_step_s",
                format!("must be positive and finite (got {h} s)"),
            ));
        }
    }
    Ok(DopriParams {
        rtol,
        atol: atol_arr,
        max_step_s,
        initial_step_s,
        min_step_s,
    })
}
