//! Shared by the tracker and CLI tests: synthetic records from the crate's
//! `synth` module, and the speed-error metric.
#![allow(dead_code)] // each test binary uses part of it

use axlebox::speed::SpeedProfile;
use axlebox::synth::{synthesize, ImpulseTrain, Modulation, NoiseLevel, ShaftHarmonic, SynthSpec};

/// The paper's resonator (Table 3): 15.0 kHz, damping ratio 0.050.
pub const RESONANCE_HZ: f64 = 15_000.0;
pub const DAMPING_RATIO: f64 = 0.05;
/// 51.2 kHz, the rig's rate (docs/paper-notes.md).
pub const FS_HZ: f64 = 51_200.0;

/// A synthetic fault record's recipe.
#[derive(Debug, Clone)]
pub struct Recipe {
    pub duration_s: f64,
    pub profile: SpeedProfile,
    /// Impacts per revolution.
    pub fault_order: f64,
    /// Amplitude modulation (order, depth): shaft 1× for an inner race, the
    /// cage order for a roller.
    pub modulation: Option<(f64, f64)>,
    /// Relative slip of each impact spacing.
    pub slip: f64,
    pub snr_db: f64,
    /// Impact amplitude ∝ speed^exponent.
    pub speed_exponent: f64,
    /// Amplitude of the shaft 1× (2× gets half), relative to the impacts'
    /// peak at the top speed.
    pub shaft_amplitude: f64,
    pub seed: u64,
}

impl Recipe {
    /// 0 dB SNR, 1 % slip, impacts following speed linearly.
    pub fn new(profile: SpeedProfile, duration_s: f64, fault_order: f64) -> Self {
        Self {
            duration_s,
            profile,
            fault_order,
            modulation: None,
            slip: 0.01,
            snr_db: 0.0,
            speed_exponent: 1.0,
            shaft_amplitude: 0.05,
            seed: 1,
        }
    }

    pub fn top_rpm(&self) -> f64 {
        (0..=400)
            .map(|k| self.profile.speed_rpm(self.duration_s * k as f64 / 400.0))
            .fold(0.0, f64::max)
    }

    /// The record's samples.
    pub fn samples(&self) -> Vec<f64> {
        let spec = SynthSpec {
            fs_hz: FS_HZ,
            duration_s: self.duration_s,
            impulses: vec![ImpulseTrain {
                order: self.fault_order,
                slip_fraction: self.slip,
                resonance_hz: RESONANCE_HZ,
                damping_ratio: DAMPING_RATIO,
                amplitude: 1.0,
                speed_exponent: self.speed_exponent,
                reference_rpm: self.top_rpm(),
                modulation: self
                    .modulation
                    .map(|(order, depth)| Modulation { order, depth }),
            }],
            shaft_harmonics: vec![
                ShaftHarmonic {
                    order: 1.0,
                    amplitude: self.shaft_amplitude,
                    phase_rad: 0.0,
                },
                ShaftHarmonic {
                    order: 2.0,
                    amplitude: 0.5 * self.shaft_amplitude,
                    phase_rad: 0.7,
                },
            ],
            noise: NoiseLevel::SnrDb {
                snr_db: self.snr_db,
            },
            seed: self.seed,
        };
        synthesize(&spec, &self.profile)
            .expect("valid recipe")
            .samples
    }
}

/// Relative RMS speed error where the true speed exceeds 20 % of its
/// maximum, first and last 5 % of the record excluded (the metric of
/// docs/validation_speed.md): sqrt(mean(((est − true)/true)²)).
pub fn rel_rms_error(
    time_s: &[f64],
    est_rpm: &[f64],
    profile: &SpeedProfile,
    duration_s: f64,
) -> f64 {
    let truth: Vec<f64> = time_s.iter().map(|&t| profile.speed_rpm(t)).collect();
    let top = truth.iter().copied().fold(0.0, f64::max);
    let (mut sum, mut count) = (0.0, 0usize);
    for ((&t, &e), &w) in time_s.iter().zip(est_rpm).zip(&truth) {
        if t < 0.05 * duration_s || t > 0.95 * duration_s || w <= 0.2 * top {
            continue;
        }
        sum += ((e - w) / w).powi(2);
        count += 1;
    }
    (sum / count.max(1) as f64).sqrt()
}

/// "p10 / p50 / p90" of the ridge z-scores, for the test logs.
pub fn z_quantiles(z: &[f64]) -> String {
    let mut v = z.to_vec();
    v.sort_by(f64::total_cmp);
    let q = |p: f64| v[((v.len() - 1) as f64 * p) as usize];
    format!(
        "z p10 {:.1} / p50 {:.1} / p90 {:.1}",
        q(0.1),
        q(0.5),
        q(0.9)
    )
}
