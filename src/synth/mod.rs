//! Synthetic vibration with known ground truth: fault impacts locked to the
//! shaft angle, each ringing a structural resonance, plus shaft harmonics and
//! seeded Gaussian noise, under any [`SpeedProfile`].
//!
//! This is the classic phenomenological model of a localised bearing fault
//! (McFadden & Smith, *Model for the vibration produced by a single point
//! defect in a rolling element bearing*, JSV 96 (1984); Antoni & Randall,
//! *Differential diagnosis of gear and bearing faults*, J. Vib. Acoust. 124
//! (2002)): impacts at a fixed angular spacing with a small random slip,
//! optionally amplitude-modulated by a shaft-locked order (an inner-race fault
//! turning through the load zone). It is the test bench of the analysis and
//! the tracker, and a product feature: vibration whose every event is known.

mod noise;
mod render;

pub use noise::GaussianNoise;

use crate::speed::SpeedProfile;

/// A train of fault impacts.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImpulseTrain {
    /// Impacts per shaft revolution (e.g. BPFO).
    pub order: f64,
    /// Standard deviation of each impact-to-impact angle, as a fraction of the
    /// nominal spacing (roller slip; 0.01 is the usual 1 %).
    pub slip_fraction: f64,
    /// Resonance the impacts excite, Hz.
    pub resonance_hz: f64,
    /// Damping ratio of that resonance (dimensionless).
    pub damping_ratio: f64,
    /// Peak impulse-response amplitude at `reference_rpm`, signal units.
    pub amplitude: f64,
    /// Impact amplitude ∝ (speed / reference)^exponent; 2 mimics an impact
    /// energy growing with the square of the rolling speed, 0 disables it.
    pub speed_exponent: f64,
    /// Speed at which the amplitude is `amplitude`, rpm.
    pub reference_rpm: f64,
    /// Optional amplitude modulation locked to the shaft angle.
    pub modulation: Option<Modulation>,
}

/// Amplitude modulation 1 + depth·cos(order·φ) of an impulse train.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Modulation {
    /// Modulating order (1 for an inner-race fault turning with the shaft).
    pub order: f64,
    /// Modulation depth in [0, 1].
    pub depth: f64,
}

/// A sinusoid locked to the shaft angle: amplitude · sin(order·φ + phase).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftHarmonic {
    /// Order (multiple of shaft speed).
    pub order: f64,
    /// Amplitude, signal units.
    pub amplitude: f64,
    /// Phase, rad.
    #[serde(default)]
    pub phase_rad: f64,
}

/// How much noise to add.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum NoiseLevel {
    /// No noise.
    None,
    /// White Gaussian noise at this signal-to-noise ratio, dB, relative to the
    /// mean power of the noiseless signal over the record.
    SnrDb { snr_db: f64 },
    /// White Gaussian noise of this standard deviation, signal units.
    Rms { rms: f64 },
}

/// Everything that defines a synthetic record.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SynthSpec {
    /// Sampling rate, Hz.
    pub fs_hz: f64,
    /// Record length, s.
    pub duration_s: f64,
    /// Fault impact trains (none for a healthy record).
    pub impulses: Vec<ImpulseTrain>,
    /// Shaft-locked sinusoids (unbalance, misalignment).
    pub shaft_harmonics: Vec<ShaftHarmonic>,
    /// Additive noise.
    pub noise: NoiseLevel,
    /// Seed of the portable RNG (ChaCha20): same seed, same record, bit for bit.
    pub seed: u64,
}

/// One rendered impact.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Event {
    /// Impact time, s (not rounded to a sample).
    pub time_s: f64,
    /// Shaft angle at the impact, rad.
    pub angle_rad: f64,
    /// Index of the train in [`SynthSpec::impulses`].
    pub train: usize,
    /// Peak amplitude of this impact's response.
    pub amplitude: f64,
}

/// A synthetic record and its ground truth.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthRecord {
    /// Sampling rate, Hz.
    pub fs_hz: f64,
    /// The signal.
    pub samples: Vec<f64>,
    /// Every impact, in time order per train.
    pub events: Vec<Event>,
    /// Standard deviation of the added noise, signal units.
    pub noise_rms: f64,
}

/// Why a synthetic record could not be made.
#[derive(Debug, thiserror::Error)]
pub enum SynthError {
    /// A parameter breaks a rule.
    #[error("synthetic signal: `{field}` {rule}")]
    Invalid { field: &'static str, rule: String },
}

/// Renders `spec` under `speed`.
pub fn synthesize(spec: &SynthSpec, speed: &SpeedProfile) -> Result<SynthRecord, SynthError> {
    render::validate(spec)?;
    render::render(spec, speed)
}

#[cfg(test)]
mod tests;
