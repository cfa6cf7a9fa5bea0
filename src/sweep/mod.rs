//! Sweeps: many simulated records from one file of axes, on one machine or
//! as a Slurm job array, resumable, checksummed, with a manifest that is
//! the same bytes whatever the shard layout.
//!
//! - [`load_sweep`] reads a sweep file: a case's `[simulation]` table as the
//!   base, `[axes]` whose values multiply out into [`Task`]s with stable
//!   ids, and an optional `[analysis]` ([`SweepAnalysis`]) run on each
//!   record.
//! - [`estimate_sweep`] prices the tasks (`sweep plan`).
//! - [`run_sweep`] runs a [`Selection`] of them into a [`Layout`]
//!   (`sweep run`): whole records or `failed/` entries, nothing partial.
//! - [`scan`] says where each task stands (`sweep status`), [`merge`]
//!   writes the manifest and the timings (`sweep merge`), [`write_report`]
//!   the robustness maps (`sweep report`).
//!
//! `docs/sweeps.md` describes the file format, the directory and Slurm use.

mod analysis;
mod axes;
mod cost;
mod digest;
mod error;
mod file;
mod layout;
mod lock;
mod manifest;
mod maps;
mod outcome;
mod plan;
mod produce;
mod record;
mod report;
mod run;
mod runlog;
mod shard;
mod status;
mod task;

pub use analysis::{KnownFault, OrdersRun, SweepAnalysis, Switch};
pub use axes::{Axes, Axis, Snr};
pub use cost::{estimate_sweep, Estimate, TaskEstimate};
pub use digest::{sha256_file, sha256_hex};
pub use error::SweepError;
pub use file::{load_sweep, Sweep, SweepFile};
pub use layout::Layout;
pub use manifest::{manifest_row, merge, verdict_text, MANIFEST_COLUMNS, TIMING_COLUMNS};
pub use outcome::{AnalysisOutcome, FamilyLines, OrdersOutcome, SpeedUsed, TrackerOutcome};
pub use plan::{plan, Plan, PlannedSweep, PlannedTask, ShardPlan, Totals};
pub use record::{Depth, FailureDoc, Labels, RecordDoc, RecordFile, SweepStamp};
pub use report::{choose_axes, write_report, MapAxes};
pub use run::{run_sweep, Progress, RunOptions, RunSummary, TaskFailure};
pub use runlog::RunLog;
pub use shard::{shard_of, Selection, TaskRef};
pub use status::{scan, Status, TaskState};
pub use task::{speed_label, Task, TaskParams, ID_HEX_DIGITS};

#[cfg(test)]
mod tests;
