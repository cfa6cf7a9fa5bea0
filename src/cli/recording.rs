//! The recording and bearing arguments `analyze` and `speed` share.

use std::path::PathBuf;

use clap::Args;

/// Which recording, which channel of it, and which bearing's orders.
#[derive(Debug, Args)]
pub struct RecordingArgs {
    /// Recording: .wav, .csv/.txt/.tsv or .mat.
    pub input: PathBuf,
    /// Channel of the vibration: 0-based index or column name (default: the
    /// first).
    #[arg(long)]
    pub channel: Option<String>,
    /// MAT-file variable, `name` or `struct.field` (`X105_DE_time`,
    /// `bearing.gs`).
    #[arg(long)]
    pub var: Option<String>,
    /// Sample rate, Hz, for files that do not store one.
    #[arg(long)]
    pub fs_hz: Option<f64>,
    /// Bearing preset (crh-axlebox, skf-6205, nice-mfpt, rexnord-za2115,
    /// er16k) or a bearing TOML file: its fault orders are the ones looked
    /// for.
    #[arg(long)]
    pub bearing: String,
}
