use std::path::PathBuf;

/// Why a speed profile could not be built.
#[derive(Debug, thiserror::Error)]
pub enum SpeedError {
    /// A parameter of the profile breaks a rule.
    #[error("speed profile: {0}")]
    Invalid(#[from] crate::rule::Broken),
    /// The profile goes below zero speed inside the simulated span.
    #[error("speed profile: speed is negative ({speed_rpm:.4} rpm) at t = {time_s:.4} s; reversing shafts are not modelled")]
    Negative { time_s: f64, speed_rpm: f64 },
    /// A `--speed` text that matches no profile form.
    #[error("speed `{text}`: {rule}")]
    Spec { text: String, rule: String },
    /// The speed table could not be read.
    #[error(transparent)]
    File(#[from] crate::io::InputFileError),
    /// A row of the speed table breaks a rule.
    #[error("{path}: line {line}: {rule}")]
    Table {
        path: PathBuf,
        line: u64,
        rule: String,
    },
}
