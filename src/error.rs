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
    /// Model parameters, fault or equilibrium.
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
    /// Building or running a simulation.
    #[error(transparent)]
    Simulation(#[from] crate::simulation::SimulationError),
    /// A case file.
    #[error(transparent)]
    Case(#[from] crate::case::CaseError),
    /// Reading a recording.
    #[error(transparent)]
    Recording(#[from] crate::io::RecordingError),
    /// Estimating or fitting a speed curve.
    #[error(transparent)]
    Tracker(#[from] crate::tracker::TrackerError),
    /// Writing an output file.
    #[error(transparent)]
    Write(#[from] crate::io::WriteError),
    /// Drawing a chart or building a report page.
    #[error(transparent)]
    Report(#[from] crate::report::ReportError),
    /// The order analysis.
    #[error(transparent)]
    Analysis(#[from] crate::signal::AnalysisError),
    /// A replication run.
    #[error(transparent)]
    Replication(#[from] crate::replication::ReplicationError),
    /// A sweep: its file, its output directory, its merge or report.
    #[error(transparent)]
    Sweep(#[from] crate::sweep::SweepError),
    /// Arguments that contradict each other.
    #[error("{0}")]
    Usage(String),
}

impl Error {
    /// Process exit status: 1 when a valid request failed while running (the
    /// integration diverged, an output could not be written), 2 for bad input.
    pub fn exit_code(&self) -> u8 {
        use crate::report::ReportError as R;
        use crate::simulation::SimulationError as S;
        match self {
            Error::Simulation(S::Solver(_) | S::Write(_)) | Error::Write(_) => 1,
            // Data a chart cannot draw came from the input; anything else
            // (font, drawing, encoding, writing) failed while running.
            Error::Report(R::InvalidInput { .. }) => 2,
            Error::Report(_) => 1,
            Error::Sweep(e) => e.exit_code(),
            _ => 2,
        }
    }
}
