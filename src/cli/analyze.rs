//! Arguments of `axlebox analyze` and `axlebox orders`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use super::RecordingArgs;

use super::TrackerArgs;

/// `axlebox analyze`
#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    #[command(flatten)]
    pub recording: RecordingArgs,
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
    /// Channel of the same recording holding the shaft speed in rpm (index
    /// or name, e.g. the simulator's `shaft_speed_rpm`).
    #[arg(long, group = "speed")]
    pub speed_channel: Option<String>,
    /// Tracker options, used when no speed option is given (the speed is
    /// then estimated from the vibration).
    #[command(flatten)]
    pub tracker: TrackerArgs,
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
    #[value(name = "computed-order-tracking", alias = "cot")]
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
