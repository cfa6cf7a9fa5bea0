//! Speed from a tacho (key-phasor, encoder) channel.
//!
//! Pulses are found by a Schmitt trigger: a rising edge is counted when the
//! signal crosses the upper threshold after having been below the lower one,
//! so noise riding on a slow edge cannot count it twice. Each edge is timed
//! by linear interpolation at the mid level between the two samples that
//! straddle it, and the speed between consecutive edges is
//! 60 / (pulses_per_rev · Δt) rpm, placed at the interval's midpoint.
//!
//! # References
//! - K. R. Fyfe, E. D. S. Munck, *Analysis of computed order tracking*, MSSP
//!   11 (1997) 187–205 (tacho pulse timing and its interpolation error).

use crate::rule::{ensure, positive};
use crate::speed::{SpeedProfile, Tabulated};

use super::TrackerError;

/// Levels of the channel's "low" and "high" states: these percentiles of
/// its values, robust to a few spikes and to a duty cycle far from 50 %.
const LOW_PERCENTILE: f64 = 0.02;
const HIGH_PERCENTILE: f64 = 0.98;
/// Hysteresis thresholds as fractions of the way from low to high level.
const LOWER_THRESHOLD: f64 = 0.3;
const UPPER_THRESHOLD: f64 = 0.7;

/// Speed measured by a tacho channel.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TachoSpeed {
    /// Midpoints between consecutive pulse edges, s.
    pub time_s: Vec<f64>,
    /// Mean speed over each interval, rpm.
    pub speed_rpm: Vec<f64>,
    /// Times of the rising edges, s.
    pub edges_s: Vec<f64>,
}

impl TachoSpeed {
    /// The speed as a profile (monotone cubic through the interval means).
    pub fn to_profile(&self) -> Result<SpeedProfile, TrackerError> {
        if self.time_s.len() < 2 {
            return Err(TrackerError::NoTachoPulses {
                edges: self.edges_s.len(),
            });
        }
        Ok(SpeedProfile::Tabulated(
            Tabulated::new(self.time_s.clone(), self.speed_rpm.clone())
                .expect("edge midpoints increase and speeds are positive"),
        ))
    }
}

/// Speed from the tacho channel `samples` at `fs_hz` with
/// `pulses_per_rev` pulses per shaft revolution.
pub fn tacho_speed(
    samples: &[f64],
    fs_hz: f64,
    pulses_per_rev: f64,
) -> Result<TachoSpeed, TrackerError> {
    ensure(positive(fs_hz), "fs_hz", "must be a positive number")?;
    ensure(
        positive(pulses_per_rev),
        "pulses_per_rev",
        "must be a positive number",
    )?;
    if let Some(index) = samples.iter().position(|v| !v.is_finite()) {
        return Err(TrackerError::NonFinite { index });
    }
    if samples.is_empty() {
        return Err(TrackerError::NoTachoPulses { edges: 0 });
    }
    let mut sorted = samples.to_vec();
    sorted.sort_by(f64::total_cmp);
    let pick = |q: f64| sorted[(q * (sorted.len() - 1) as f64).round() as usize];
    let (low, high) = (pick(LOW_PERCENTILE), pick(HIGH_PERCENTILE));
    let lower = low + LOWER_THRESHOLD * (high - low);
    let upper = low + UPPER_THRESHOLD * (high - low);
    let mid = 0.5 * (low + high);
    let mut edges_s = Vec::new();
    let mut armed = false;
    // Last sample index at or below the mid level, for timing the crossing.
    let mut last_below_mid = None;
    for (i, &v) in samples.iter().enumerate() {
        if v <= mid {
            last_below_mid = Some(i);
        }
        if v < lower {
            armed = true;
        } else if armed && v > upper {
            armed = false;
            if let Some(k) = last_below_mid {
                // Interpolate the mid crossing between sample k (≤ mid) and
                // k + 1 (> mid).
                let (a, b) = (samples[k], samples[k + 1]);
                let frac = if b > a { (mid - a) / (b - a) } else { 0.0 };
                edges_s.push((k as f64 + frac) / fs_hz);
            }
        }
    }
    if edges_s.len() < 2 {
        return Err(TrackerError::NoTachoPulses {
            edges: edges_s.len(),
        });
    }
    let (time_s, speed_rpm) = edges_s
        .windows(2)
        .map(|w| (0.5 * (w[0] + w[1]), 60.0 / (pulses_per_rev * (w[1] - w[0]))))
        .unzip();
    Ok(TachoSpeed {
        time_s,
        speed_rpm,
        edges_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flat_channel_has_no_pulses() {
        assert!(matches!(
            tacho_speed(&[0.0; 1000], 1000.0, 1.0),
            Err(TrackerError::NoTachoPulses { edges: 0 })
        ));
    }
}
