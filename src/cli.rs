//! Command-line arguments. clap lives here and nowhere else.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// Dynamic model of high-speed-train axle-box bearings under variable speed:
/// simulate vibration, compute order-ratio spectra, track shaft speed without
/// a tachometer, and replicate the paper's experiments.
#[derive(Debug, Parser)]
#[command(name = "axlebox", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Characteristic fault orders (per shaft revolution) of a bearing.
    Orders(OrdersArgs),
}

/// `axlebox orders`
#[derive(Debug, Args)]
pub struct OrdersArgs {
    /// Bearing preset (crh-axlebox, skf-6205, nice-mfpt, rexnord-za2115,
    /// er16k) or a bearing TOML file.
    #[arg(long)]
    pub bearing: String,
    /// Print JSON (`ftf`, `bpfo`, `bpfi`, `bsf`) instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// How to print a result.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OutputFormat {
    Text,
    Json,
}

/// Keeps `PathBuf` and `OutputFormat` imported for the subcommands that
/// follow; removed once they land.
#[allow(dead_code)]
fn _unused(_: PathBuf, _: OutputFormat) {}
