//! Shaft angle at every sample, the stretches fast enough to analyse, and
//! resampling onto a uniform shaft-angle grid.
//!
//! The angle is the speed profile's exact integral
//! ([`SpeedProfile::state`]), never a sum over samples.

use crate::speed::SpeedProfile;

use super::AnalysisError;

/// Shaft angle of every sample and where the shaft turns fast enough.
///
/// The angle of sample i is evaluated from the profile when asked for
/// ([`Self::rev`]) rather than stored: a stored angle per sample was a
/// record-length buffer held through the whole analysis (31 MB for 7.5 s
/// at 512 kHz), and the exact integral is cheap beside the filtering.
#[derive(Debug, Clone, PartialEq)]
pub struct AngleTrack<'a> {
    /// Sampling rate, Hz.
    pub fs_hz: f64,
    /// The shaft speed the angles come from.
    speed: &'a SpeedProfile,
    /// Samples in the record.
    pub n: usize,
    /// Highest shaft speed over the record, Hz (rev/s).
    pub max_speed_hz: f64,
    /// Lowest shaft speed over the record, Hz.
    pub min_speed_hz: f64,
    /// Lowest shaft speed inside the kept stretches, Hz.
    pub min_kept_speed_hz: f64,
    /// Half-open sample ranges `[start, end)` where the speed is at least
    /// the threshold, in time order.
    pub kept: Vec<(usize, usize)>,
}

impl<'a> AngleTrack<'a> {
    /// Evaluates `speed` at every sample and keeps the stretches where it
    /// is at least `min_speed_fraction` of its maximum over the record.
    pub fn new(
        speed: &'a SpeedProfile,
        fs_hz: f64,
        n: usize,
        min_speed_fraction: f64,
    ) -> Result<Self, AnalysisError> {
        // The per-sample speed lives only while the stretches are found:
        // the analysis holds nothing but the record at this point, so it
        // does not add to its peak, and evaluating the profile once per
        // sample here (not twice) matters for tabulated speeds.
        let speed_hz: Vec<f64> = (0..n)
            .map(|i| speed.state(i as f64 / fs_hz).speed_rad_s / std::f64::consts::TAU)
            .collect();
        let max_speed_hz = speed_hz.iter().copied().fold(0.0, f64::max);
        let min_speed_hz = speed_hz.iter().copied().fold(f64::INFINITY, f64::min);
        if !(max_speed_hz.is_finite() && max_speed_hz > 0.0) {
            return Err(AnalysisError::Speed {
                rule: "the shaft never turns during the record".into(),
            });
        }
        let threshold = min_speed_fraction * max_speed_hz;
        let mut kept = Vec::new();
        let mut start = None;
        let mut min_kept_speed_hz = f64::INFINITY;
        for (i, &w) in speed_hz.iter().enumerate() {
            let fast = w >= threshold && w > 0.0;
            match (fast, start) {
                (true, None) => start = Some(i),
                (false, Some(s)) => {
                    kept.push((s, i));
                    start = None;
                }
                _ => {}
            }
            if fast {
                min_kept_speed_hz = min_kept_speed_hz.min(w);
            }
        }
        if let Some(s) = start {
            kept.push((s, n));
        }
        Ok(Self {
            fs_hz,
            speed,
            n,
            max_speed_hz,
            min_speed_hz,
            min_kept_speed_hz,
            kept,
        })
    }

    /// Shaft angle at sample `i`, revolutions from t = 0 (non-decreasing
    /// in `i`).
    #[inline]
    pub fn rev(&self, i: usize) -> f64 {
        self.speed.state(i as f64 / self.fs_hz).angle_rad / std::f64::consts::TAU
    }

    /// First and last kept sample (the analysed span), `[start, end)`.
    pub fn span(&self) -> (usize, usize) {
        match (self.kept.first(), self.kept.last()) {
            (Some(a), Some(b)) => (a.0, b.1),
            _ => (0, 0),
        }
    }

    /// Revolutions turned inside the kept stretches.
    pub fn kept_revolutions(&self) -> f64 {
        self.kept
            .iter()
            .map(|&(s, e)| self.rev(e - 1) - self.rev(s))
            .sum()
    }

    /// Whether sample `i` lies in a kept stretch.
    pub fn is_kept(&self, i: usize) -> bool {
        let k = self.kept.partition_point(|&(_, e)| e <= i);
        k < self.kept.len() && self.kept[k].0 <= i
    }
}

/// A signal on a uniform shaft-angle grid.
#[derive(Debug, Clone, PartialEq)]
pub struct AngleSignal {
    /// Angle of the first sample, revolutions.
    pub start_rev: f64,
    /// Samples per revolution.
    pub samples_per_rev: f64,
    /// Values.
    pub values: Vec<f64>,
    /// `false` where the grid point falls outside the kept stretches.
    pub kept: Vec<bool>,
}

