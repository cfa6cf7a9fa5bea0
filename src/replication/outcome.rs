//! What a replication produced: per run, per check, per case.

use crate::case::CheckKind;
use crate::model::Variant;
use crate::signal::Analysis;

/// The speed used by an analysis that estimated it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SpeedComparison {
    /// Times of the estimate, s.
    pub time_s: Vec<f64>,
    /// Estimated speed, rpm.
    pub estimated_rpm: Vec<f64>,
    /// True (simulated) speed at the same times, rpm.
    pub true_rpm: Vec<f64>,
    /// The fitted polynomial at the same times, rpm (empty without a fit).
    pub fitted_rpm: Vec<f64>,
    /// Fit coefficients, highest power first, rpm (empty without a fit).
    pub fit_coefficients_rpm: Vec<f64>,
    /// The fit in the paper's form `f(t) = a4 t^4 + … + a0` (empty without).
    pub fit_formula: String,
    /// Relative RMS error of the estimate over the scored span.
    pub estimate_rel_rms: f64,
    /// Relative RMS error of the fit against the true speed (NaN without).
    pub fit_rel_rms: f64,
}

/// One simulated and analysed run of a case.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RunOutcome {
    /// Model variant.
    pub variant: Variant,
    /// Fault width, mm.
    pub fault_size_mm: f64,
    /// Simulation + analysis wall time, s.
    pub wall_s: f64,
    /// Peak |acceleration| of the analysed channel, m/s².
    pub peak_accel_m_s2: f64,
    /// RMS acceleration of the analysed channel, m/s².
    pub rms_accel_m_s2: f64,
    /// The order analysis.
    pub analysis: Analysis,
    /// The analysis after the paper's re-simulation loop, when run.
    pub refit_analysis: Option<Analysis>,
    /// Estimated vs true speed, when the speed was estimated.
    pub speed: Option<SpeedComparison>,
    /// Waveform, speed and spectrum charts (not in the JSON).
    #[serde(skip)]
    pub charts: Vec<super::charts::Chart>,
}

/// The result of one check (one row of the report's table).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CheckOutcome {
    /// What was checked, e.g. "outer 1x (paper, L0 = 1 mm)".
    pub name: String,
    /// Gated or claim.
    pub kind: CheckKind,
    /// Expected value (theory, control, bound's reference).
    pub expected: f64,
    /// Value found.
    pub found: f64,
    /// |found − expected| / expected where that is meaningful, else NaN.
    pub rel_error: f64,
    /// The bound the check applies (relative error, margin in dB, rank
    /// correlation …).
    pub bound: f64,
    /// The paper's own printed value for this quantity, when it has one.
    pub paper_value: Option<f64>,
    /// Gated: the bound held. Claim: the claim was reproduced.
    pub passed: bool,
    /// How to read the numbers.
    pub evidence: String,
}

/// A whole case.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CaseOutcome {
    /// Case id.
    pub id: String,
    /// Title.
    pub title: String,
    /// Paper section and figure.
    pub paper: String,
    /// Notes from the case file.
    pub notes: Option<String>,
    /// Every gated check passed.
    pub passed: bool,
    /// Summed wall time of the case's runs, s.
    pub wall_s: f64,
    /// Checks in file order (expanded per run).
    pub checks: Vec<CheckOutcome>,
    /// Runs in case order.
    pub runs: Vec<RunOutcome>,
}
