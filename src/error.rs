//! The crate's top-level error: every module's error, for callers that do
//! not care which stage failed (the binary among them).

/// Any error the library can return.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bearing preset or file.
    #[error(transparent)]
    Bearing(#[from] crate::bearing::BearingError),
    /// Speed profile.
    #[error(transparent)]
    Speed(#[from] crate::speed::SpeedError),
    /// Dynamic model: parameters, fault, or static equilibrium.
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
    /// Writing an output file.
    #[error("{path}: cannot write: {source}")]
    Write {
        path: std::path::PathBuf,
        #[source]
        source: std::io::Error,
    },
}

impl Error {
    /// Process exit status for this error: 2 for bad input, 1 for runtime
    /// failures (a static equilibrium that does not converge).
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Model(crate::model::ModelError::EquilibriumNotConverged { .. }) => 1,
            _ => 2,
        }
    }
}