/// Catmull–Rom cubic through four samples, evaluated at `u` ∈ [0, 1]
/// between the middle two.
#[inline]
fn cubic(p0: f64, p1: f64, p2: f64, p3: f64, u: f64) -> f64 {
    let a = -0.5 * p0 + 1.5 * p1 - 1.5 * p2 + 0.5 * p3;
    let b = p0 - 2.5 * p1 + 2.0 * p2 - 0.5 * p3;
    let c = -0.5 * p0 + 0.5 * p2;
    ((a * u + b) * u + c) * u + p1
}

/// Resamples `x` (one value per sample of `track`) at `samples_per_rev`
/// points per revolution over the analysed span.
///
/// The time of each grid angle is found by inverting the sampled angle
/// (monotone, linear between samples, whose error is O(α·Δt²), far below a
/// sample); the value there by a Catmull–Rom cubic. `x` must already be
/// band-limited below the angular Nyquist rate at the lowest kept speed
/// (the caller's anti-aliasing low-pass).
pub fn resample_to_angle(x: &[f64], track: &AngleTrack, samples_per_rev: f64) -> AngleSignal {
    let (i0, i1) = track.span();
    let start_rev = track.rev(i0);
    let span = track.rev(i1 - 1) - start_rev;
    let m = (span * samples_per_rev).floor() as usize;
    let mut values = Vec::with_capacity(m);
    let mut kept = Vec::with_capacity(m);
    let mut i = i0;
    let mut stretch = 0usize;
    let last = x.len() - 1;
    // The angles at i and at the next sample (clamped to the record), each
    // evaluated once as i walks forward.
    let mut rev_i = start_rev;
    let mut rev_next = track.rev((i + 1).min(last));
    for j in 0..m {
        let theta = start_rev + j as f64 / samples_per_rev;
        while i + 1 < i1 && rev_next <= theta {
            i += 1;
            rev_i = rev_next;
            rev_next = track.rev((i + 1).min(last));
        }
        let d = rev_next - rev_i;
        let u = if d > 0.0 {
            ((theta - rev_i) / d).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let at = |k: isize| x[k.clamp(0, last as isize) as usize];
        let ii = i as isize;
        values.push(cubic(at(ii - 1), at(ii), at(ii + 1), at(ii + 2), u));
        while stretch < track.kept.len() && track.kept[stretch].1 <= i {
            stretch += 1;
        }
        kept.push(stretch < track.kept.len() && track.kept[stretch].0 <= i);
    }
    AngleSignal {
        start_rev,
        samples_per_rev,
        values,
        kept,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::speed::{Polynomial, SpeedProfile};

    #[test]
    fn kept_stretches_follow_the_threshold() {
        // Linear run-up 0 → 600 rpm over 1 s at 1 kHz: 20 % of max is
        // reached at 0.2 s.
        let p = SpeedProfile::Polynomial(Polynomial::new(vec![600.0, 0.0], 1.0).unwrap());
        let track = AngleTrack::new(&p, 1000.0, 1000, 0.2).unwrap();
        assert_eq!(track.kept.len(), 1);
        let (s, e) = track.kept[0];
        assert!((199..=201).contains(&s), "{s}");
        assert_eq!(e, 1000);
        assert!(track.is_kept(500) && !track.is_kept(100));
        // Revolutions = ∫ 10 t dt from 0.2 to 0.999 s.
        let expected = 5.0 * (0.999f64.powi(2) - (s as f64 / 1000.0).powi(2));
        assert!((track.kept_revolutions() - expected).abs() < 1e-9);
    }

    #[test]
    fn a_shaft_locked_cosine_becomes_a_pure_angle_cosine() {
        // x(t) = cos(2π·5·θ(t)) under a run-up: on the angle grid it is
        // cos(2π·5·θ) exactly, up to the cubic interpolation error.
        let fs = 20_000.0;
        let p = SpeedProfile::Polynomial(Polynomial::new(vec![300.0, 600.0], 2.0).unwrap());
        let n = 40_000;
        let track = AngleTrack::new(&p, fs, n, 0.1).unwrap();
        let x: Vec<f64> = (0..n)
            .map(|i| (std::f64::consts::TAU * 5.0 * track.rev(i)).cos())
            .collect();
        let a = resample_to_angle(&x, &track, 64.0);
        // Cubic interpolation of a tone at ≤ 5·25 Hz sampled at 20 kHz:
        // error ≈ (2π f/fs)⁴/… ≪ 1e-6.
        for (j, &v) in a.values.iter().enumerate() {
            let theta = a.start_rev + j as f64 / 64.0;
            assert!((v - (std::f64::consts::TAU * 5.0 * theta).cos()).abs() < 1e-6);
        }
        assert!(a.kept.iter().all(|&k| k));
    }
}
