//! What to simulate: the `[simulation]` table of a case file, or the flags of
//! `axlebox simulate`. File units follow the paper (mm, rpm, Hz, s).

use crate::speed::SpeedSpec;

/// The paper's simulation rate, Hz (Sec. 3.3: "a sampling frequency of
/// 512000 Hz"); also the default output rate.
pub const PAPER_FS_HZ: f64 = 512_000.0;

/// Which reading of the model (see `docs/model.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VariantName {
    /// The equations as published (plain typos fixed), the paper's load path
    /// and angle rules.
    Paper,
    /// Reciprocal coupling, load through the rollers, physical fault kinematics.
    Consistent,
}

/// Fault type.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FaultName {
    /// Healthy bearing.
    None,
    /// Outer-ring (race) defect.
    Outer,
    /// Inner-ring (race) defect.
    Inner,
    /// Rolling-element defect.
    Roller,
}

/// Which of the two bearings carries the fault.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SideName {
    /// The right-end bearing (Eq. 2).
    Right,
    /// The left-end bearing (Eq. 3).
    Left,
}

/// Time integrator.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "method", rename_all = "kebab-case", deny_unknown_fields)]
pub enum IntegratorSpec {
    /// Classic fixed-step RK4.
    Rk4 {
        /// Internal step, s (default 1/512000: the paper's rate).
        #[serde(default = "default_step_s")]
        step_s: f64,
    },
    /// Adaptive Dormand–Prince 5(4) with dense output.
    DormandPrince {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance, in the state's units (m, m/s).
        atol: f64,
    },
}

fn default_step_s() -> f64 {
    1.0 / PAPER_FS_HZ
}

impl Default for IntegratorSpec {
    fn default() -> Self {
        IntegratorSpec::Rk4 {
            step_s: default_step_s(),
        }
    }
}

/// Additive measurement noise on the recorded channels.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// Signal-to-noise ratio over the record, dB (signal power of the
    /// analysed channel over noise power).
    pub snr_db: f64,
    /// How the noise amplitude varies along the record.
    pub envelope: NoiseEnvelope,
}

/// Time course of the noise amplitude.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NoiseEnvelope {
    /// Stationary white noise.
    Constant,
    /// Amplitude proportional to shaft speed: the site noise of Sec. 4.2
    /// "also underwent the same process" as the speed (Fig. 16b).
    FollowsSpeed,
}

/// A complete simulation request.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Bearing preset or bearing file (dynamic-model tables required for a
    /// file; `crh-axlebox` carries Tables 1–3).
    pub bearing: String,
    /// Model variant.
    pub variant: VariantName,
    /// Fault type.
    pub fault: FaultName,
    /// Fault width L0, mm (ignored for a healthy bearing).
    #[serde(default = "default_fault_size_mm")]
    pub fault_size_mm: f64,
    /// Faulty bearing.
    #[serde(default = "default_side")]
    pub fault_bearing: SideName,
    /// Fault centre angle, degrees (default: centre of the load zone).
    #[serde(default)]
    pub fault_angle_deg: Option<f64>,
    /// Shaft speed profile.
    pub speed: SpeedSpec,
    /// Record length, s.
    pub duration_s: f64,
    /// Output sampling rate, Hz.
    #[serde(default = "default_fs_hz")]
    pub fs_hz: f64,
    /// Integrator.
    #[serde(default)]
    pub integrator: IntegratorSpec,
    /// Optional measurement noise.
    #[serde(default)]
    pub noise: Option<NoiseSpec>,
    /// Seed of every random draw (noise).
    #[serde(default)]
    pub seed: u64,
}

fn default_fault_size_mm() -> f64 {
    1.0
}
fn default_side() -> SideName {
    SideName::Right
}
fn default_fs_hz() -> f64 {
    PAPER_FS_HZ
}
