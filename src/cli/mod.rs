//! Command-line arguments, one file per subcommand. clap lives here and
//! nowhere else.

use clap::{Parser, Subcommand};

mod analyze;
mod recording;
mod replicate;
mod simulate;
mod speed;
mod sweep;

pub use analyze::{AnalyzeArgs, MethodArg, OrdersArgs};
pub use recording::RecordingArgs;
pub use replicate::ReplicateArgs;
pub use simulate::{FaultArg, IntegratorArg, NoiseEnvelopeArg, SideArg, SimulateArgs, VariantArg};
pub use speed::{KnownFaultArg, SpeedArgs, TrackerArgs};
pub use sweep::{
    SweepArgs, SweepCommand, SweepMergeArgs, SweepPlanArgs, SweepReportArgs, SweepRunArgs,
    SweepStatusArgs,
};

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
