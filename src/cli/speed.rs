//! Arguments of `axlebox speed` and the tracker flags `analyze` shares.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use super::RecordingArgs;

/// `axlebox speed`
#[derive(Debug, Args)]
pub struct SpeedArgs {
    #[command(flatten)]
    pub recording: RecordingArgs,
    #[command(flatten)]
    pub tracker: TrackerArgs,
    /// Fit a polynomial of this degree to the confident part (the paper
    /// fits quartics: 4) and add a `fitted_rpm` column.
    #[arg(long)]
    pub fit_degree: Option<usize>,
    /// Output CSV: `time_s,speed_rpm,confidence[,fitted_rpm]`.
    #[arg(long)]
    pub out: PathBuf,
    /// Write fit coefficients and summary statistics as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write charts into this directory: `speed.png` (the estimate, its fit,
    /// the reference, speed jumps, rows that are not confident) and
    /// `confidence.png` (each row's confidence).
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Reference speed CSV (`time_s,speed_rpm`) to compare with.
    #[arg(long, conflicts_with = "tacho_channel")]
    pub truth_csv: Option<PathBuf>,
    /// Channel holding tacho pulses: its speed is the reference.
    #[arg(long)]
    pub tacho_channel: Option<String>,
    /// Tacho pulses per shaft revolution.
    #[arg(long, default_value_t = 1.0)]
    pub pulses_per_rev: f64,
}

/// Options of the tacholess speed tracker, shared by `speed` and `analyze`.
#[derive(Debug, Args)]
pub struct TrackerArgs {
    /// Lowest speed to look for, rpm.
    #[arg(long, default_value_t = 60.0)]
    pub min_rpm: f64,
    /// Highest speed to look for, rpm.
    #[arg(long, default_value_t = 6000.0)]
    pub max_rpm: f64,
    /// Largest shaft acceleration to follow, rpm/s.
    // Eq. 25's sine stage reaches 1257 rpm/s: the default follows it.
    #[arg(long = "max-accel", default_value_t = 2000.0)]
    pub max_accel_rpm_per_s: f64,
    /// The fault the record is known to carry (a seeded-fault rig): the comb
    /// then scores only that family and the shaft lines. Needed when the
    /// record shows a fault comb and no shaft line, since the fault combs
    /// are scale copies of each other.
    #[arg(long, value_enum)]
    pub known_fault: Option<KnownFaultArg>,
}

/// A fault family for `--known-fault`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum KnownFaultArg {
    /// Outer race: BPFO.
    Outer,
    /// Inner race: BPFI.
    Inner,
    /// Rolling element striking both races: 2×BSF (its name in JSON,
    /// `roller-both-races`, is accepted too).
    #[value(alias = "roller-both-races")]
    Roller,
    /// Rolling element at its spin order BSF (the paper's literal roller rule).
    RollerSpin,
}
