//! Replicating the paper: run the cases, evaluate their checks, and write
//! the results (`result.json` per case, `summary.json`, reports).

mod charts;
mod checks;
mod error;
mod outcome;
mod pages;
mod runner;
mod schedule;
mod speed;
mod summary;

pub use charts::{Chart, RunCharts};
pub use checks::{case_family, evaluate, Results};
pub use error::ReplicationError;
pub use outcome::{CaseOutcome, CheckOutcome, RunOutcome, SpeedComparison};
pub use pages::write_pages;
pub use runner::{run_all, simulate_channel, Progress, RunOptions};
pub use speed::{estimate_speed, scored_rel_rms, EstimatedSpeed};
pub use summary::{replicate, select_cases, Summary, SummaryCase, SummaryCheck};
