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
    /// Order-ratio spectrum of a recording and a fault verdict.
    Analyze(AnalyzeArgs),
}

/// `axlebox analyze`
#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// Recording: .wav, .csv/.txt/.tsv or .mat.
    pub input: PathBuf,
    /// Channel: 0-based index or column name (default: the first).
    #[arg(long)]
    pub channel: Option<String>,
    /// MAT-file variable, `name` or `struct.field`.
    #[arg(long)]
    pub var: Option<String>,
    /// Sampling rate, Hz, for files that do not store one.
    #[arg(long)]
    pub fs_hz: Option<f64>,
    /// Bearing preset (crh-axlebox, skf-6205, nice-mfpt, rexnord-za2115,
    /// er16k) or a bearing TOML file.
    #[arg(long)]
    pub bearing: String,
    /// Constant shaft speed, rpm.
    #[arg(long, group = "speed", allow_hyphen_values = true)]
    pub speed_rpm: Option<f64>,
    /// Polynomial shaft speed `c_n,…,c_1,c_0` (rpm, t in s, highest power first).
    #[arg(
        long,
        group = "speed",
        allow_hyphen_values = true,
        value_name = "C_N,…,C_0"
    )]
    pub speed_poly: Option<String>,
    /// Tabulated shaft speed, CSV with `time_s,speed_rpm`.
    #[arg(long, group = "speed")]
    pub speed_csv: Option<PathBuf>,
    /// Demodulation band `LO,HI` in Hz (default: fast kurtogram).
    #[arg(long, value_name = "LO,HI")]
    pub band_hz: Option<String>,
    /// Order-spectrum method.
    #[arg(long, value_enum, default_value_t = MethodArg::Cot)]
    pub method: MethodArg,
    /// Healthy limit of the band RMS (input units): no fault verdict below it.
    #[arg(long)]
    pub min_band_rms: Option<f64>,
    /// Write the result as JSON here.
    #[arg(long, value_name = "OUT.json")]
    pub json: Option<PathBuf>,
    /// Write a PNG of the order spectrum into this directory.
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
}

/// `--method`
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Computed order tracking (angular resampling + FFT).
    Cot,
    /// Angle–time approach, Eqs. 20–21.
    AngleTime,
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
