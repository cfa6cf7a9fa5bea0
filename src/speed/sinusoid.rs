//! Sinusoidal speed oscillation: ω(t) = mean + amplitude · sin(2π f t + φ).

use super::trig::sin_cos;
use crate::rule::{ensure, positive};

use super::SpeedError;

/// A speed oscillating about a mean; never reverses (amplitude ≤ mean).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sinusoid {
    /// Mean speed, rpm.
    pub mean_rpm: f64,
    /// Oscillation amplitude, rpm (≤ mean).
    pub amplitude_rpm: f64,
    /// Oscillation frequency, Hz.
    pub frequency_hz: f64,
    /// Phase at t = 0, rad.
    pub phase_rad: f64,
}

impl Sinusoid {
    /// Checks and builds the profile.
    pub fn new(
        mean_rpm: f64,
        amplitude_rpm: f64,
        frequency_hz: f64,
        phase_rad: f64,
    ) -> Result<Self, SpeedError> {
        ensure(positive(mean_rpm), "mean_rpm", "must be positive")?;
        ensure(
            amplitude_rpm.is_finite() && (0.0..=mean_rpm).contains(&amplitude_rpm),
            "amplitude_rpm",
            "must be between 0 and mean_rpm (the shaft may not reverse)",
        )?;
        ensure(positive(frequency_hz), "frequency_hz", "must be positive")?;
        ensure(
            phase_rad.is_finite(),
            "phase_rad",
            "must be a finite number",
        )?;
        Ok(Self {
            mean_rpm,
            amplitude_rpm,
            frequency_hz,
            phase_rad,
        })
    }

    /// (rpm, rpm/s, ∫ rpm dt in rpm·s) at `t`.
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let w = std::f64::consts::TAU * self.frequency_hz;
        // The portable sin_cos, as in Eq. 25: same bits on every CPU.
        let (s, c) = sin_cos(w * t + self.phase_rad);
        let rpm = self.mean_rpm + self.amplitude_rpm * s;
        let accel = self.amplitude_rpm * w * c;
        let area = self.mean_rpm * t + self.amplitude_rpm / w * (self.phase_rad.cos() - c);
        (rpm, accel, area)
    }
}
