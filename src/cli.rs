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
    /// Simulate the 12-DOF bearing model and write its vibration (WAV or CSV)
    /// with a JSON ground-truth sidecar.
    Simulate(Box<SimulateArgs>),
    /// Run the paper's experiments (cases/*.toml), write reports, and exit
    /// non-zero when a gated check fails.
    Replicate(ReplicateArgs),
    /// Estimate the shaft speed from a vibration recording without a
    /// tachometer (multi-order comb, Viterbi ridge, phase demodulation).
    Speed(Box<SpeedArgs>),
}

/// `axlebox speed`
#[derive(Debug, Args)]
pub struct SpeedArgs {
    /// Recording: .wav, .csv/.txt/.tsv or .mat.
    pub input: PathBuf,
    /// Channel of the vibration (0-based index or column name).
    #[arg(long)]
    pub channel: Option<String>,
    /// MAT-file variable (`X105_DE_time`, `bearing.gs`).
    #[arg(long)]
    pub var: Option<String>,
    /// Sample rate, Hz, for files that do not store one.
    #[arg(long)]
    pub fs_hz: Option<f64>,
    /// Bearing preset (crh-axlebox, skf-6205, nice-mfpt, rexnord-za2115,
    /// er16k) or a bearing TOML file: its fault orders form the comb.
    #[arg(long)]
    pub bearing: String,
    /// Lowest speed to look for, rpm.
    #[arg(long, default_value_t = 60.0)]
    pub min_rpm: f64,
    /// Highest speed to look for, rpm.
    #[arg(long, default_value_t = 6000.0)]
    pub max_rpm: f64,
    /// Largest shaft acceleration to follow, rpm/s.
    #[arg(long = "max-accel", default_value_t = 1000.0)]
    pub max_accel_rpm_per_s: f64,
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
    /// Write a plot of the estimate (and reference) into this directory.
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

/// Model variant (see docs/model.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum VariantArg {
    /// The equations as published (plain typos fixed), paper's load path and angle rules.
    Paper,
    /// Reciprocal coupling, load through the rollers, physical fault kinematics.
    Consistent,
}

/// Fault type.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FaultArg {
    None,
    Outer,
    Inner,
    Roller,
}

/// Which bearing carries the fault.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SideArg {
    Right,
    Left,
}

/// Time integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IntegratorArg {
    /// Fixed-step classic Runge–Kutta 4 (step: --step-s).
    Rk4,
    /// Adaptive Dormand–Prince 5(4) with dense output (--rtol, --atol).
    Dopri5,
}

/// Time course of the added noise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum NoiseEnvelopeArg {
    Constant,
    FollowsSpeed,
}

/// `axlebox simulate`
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Take the simulation from a case file's [simulation] table; the flags
    /// below override it.
    #[arg(long)]
    pub case: Option<PathBuf>,
    /// Bearing preset or bearing TOML file with the dynamic-model tables
    /// [default: crh-axlebox].
    #[arg(long)]
    pub bearing: Option<String>,
    /// Fault type [default: outer].
    #[arg(long, value_enum)]
    pub fault: Option<FaultArg>,
    /// Fault width L0, mm [default: 1.0].
    #[arg(long)]
    pub fault_size_mm: Option<f64>,
    /// Bearing with the fault [default: right].
    #[arg(long, value_enum)]
    pub fault_bearing: Option<SideArg>,
    /// Fault centre angle, degrees [default: load-zone centre, 270].
    #[arg(long)]
    pub fault_angle_deg: Option<f64>,
    /// Speed profile: eq25 | eq25-continuous | const:RPM | poly:c4,c3,c2,c1,c0 |
    /// csv:FILE | sine:MEAN_RPM,AMPLITUDE_RPM,FREQ_HZ [default: eq25].
    #[arg(long)]
    pub speed: Option<String>,
    /// Record length, s [default: 7.5].
    #[arg(long)]
    pub duration_s: Option<f64>,
    /// Output sampling rate, Hz [default: 512000].
    #[arg(long)]
    pub fs_hz: Option<f64>,
    /// Model variant [default: paper].
    #[arg(long, value_enum)]
    pub variant: Option<VariantArg>,
    /// Integrator [default: rk4].
    #[arg(long, value_enum)]
    pub integrator: Option<IntegratorArg>,
    /// RK4 internal step, s [default: 1/512000].
    #[arg(long)]
    pub step_s: Option<f64>,
    /// Dormand–Prince relative tolerance [default: 1e-6].
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Dormand–Prince absolute tolerance, state units (m, m/s) [default: 1e-12].
    #[arg(long)]
    pub atol: Option<f64>,
    /// Add Gaussian measurement noise at this SNR, dB.
    #[arg(long)]
    pub snr_db: Option<f64>,
    /// Noise envelope [default: follows-speed].
    #[arg(long, value_enum)]
    pub noise_envelope: Option<NoiseEnvelopeArg>,
    /// Seed of the noise generator [default: 0].
    #[arg(long)]
    pub seed: Option<u64>,
    /// Output WAV (multi-channel float32); the sidecar goes beside it as .json.
    #[arg(long)]
    pub out: PathBuf,
    /// Write CSV instead of WAV.
    #[arg(long)]
    pub csv: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// `axlebox replicate`
#[derive(Debug, Args)]
pub struct ReplicateArgs {
    /// A case id (file stem in cases/), a case file, or `all`.
    pub case: String,
    /// Worker threads [default: all cores].
    #[arg(long)]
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
