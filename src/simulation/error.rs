use crate::io::WriteError;
use crate::solver::SolverError;

/// Why a simulation could not be built or run.
#[derive(Debug, thiserror::Error)]
pub enum SimulationError {
    /// A simulation parameter breaks a rule.
    #[error("simulation: `{field}` {rule}")]
    Invalid { field: &'static str, rule: String },
    /// Bearing preset or file.
    #[error(transparent)]
    Bearing(#[from] crate::bearing::BearingError),
    /// Speed profile.
    #[error(transparent)]
    Speed(#[from] crate::speed::SpeedError),
    /// Model parameters, fault or equilibrium.
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
    /// The integration failed (divergence names the time).
    #[error("{0}")]
    Solver(String),
    /// Writing an output failed.
    #[error(transparent)]
    Write(#[from] WriteError),
}

impl SimulationError {
    pub(super) fn from_solver(e: SolverError<WriteError>) -> Self {
        match e {
            SolverError::Sink(w) => SimulationError::Write(w),
            other => SimulationError::Solver(other.to_string()),
        }
    }
}
