//! Arguments of `axlebox replicate`.

use std::path::PathBuf;

use clap::Args;

/// `axlebox replicate`
#[derive(Debug, Args)]
pub struct ReplicateArgs {
    /// A case id (file stem in cases/), a case file, or `all`.
    pub case: String,
    /// Worker threads, at least 1 [default: all cores].
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
    pub jobs: Option<usize>,
    /// Output directory for result.json, reports and summary.json.
    #[arg(long, default_value = "reports")]
    pub out: PathBuf,
    /// Directory holding the case files [default: cases].
    #[arg(long)]
    pub cases_dir: Option<PathBuf>,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
}
