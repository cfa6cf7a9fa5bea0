//! Arguments of `axlebox simulate`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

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
