//! Resampling of a time signal at uniform steps of shaft angle, with an
//! anti-alias filter that follows the speed.
//!
//! At uniform angle steps, lines locked to the shaft become stationary
//! whatever the speed does (computed order tracking). The angle step in
//! time grows as the shaft slows: at 150 rpm a step of 1/128 revolution is
//! 3 ms, tens of envelope samples, and plain interpolation would alias
//! everything between the orders kept and the time signal's band into the
//! order spectrum. Each output sample is therefore the mean of the signal
//! (its piecewise-linear interpolant, integrated exactly) over the time
//! the shaft takes to turn through that sample's step: a box filter one
//! angle step wide, whatever the speed.
//!
//! # References
//! - K. R. Fyfe, E. D. S. Munck, *Analysis of computed order tracking*, MSSP
//!   11 (1997) 187–205.

use crate::speed::Tabulated;

/// A span shorter than this, samples, is read by interpolation: the mean
/// over it is the value at its middle to round-off.
const MIN_SPAN_SAMPLES: f64 = 1e-9;
/// The angle is evaluated exactly this often, s, and interpolated
/// linearly between: a speed changing by 2000 rpm/s bends the angle by
/// 4·10⁻⁹ revolution over 1 ms, and a jump of 400 rpm inside one such
/// step puts it off by 2·10⁻³ revolution at most, a fraction of the
/// resampler's own step.
const ANGLE_KNOT_S: f64 = 1e-3;

/// Revolutions turned by `profile` at each of `n` samples at `rate_hz`.
pub(crate) fn revolutions_at_samples(profile: &Tabulated, n: usize, rate_hz: f64) -> Vec<f64> {
    let stride = ((ANGLE_KNOT_S * rate_hz).floor() as usize).max(1);
    let at = |i: usize| profile.eval(i as f64 / rate_hz).2 / 60.0;
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        let j = (i + stride).min(n - 1).max(i + 1);
        let (a, b) = (at(i), at(j));
        let end = if j == n - 1 { n } else { j };
        for k in i..end {
            out.push(a + (b - a) * (k - i) as f64 / (j - i) as f64);
        }
        i = end;
    }
    out.truncate(n);
    out
}

/// `x` resampled at `spr` samples per revolution of the angle `rev`
/// (revolutions at each sample of `x`, non-decreasing): sample m lies at
/// angle `rev[0] + m/spr` and is the mean of `x` over the half step either
/// side of it, cut to the record.
pub(crate) fn to_angle(x: &[f64], rev: &[f64], spr: f64) -> Vec<f64> {
    let n = x.len().min(rev.len());
    if n < 2 {
        return Vec::new();
    }
    // Integral of the piecewise-linear x from sample 0, in sample units.
    let mut cum = Vec::with_capacity(n);
    cum.push(0.0);
    for k in 1..n {
        cum.push(cum[k - 1] + 0.5 * (x[k - 1] + x[k]));
    }
    let integral = |u: f64| {
        let k = (u.floor() as usize).min(n - 2);
        let a = u - k as f64;
        cum[k] + a * x[k] + 0.5 * a * a * (x[k + 1] - x[k])
    };
    let value = |u: f64| {
        let k = (u.floor() as usize).min(n - 2);
        let a = u - k as f64;
        x[k] + a * (x[k + 1] - x[k])
    };
    let total = rev[n - 1] - rev[0];
    let m_len = (total * spr).floor() as usize + 1;
    // Fractional sample position of each step boundary, walking forward.
    let mut k = 0usize;
    let mut position = |angle: f64| {
        while k + 2 < n && rev[k + 1] < angle {
            k += 1;
        }
        let span = rev[k + 1] - rev[k];
        let a = if span > 0.0 {
            ((angle - rev[k]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        k as f64 + a
    };
    let mut out = Vec::with_capacity(m_len);
    let mut lo = position(rev[0] - 0.5 / spr);
    for m in 0..m_len {
        let hi = position(rev[0] + (m as f64 + 0.5) / spr);
        out.push(if hi - lo > MIN_SPAN_SAMPLES {
            (integral(hi) - integral(lo)) / (hi - lo)
        } else {
            value(0.5 * (lo + hi))
        });
        lo = hi;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Error of a box-filtered tone against the exact mean over its step:
    /// the piecewise-linear interpolant of a tone sampled 25 times per cycle
    /// is within (π/25)²/8 ≈ 0.2 % of it.
    const TONE_TOL: f64 = 3e-3;

    #[test]
    fn a_line_locked_to_the_angle_becomes_a_pure_order() {
        // 600 → 1200 rpm over 2 s at 2 kHz; order 3 resampled at 32 per rev.
        let rate = 2000.0;
        let times: Vec<f64> = (0..=20).map(|i| i as f64 * 0.1).collect();
        let rpm: Vec<f64> = times.iter().map(|t| 600.0 + 300.0 * t).collect();
        let profile = Tabulated::new(times, rpm).unwrap();
        let rev = revolutions_at_samples(&profile, 4000, rate);
        let x: Vec<f64> = rev
            .iter()
            .map(|r| (std::f64::consts::TAU * 3.0 * r).cos())
            .collect();
        let spr = 32.0;
        let y = to_angle(&x, &rev, spr);
        // The mean of cos(2π·3θ) over a step of 1/32 rev is the value at
        // its centre times sinc(3/32).
        let w = std::f64::consts::PI * 3.0 / spr;
        let gain = w.sin() / w;
        for (m, v) in y.iter().enumerate().skip(1).take(y.len() - 2) {
            let want = gain * (std::f64::consts::TAU * 3.0 * m as f64 / spr).cos();
            assert!((v - want).abs() < TONE_TOL, "m {m}: {v} vs {want}");
        }
    }

    #[test]
    fn a_slow_shaft_averages_over_its_long_steps() {
        // 30 rpm: a step of 1/8 revolution lasts 0.25 s, 250 samples of a
        // 1 kHz record. A 100 Hz tone (not locked to the shaft) averages
        // out instead of aliasing into the order spectrum.
        let rate = 1000.0;
        let profile = Tabulated::new(vec![0.0, 10.0], vec![30.0, 30.0]).unwrap();
        let rev = revolutions_at_samples(&profile, 10_000, rate);
        let x: Vec<f64> = (0..10_000)
            .map(|i| 1.0 + (std::f64::consts::TAU * 100.0 * i as f64 / rate).sin())
            .collect();
        let y = to_angle(&x, &rev, 8.0);
        assert_eq!(y.len(), 40);
        for (m, v) in y.iter().enumerate().skip(1).take(y.len() - 2) {
            assert!((v - 1.0).abs() < 1e-2, "m {m}: {v}");
        }
    }
}
