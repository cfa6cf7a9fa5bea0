//! Measurement ("site") noise on simulated channels.
//!
//! Sec. 4.2 adds noise extracted from the rig to the model output, and notes
//! that its amplitude "underwent the same process" as the speed. We model it
//! as white Gaussian noise whose standard deviation is either constant or
//! proportional to the shaft speed, scaled so that the record's SNR (clean
//! channel power over noise power) is the stated one.

use super::channels::{ACCELERATION_CHANNELS, CHANNELS};
use super::{NoiseEnvelope, NoiseSpec, SimulationError};
use crate::synth::GaussianNoise;

/// Index of the true-speed channel in a frame.
const SPEED_CHANNEL: usize = CHANNELS.len() - 2;

/// Running sums over a record needed to scale the noise.
#[derive(Debug, Clone, Default)]
pub struct PowerTally {
    frames: u64,
    square_sums: [f64; ACCELERATION_CHANNELS],
    speed_square_sum: f64,
    max_speed_rpm: f64,
}

impl PowerTally {
    /// Adds one frame (in `CHANNELS` order).
    pub fn add(&mut self, frame: &[f64]) {
        self.frames += 1;
        for (s, v) in self.square_sums.iter_mut().zip(frame) {
            *s += v * v;
        }
        let w = frame[SPEED_CHANNEL];
        self.speed_square_sum += w * w;
        self.max_speed_rpm = self.max_speed_rpm.max(w);
    }

    /// Mean square of acceleration channel `c`.
    pub fn power(&self, c: usize) -> f64 {
        self.square_sums[c] / self.frames.max(1) as f64
    }
}

/// Noise scale per channel and the envelope rule.
#[derive(Debug, Clone)]
pub struct NoisePlan {
    envelope: NoiseEnvelope,
    max_speed_rpm: f64,
    sigmas: [f64; ACCELERATION_CHANNELS],
    seed: u64,
}

impl NoisePlan {
    /// Scales the noise of every acceleration channel to `spec.snr_db`.
    pub fn new(spec: &NoiseSpec, seed: u64, tally: &PowerTally) -> Result<Self, SimulationError> {
        if !spec.snr_db.is_finite() {
            return Err(SimulationError::Invalid {
                field: "noise.snr_db",
                rule: "must be a finite number".into(),
            });
        }
        let mean_gain_sq = match spec.envelope {
            NoiseEnvelope::Constant => 1.0,
            NoiseEnvelope::FollowsSpeed => {
                if tally.max_speed_rpm <= 0.0 {
                    return Err(SimulationError::Invalid {
                        field: "noise.envelope",
                        rule: "follows-speed needs a shaft that turns".into(),
                    });
                }
                tally.speed_square_sum / (tally.frames as f64 * tally.max_speed_rpm.powi(2))
            }
        };
        let snr = 10f64.powf(spec.snr_db / 10.0);
        let mut sigmas = [0.0; ACCELERATION_CHANNELS];
        for (c, s) in sigmas.iter_mut().enumerate() {
            *s = (tally.power(c) / (snr * mean_gain_sq)).sqrt();
        }
        Ok(Self {
            envelope: spec.envelope,
            max_speed_rpm: tally.max_speed_rpm,
            sigmas,
            seed,
        })
    }

    /// Noise standard deviation of channel `c` at full speed.
    pub fn sigma_at_max_speed(&self, c: usize) -> f64 {
        self.sigmas[c]
    }

    /// All channels' full-speed standard deviations.
    pub fn sigmas(&self) -> &[f64] {
        &self.sigmas
    }

    /// Noise amplitude factor at shaft speed `speed_rpm`.
    pub fn envelope_gain(&self, speed_rpm: f64) -> f64 {
        match self.envelope {
            NoiseEnvelope::Constant => 1.0,
            NoiseEnvelope::FollowsSpeed => speed_rpm / self.max_speed_rpm,
        }
    }

    /// One independent normal stream per acceleration channel.
    pub fn streams(&self) -> Vec<GaussianNoise> {
        (0..ACCELERATION_CHANNELS)
            .map(|c| GaussianNoise::with_stream(self.seed, c as u64))
            .collect()
    }

    /// Adds this plan's noise for channel `c` to a whole in-memory channel,
    /// drawing exactly what the file writer draws for that channel.
    pub fn add_to_channel(&self, c: usize, samples: &mut [f64], speed_rpm: impl Fn(usize) -> f64) {
        let mut stream = GaussianNoise::with_stream(self.seed, c as u64);
        for (i, v) in samples.iter_mut().enumerate() {
            *v += self.sigmas[c] * self.envelope_gain(speed_rpm(i)) * stream.next_normal();
        }
    }
}
