//! What to simulate: the `[simulation]` table of a case file, or the flags of
//! `axlebox simulate`. File units follow the paper (mm, rpm, Hz, s).

use crate::bearing::{Family, FaultLine};
use crate::model::{fault_line, Side, Variant};
use crate::solver::Method;
use crate::speed::SpeedSpec;

/// The paper's simulation rate, Hz (Sec. 3.3: "a sampling frequency of
/// 512000 Hz"); also the default output rate.
pub const PAPER_FS_HZ: f64 = 512_000.0;

/// Default Dormand–Prince relative tolerance: the cases'. Over the full
/// 7.5 s Eq. 25 outer case it is three times as accurate as RK4 at
/// 1/512000 s (relative RMS difference from RK4 at 1/16 of that step:
/// 5.9e-3 against 1.8e-2) with 44 % of its right-hand-side evaluations
/// (6.80 M against 15.36 M); tighter values buy little, as the reference's
/// own error floor is 1.2e-3 (`docs/model.md`, "Integrator choice").
pub const DEFAULT_DOPRI_RTOL: f64 = 3e-4;
/// Default Dormand–Prince absolute tolerance, m and m/s: contact
/// deflections are ~0.04–1 µm, so 1e-12 m resolves them to 1e-4–1e-6.
pub const DEFAULT_DOPRI_ATOL: f64 = 1e-12;
/// Default Dormand–Prince step cap, s: well inside the ~95 µs a roller takes
/// to cross a 1 mm outer-race fault at 2000 rpm, and under a third of the
/// 15 kHz resonator's period. Where a fault passage is shorter, the solver
/// lowers the cap below it (`OdeSystem::shortest_piece_s`).
pub const DEFAULT_DOPRI_MAX_STEP_S: f64 = 2e-5;

/// The integrator of a simulation that names none, and of every case file:
/// Dormand–Prince at [`DEFAULT_DOPRI_RTOL`], [`DEFAULT_DOPRI_ATOL`] and
/// [`DEFAULT_DOPRI_MAX_STEP_S`], chosen over RK4 by measured speed at
/// equal (here, three times better) accuracy.
pub fn default_integrator() -> Method {
    let mut method = Method::dormand_prince(DEFAULT_DOPRI_RTOL, DEFAULT_DOPRI_ATOL);
    if let Method::DormandPrince { max_step_s, .. } = &mut method {
        *max_step_s = DEFAULT_DOPRI_MAX_STEP_S;
    }
    method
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
    #[serde(default)]
    pub variant: Variant,
    /// Fault family, or `"none"` for a healthy bearing.
    #[serde(with = "crate::bearing::or_none")]
    pub fault: Option<Family>,
    /// Fault width L0, mm (ignored for a healthy bearing).
    #[serde(default = "default_fault_size_mm")]
    pub fault_size_mm: f64,
    /// Faulty bearing.
    #[serde(default)]
    pub fault_bearing: Side,
    /// Fault centre angle, degrees (default: centre of the load zone).
    pub fault_angle_deg: Option<f64>,
    /// Shaft speed profile.
    pub speed: SpeedSpec,
    /// Record length, s.
    pub duration_s: f64,
    /// Output sampling rate, Hz.
    #[serde(default = "default_fs_hz")]
    pub fs_hz: f64,
    /// Integrator (default: [`default_integrator`]).
    #[serde(default = "default_integrator")]
    pub integrator: Method,
    /// Optional measurement noise.
    pub noise: Option<NoiseSpec>,
    /// Seed of every random draw (noise).
    #[serde(default)]
    pub seed: u64,
}

impl SimulationSpec {
    /// The line this run's fault shows under its variant's kinematics
    /// (`None` when healthy).
    pub fn fault_line(&self) -> Option<FaultLine> {
        self.fault
            .map(|f| fault_line(f, self.variant.rules().kinematics))
    }
}

/// A bare request: the paper's Sec. 3.3 run, an outer-ring fault of
/// L0 = 1 mm on the right bearing under the Eq. 25 profile for 7.5 s at
/// the paper's 512 kHz, without noise, integrated by
/// [`default_integrator`].
impl Default for SimulationSpec {
    fn default() -> Self {
        SimulationSpec {
            bearing: "crh-axlebox".into(),
            variant: Variant::Paper,
            fault: Some(Family::Outer),
            fault_size_mm: default_fault_size_mm(),
            fault_bearing: Side::Right,
            fault_angle_deg: None,
            speed: SpeedSpec::Eq25,
            duration_s: 7.5,
            fs_hz: default_fs_hz(),
            integrator: default_integrator(),
            noise: None,
            seed: 0,
        }
    }
}

fn default_fault_size_mm() -> f64 {
    1.0
}
fn default_fs_hz() -> f64 {
    PAPER_FS_HZ
}
