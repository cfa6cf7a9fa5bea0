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
    Analyze(Box<AnalyzeArgs>),
    /// Simulate the 12-DOF bearing model and write its vibration (WAV or CSV)
    /// with a JSON ground-truth sidecar.
    Simulate(Box<SimulateArgs>),
    /// Run the paper's experiments (cases/*.toml), write reports, and exit
    /// non-zero when a gated check fails.
    Replicate(ReplicateArgs),
    /// Estimate the shaft speed from a vibration recording without a
    /// tachometer (multi-order comb, Viterbi ridge, phase demodulation).
    Speed(Box<SpeedArgs>),
    /// Many records from a sweep file of axes: plan them, run them (on one
    /// machine or as a Slurm array shard), check, merge and map them.
    Sweep(SweepArgs),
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
    /// Integrator [default: a case file's, else dopri5 at rtol 3e-4, atol
    /// 1e-12 and a 20 µs step cap, the cases' own: three times as accurate
    /// as rk4 at 1/512000 s with 44 % of its evaluations]. The flags of the
    /// other integrator are refused.
    #[arg(long, value_enum)]
    pub integrator: Option<IntegratorArg>,
    /// RK4 internal step, s [default: 1/512000].
    #[arg(long)]
    pub step_s: Option<f64>,
    /// Dormand–Prince relative tolerance [default: 3e-4].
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
