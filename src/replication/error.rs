/// Why a replication could not run (a failed check is not an error: it is
/// reported in the summary).
#[derive(Debug, thiserror::Error)]
pub enum ReplicationError {
    /// A case file.
    #[error(transparent)]
    Case(#[from] crate::case::CaseError),
    /// Building or running a simulation.
    #[error(transparent)]
    Simulation(#[from] crate::simulation::SimulationError),
    /// The order analysis.
    #[error(transparent)]
    Analysis(#[from] crate::signal::AnalysisError),
    /// The speed tracker.
    #[error(transparent)]
    Tracker(#[from] crate::tracker::TrackerError),
    /// Writing results.
    #[error(transparent)]
    Write(#[from] crate::io::WriteError),
    /// Rendering a report.
    #[error("report: {0}")]
    Report(String),
    /// Arguments that cannot be honoured.
    #[error("{0}")]
    Usage(String),
}
