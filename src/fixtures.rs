//! Test signals whose properties are known in closed form, shared by the
//! unit tests of the signal and tracker modules.

use std::f64::consts::TAU;

/// An amplitude-modulated tone, (1 + depth · cos 2π·f_m·t) · cos 2π·f_c·t:
/// its envelope is exactly the modulating factor while the carrier lies
/// above the modulation's bandwidth (Bedrosian's theorem).
#[derive(Debug, Clone, Copy)]
pub struct AmTone {
    /// Carrier frequency, Hz.
    pub carrier_hz: f64,
    /// Modulating frequency, Hz.
    pub modulation_hz: f64,
    /// Modulation depth, 0..1.
    pub depth: f64,
}

impl AmTone {
    /// The tone with its carrier, modulating frequency (Hz) and depth.
    pub fn new(carrier_hz: f64, modulation_hz: f64, depth: f64) -> Self {
        AmTone {
            carrier_hz,
            modulation_hz,
            depth,
        }
    }

    /// The envelope at `time_s`.
    pub fn envelope(&self, time_s: f64) -> f64 {
        1.0 + self.depth * (TAU * self.modulation_hz * time_s).cos()
    }

    /// The tone at `time_s`.
    pub fn at(&self, time_s: f64) -> f64 {
        self.envelope(time_s) * (TAU * self.carrier_hz * time_s).cos()
    }

    /// `n` samples at `fs_hz`, from t = 0.
    pub fn samples(&self, n: usize, fs_hz: f64) -> Vec<f64> {
        (0..n).map(|i| self.at(i as f64 / fs_hz)).collect()
    }
}
