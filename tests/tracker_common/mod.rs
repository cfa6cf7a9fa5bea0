//! Test-signal generator for the tracker's tests, until the crate's own
//! `synth` module lands: impacts locked to the shaft angle at a fault order
//! with random slip, each ringing a resonance, amplitude following speed,
//! shaft harmonics, and Gaussian noise at a given SNR.
#![allow(dead_code)] // each test binary uses part of it

use axlebox::speed::SpeedProfile;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// One synthetic record's recipe.
#[derive(Debug, Clone)]
pub struct Recipe {
    pub fs_hz: f64,
    pub duration_s: f64,
    pub profile: SpeedProfile,
    /// Impacts per shaft revolution.
    pub fault_order: f64,
    /// Amplitude modulation of the impacts at this order (shaft 1× for an
    /// inner-race fault, cage order for a roller), depth 0.5; `None` = none.
    pub modulation_order: Option<f64>,
    /// Standard deviation of each impact interval, fraction of its nominal
    /// length (random slip, cumulative).
    pub slip: f64,
    pub snr_db: f64,
    pub resonance_hz: f64,
    pub damping_ratio: f64,
    /// RMS of the shaft 1× and 2× components relative to the impacts' RMS
    /// at full speed.
    pub shaft_ratio: f64,
    pub seed: u64,
}

impl Recipe {
    pub fn new(profile: SpeedProfile, duration_s: f64, fault_order: f64) -> Self {
        Self {
            fs_hz: 51_200.0,
            duration_s,
            profile,
            fault_order,
            modulation_order: None,
            slip: 0.01,
            snr_db: 0.0,
            resonance_hz: 15_000.0,
            damping_ratio: 0.05,
            shaft_ratio: 0.3,
            seed: 1,
        }
    }
}

pub fn gauss(rng: &mut ChaCha8Rng) -> f64 {
    let u1 = (rng.next_u64() as f64 + 1.0) / (u64::MAX as f64 + 2.0);
    let u2 = rng.next_u64() as f64 / u64::MAX as f64;
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Samples of the record.
pub fn generate(r: &Recipe) -> Vec<f64> {
    let n = (r.duration_s * r.fs_hz).round() as usize;
    let mut rng = ChaCha8Rng::seed_from_u64(r.seed);
    let rev: Vec<f64> = (0..n)
        .map(|i| r.profile.revolutions(i as f64 / r.fs_hz))
        .collect();
    let top_rpm = (0..200)
        .map(|k| r.profile.speed_rpm(r.duration_s * k as f64 / 199.0))
        .fold(0.0, f64::max);
    let mut impacts = vec![0.0; n];
    let wr = std::f64::consts::TAU * r.resonance_hz;
    let decay = r.damping_ratio * wr;
    let wd = wr * (1.0 - r.damping_ratio.powi(2)).sqrt();
    let ring_len = ((1e-3f64).ln().abs() / decay * r.fs_hz).ceil() as usize;
    let mut theta = 0.0;
    let mut i = 0usize;
    let total = rev[n - 1];
    loop {
        theta += (1.0 + r.slip * gauss(&mut rng)) / r.fault_order;
        if theta >= total {
            break;
        }
        while rev[i + 1] < theta {
            i += 1;
        }
        let frac = (theta - rev[i]) / (rev[i + 1] - rev[i]);
        let t0 = (i as f64 + frac) / r.fs_hz;
        let speed = r.profile.speed_rpm(t0) / top_rpm;
        let m = r
            .modulation_order
            .map_or(1.0, |o| 1.0 - 0.5 * (0.5 - 0.5 * (std::f64::consts::TAU * o * theta).cos()));
        let a = speed * m;
        for k in i + 1..(i + 1 + ring_len).min(n) {
            let tau = k as f64 / r.fs_hz - t0;
            impacts[k] += a * (-decay * tau).exp() * (wd * tau).sin();
        }
    }
    let impact_rms_full = {
        // RMS of the impacts where the speed is highest, as a reference.
        let p: f64 = impacts.iter().map(|v| v * v).sum::<f64>() / n as f64;
        p.sqrt()
    };
    let mut x: Vec<f64> = impacts;
    for (k, v) in x.iter_mut().enumerate() {
        let t = k as f64 / r.fs_hz;
        let s = (r.profile.speed_rpm(t) / top_rpm).powi(2);
        let ph = std::f64::consts::TAU * rev[k];
        *v += r.shaft_ratio * impact_rms_full * s * (ph.sin() + 0.5 * (2.0 * ph + 0.7).sin());
    }
    let p_sig: f64 = x.iter().map(|v| v * v).sum::<f64>() / n as f64;
    let sigma = (p_sig / 10f64.powf(r.snr_db / 10.0)).sqrt();
    for v in x.iter_mut() {
        *v += sigma * gauss(&mut rng);
    }
    x
}

/// Relative RMS speed error where the true speed exceeds 20 % of its
/// maximum, first and last 5 % of the record excluded (the acceptance
/// metric): sqrt(mean(((est − true)/true)²)).
pub fn rel_rms_error(time_s: &[f64], est_rpm: &[f64], profile: &SpeedProfile, duration_s: f64) -> f64 {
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
