//! Replicating the paper: run the cases, evaluate their checks, and write
//! the results (`result.json` per case, `summary.json`, reports).

mod charts;
mod checks;
mod error;
mod level;
mod outcome;
mod pages;
mod rank;
mod runner;
mod schedule;
mod speed;
mod summary;

pub use charts::{Chart, RunCharts};
pub use checks::{evaluate, Results};
pub use error::ReplicationError;
pub use level::{apply_level_gates, LevelSpectrum};
pub use outcome::{
    CaseOutcome, CheckOutcome, LevelGate, RunOutcome, RunRole, SourcedAnalysis, SpeedComparison,
    SummaryCheck, Unanalysed,
};
pub use pages::write_pages;
pub use rank::spearman;
pub use runner::{analysis_options, run_all, simulate_channel, Progress, RunOptions};
pub use speed::{estimate_speed, EstimatedSpeed};
pub use summary::{replicate, select_cases, Summary, SummaryCase};
