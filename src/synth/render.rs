//! Rendering of a [`SynthSpec`]: events in the angle domain, responses in time.

use super::{Event, GaussianNoise, NoiseLevel, SynthError, SynthRecord, SynthSpec};
use crate::speed::{SpeedProfile, RAD_S_PER_RPM};

/// An impulse response is cut where its envelope has decayed to this fraction
/// of its peak (−80 dB): below any noise floor a test uses.
pub(super) const RESPONSE_CUTOFF: f64 = 1e-4;

/// No inter-impact angle is shorter than this fraction of the nominal one,
/// whatever the slip draw, so impacts keep their order.
const MIN_SPACING_FRACTION: f64 = 0.1;

pub(super) fn validate(spec: &SynthSpec) -> Result<(), SynthError> {
    let bad = |field, rule: &str| {
        Err(SynthError::Invalid {
            field,
            rule: rule.to_string(),
        })
    };
    if !(spec.fs_hz.is_finite() && spec.fs_hz > 0.0) {
        return bad("fs_hz", "must be positive");
    }
    if !(spec.duration_s.is_finite() && spec.duration_s > 0.0) {
        return bad("duration_s", "must be positive");
    }
    for t in &spec.impulses {
        if !(t.order.is_finite() && t.order > 0.0) {
            return bad("order", "must be positive");
        }
        if !(0.0..=0.5).contains(&t.slip_fraction) {
            return bad("slip_fraction", "must be in [0, 0.5]");
        }
        if !(t.resonance_hz > 0.0 && t.resonance_hz < 0.5 * spec.fs_hz) {
            return bad("resonance_hz", "must be between 0 and fs_hz / 2");
        }
        if !(t.damping_ratio > 0.0 && t.damping_ratio < 1.0) {
            return bad("damping_ratio", "must be in (0, 1)");
        }
        if !t.amplitude.is_finite() || !t.speed_exponent.is_finite() {
            return bad("amplitude", "and speed_exponent must be finite");
        }
        if !(t.reference_rpm.is_finite() && t.reference_rpm > 0.0) {
            return bad("reference_rpm", "must be positive");
        }
        if let Some(m) = t.modulation {
            if !(0.0..=1.0).contains(&m.depth) || !m.order.is_finite() {
                return bad("modulation", "needs a finite order and a depth in [0, 1]");
            }
        }
    }
    match spec.noise {
        NoiseLevel::SnrDb { snr_db } if !snr_db.is_finite() => bad("snr_db", "must be finite"),
        NoiseLevel::Rms { rms } if !(rms.is_finite() && rms >= 0.0) => {
            bad("rms", "must be a non-negative number")
        }
        _ => Ok(()),
    }
}

pub(super) fn render(spec: &SynthSpec, speed: &SpeedProfile) -> Result<SynthRecord, SynthError> {
    let n = (spec.duration_s * spec.fs_hz).round() as usize;
    let dt = 1.0 / spec.fs_hz;
    let mut x = vec![0.0; n];
    let mut rng = GaussianNoise::new(spec.seed);
    let end_angle = speed.state(spec.duration_s).angle_rad;

    for h in &spec.shaft_harmonics {
        for (i, xi) in x.iter_mut().enumerate() {
            let phi = speed.state(i as f64 * dt).angle_rad;
            *xi += h.amplitude * (h.order * phi + h.phase_rad).sin();
        }
    }

    let mut events = Vec::new();
    for (train_index, train) in spec.impulses.iter().enumerate() {
        let spacing = std::f64::consts::TAU / train.order;
        // A random starting phase within the first spacing: no impact sits at
        // a special angle by construction.
        let mut angle = spacing * (0.5 + 0.5 * rng.next_normal().tanh());
        let mut t_from = 0.0;
        let omega = std::f64::consts::TAU * train.resonance_hz;
        let decay = train.damping_ratio * omega;
        let omega_d = omega * (1.0 - train.damping_ratio.powi(2)).sqrt();
        let length = ((-RESPONSE_CUTOFF.ln()) / decay * spec.fs_hz).ceil() as usize;
        // Per-sample rotation of the decaying phasor exp((−ζω + iω_d)·dt).
        let (step_s, step_c) = (omega_d * dt).sin_cos();
        let step_mag = (-decay * dt).exp();
        while angle <= end_angle {
            let Some(t) = speed.time_at_angle(angle, t_from, spec.duration_s) else {
                break;
            };
            let state = speed.state(t);
            let speed_ratio = state.speed_rad_s / (train.reference_rpm * RAD_S_PER_RPM);
            let mut amplitude = train.amplitude * speed_ratio.max(0.0).powf(train.speed_exponent);
            if let Some(m) = train.modulation {
                amplitude *= 1.0 + m.depth * (m.order * state.angle_rad).cos();
            }
            events.push(Event {
                time_s: t,
                angle_rad: angle,
                train: train_index,
                amplitude,
            });
            let first = (t * spec.fs_hz).ceil() as usize;
            if first < n && amplitude != 0.0 {
                let tau0 = first as f64 / spec.fs_hz - t;
                let mag0 = amplitude * (-decay * tau0).exp();
                let (s0, c0) = (omega_d * tau0).sin_cos();
                let (mut re, mut im) = (mag0 * c0, mag0 * s0);
                for xi in &mut x[first..(first + length).min(n)] {
                    *xi += im;
                    let re_next = step_mag * (re * step_c - im * step_s);
                    im = step_mag * (re * step_s + im * step_c);
                    re = re_next;
                }
            }
            t_from = t;
            let jitter = (1.0 + train.slip_fraction * rng.next_normal()).max(MIN_SPACING_FRACTION);
            angle += spacing * jitter;
        }
    }

    let noise_rms = match spec.noise {
        NoiseLevel::None => 0.0,
        NoiseLevel::Rms { rms } => rms,
        NoiseLevel::SnrDb { snr_db } => {
            let power = x.iter().map(|v| v * v).sum::<f64>() / n.max(1) as f64;
            if power == 0.0 {
                return Err(SynthError::Invalid {
                    field: "snr_db",
                    rule: "is undefined for a silent signal; give the noise as `rms`".into(),
                });
            }
            (power / 10f64.powf(snr_db / 10.0)).sqrt()
        }
    };
    if noise_rms > 0.0 {
        for xi in &mut x {
            *xi += noise_rms * rng.next_normal();
        }
    }
    Ok(SynthRecord {
        fs_hz: spec.fs_hz,
        samples: x,
        events,
        noise_rms,
    })
}
