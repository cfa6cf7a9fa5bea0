//! Why a dynamic model could not be built or solved.

use std::path::PathBuf;

/// Errors of the dynamic model: bad parameters, bad fault specification, a
/// bearing file without the model's tables, or a static equilibrium that did
/// not converge.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// A model parameter breaks a rule; `field` is the bearing-file key
    /// (`table.key`, in the file's units).
    #[error("model parameter {0}")]
    InvalidParameter(#[from] crate::rule::Broken),
    /// The fault breaks a rule; `field` is the simulation key that sets it
    /// (`fault_size_mm`, `fault_angle_deg`).
    #[error("fault: `{field}` {rule}")]
    InvalidFault { field: &'static str, rule: String },
    /// The geometry itself is invalid.
    #[error(transparent)]
    Bearing(#[from] crate::bearing::BearingError),
    /// A bearing file lacks a table the dynamic model needs.
    #[error("{path}: no `[{table}]` table; the dynamic model needs [rings], [shaft], [resonator], [contact] and [load]")]
    MissingTable { path: PathBuf, table: &'static str },
    /// A preset that has no dynamic-model parameters (only its kinematics are known).
    #[error("bearing `{name}` has no dynamic-model parameters; use crh-axlebox or a bearing file with the model tables")]
    NoDynamics { name: String },
    /// A value in a bearing file breaks a rule; the path names the file.
    #[error("{path}: {source}")]
    InFile {
        path: PathBuf,
        #[source]
        source: Box<ModelError>,
    },
    /// Newton's method did not find the static equilibrium.
    #[error("static equilibrium at t = {time_s} s did not converge: residual {residual_n:.3e} N after {iterations} iterations (tolerance {tolerance_n:.3e} N)")]
    EquilibriumNotConverged {
        time_s: f64,
        iterations: usize,
        residual_n: f64,
        tolerance_n: f64,
    },
}
