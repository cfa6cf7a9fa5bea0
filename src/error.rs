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
    /// Reading a recording.
    #[error(transparent)]
    Recording(#[from] crate::io::RecordingError),
    /// Writing an output through `io`'s atomic writers.
    #[error(transparent)]
    Output(#[from] crate::io::WriteError),
    /// The order-ratio analysis.
    #[error(transparent)]
    Analysis(#[from] crate::signal::AnalysisError),
    /// Drawing a report figure.
    #[error(transparent)]
    Plot(#[from] crate::signal::plot::PlotError),
    /// Writing an output file.
    #[error("{path}: cannot write: {source}")]
    Write {
        path: std::path::PathBuf,
        #[source]
        source: std::io::Error,
    },
}

impl Error {
    /// Process exit status for this error: 2 for bad input (the only kind so
    /// far); runtime failures such as a diverging integration will map to 1.
    pub fn exit_code(&self) -> u8 {
        2
    }
}
