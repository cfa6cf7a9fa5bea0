//! Arguments of `axlebox sweep` and its steps.

use std::path::PathBuf;

use clap::{Args, Subcommand};

/// `axlebox sweep`
#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub command: SweepCommand,
}

/// The steps of a sweep.
#[derive(Debug, Subcommand)]
pub enum SweepCommand {
    /// Task count, estimated CPU time and disk, and the task list.
    Plan(SweepPlanArgs),
    /// Run the sweep's tasks, or one shard of them, into an output
    /// directory; a rerun skips the records that exist and verify.
    Run(SweepRunArgs),
    /// Done, missing and failed tasks of an output directory (exit 0 only
    /// when every task has its record).
    Status(SweepStatusArgs),
    /// Write DIR/manifest.csv (one row per record) and DIR/timings.csv.
    Merge(SweepMergeArgs),
    /// An HTML page of the analysis: verdict confusion matrix, verdict
    /// accuracy and speed error over two axes.
    Report(SweepReportArgs),
}

/// `axlebox sweep plan`
#[derive(Debug, Args)]
pub struct SweepPlanArgs {
    /// Sweep file (TOML).
    pub file: PathBuf,
    /// Print the plan as JSON.
    #[arg(long)]
    pub json: bool,
    /// Also size a Slurm array of this many shards.
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
    pub shards: Option<usize>,
}

/// `axlebox sweep run`
#[derive(Debug, Args)]
pub struct SweepRunArgs {
    /// Sweep file (TOML).
    pub file: PathBuf,
    /// Output directory (records/, failed/, logs/ …).
    #[arg(long)]
    pub out: PathBuf,
    /// Run shard K of N only (1 ≤ K ≤ N; task i is in shard i mod N + 1),
    /// e.g. `$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`.
    #[arg(long, value_name = "K/N", conflicts_with = "task")]
    pub shard: Option<String>,
    /// Run one task only: its 0-based index or its id.
    #[arg(long, value_name = "I|ID")]
    pub task: Option<String>,
    /// Worker threads, at least 1 [default: all cores].
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
    pub jobs: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// `axlebox sweep status`
#[derive(Debug, Args)]
pub struct SweepStatusArgs {
    /// Output directory of `sweep run`.
    pub dir: PathBuf,
    /// Hash every WAV against its JSON (reads every byte).
    #[arg(long)]
    pub verify: bool,
    /// Print the status as JSON.
    #[arg(long)]
    pub json: bool,
}

/// `axlebox sweep merge`
#[derive(Debug, Args)]
pub struct SweepMergeArgs {
    /// Output directory of `sweep run`.
    pub dir: PathBuf,
    /// Hash every WAV against its JSON before listing it.
    #[arg(long)]
    pub verify: bool,
}

/// `axlebox sweep report`
#[derive(Debug, Args)]
pub struct SweepReportArgs {
    /// Output directory of `sweep run` (with [analysis]).
    pub dir: PathBuf,
    /// Axis across the maps [default: the first axis with several values].
    #[arg(long)]
    pub x: Option<String>,
    /// Axis up the maps [default: the next axis with several values].
    #[arg(long)]
    pub y: Option<String>,
    /// The page [default: DIR/report.html].
    #[arg(long)]
    pub out: Option<PathBuf>,
}
