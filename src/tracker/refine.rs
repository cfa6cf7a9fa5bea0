//! Refinement of the ridge by phase demodulation (the "two-step" method).
//!
//! The ridge is accurate to its grid and window; the lines themselves carry
//! the speed far more precisely in their phase. Resampling the signal at
//! uniform steps of the angle that the current estimate implies makes each
//! order line nearly stationary, so a fixed band-pass in the *order* domain
//! isolates it even through a run-up. Its phase ψ then gives the
//! instantaneous order o_inst = (dψ/dθ)/2π; the line should sit at order o,
//! so the true speed is the estimate times o_inst / o. Lines are combined
//! with inverse-variance weights (o² · SNR), and the whole is done twice.
//!
//! # References
//! - J. Urbanek, T. Barszcz, J. Antoni, *A two-step procedure for estimation
//!   of instantaneous rotational speed with large fluctuations*, MSSP 38
//!   (2013) 96–102.
//! - K. R. Fyfe, E. D. S. Munck, *Analysis of computed order tracking*, MSSP
//!   11 (1997) 187–205 (angular resampling).

use realfft::RealFftPlanner;
use rustfft::FftPlanner;

use crate::bearing::CharacteristicOrders;
use crate::speed::Tabulated;

use super::comb::{Family, FAULT_HARMONICS};
use super::spectrum::Spectrum;

/// Half-width of the order-domain band-pass, orders: below the ±0.4-order
/// cage sidebands of a roller line and the ±1-order shaft sidebands of an
/// inner-race line, wide enough to follow speed changes the ridge missed
/// over ≥ 1/0.25 = 4 revolutions.
const BAND_HALF_WIDTH_ORDERS: f64 = 0.25;
/// Raised-cosine edge inside the band, orders.
const BAND_TAPER_ORDERS: f64 = 0.1;
/// Noise floor is estimated this far from the line (orders), skipping the
/// closest sidebands.
const NOISE_GAP_ORDERS: f64 = 0.3;
const NOISE_REACH_ORDERS: f64 = 1.5;
/// Output samples per revolution of each demodulated line: ≥ 4× its band.
const LINE_SAMPLES_PER_REV: f64 = 4.0;
/// Angle-domain samples per revolution per order of the highest line.
const ANGLE_OVERSAMPLING: f64 = 4.0;
/// Time-domain oversampling of a signal before linear interpolation onto
/// the angle grid: 8× its highest frequency keeps the interpolation error of
/// the lines below 1 %.
const TIME_OVERSAMPLING: f64 = 8.0;
/// Refinement passes: the second starts from a ridge already within a
/// fraction of the band, so the higher harmonics fall inside theirs.
const PASSES: usize = 2;
/// Combined o²·SNR below which a row keeps its previous estimate.
const MIN_WEIGHT: f64 = 4.0;
/// Shaft harmonics of the raw signal used (1×, 2×).
const SHAFT_LINES: usize = 2;

/// What [`refine`] works on.
pub(crate) struct RefineInput<'a> {
    /// Spectrum of the squared envelope.
    pub envelope: &'a Spectrum,
    /// Spectrum of the raw record.
    pub raw: &'a Spectrum,
    pub orders: &'a CharacteristicOrders,
    /// Fault family whose lines are demodulated (with the shaft lines).
    pub dominant: Family,
    /// Output rows: times, s, and the ridge's speed there, rpm.
    pub time_s: &'a [f64],
    pub coarse_rpm: &'a [f64],
    /// Rows whose ridge is trusted (the others keep the ridge value).
    pub trusted: &'a [bool],
    pub duration_s: f64,
}

/// One signal and the orders demodulated in it.
struct Channel {
    x: Vec<f64>,
    rate_hz: f64,
    lines: Vec<f64>,
}

/// Refined speed per row, and the orders used.
pub(crate) fn refine(input: &RefineInput) -> (Vec<f64>, Vec<f64>) {
    let mut rp = RealFftPlanner::<f64>::new();
    let mut cp = FftPlanner::<f64>::new();
    let top_hz = 1.1 * input.coarse_rpm.iter().copied().fold(0.0, f64::max) / 60.0;
    let fault = input.dominant.order(input.orders);
    let mut channels = Vec::new();
    for (spec, lines) in [
        (
            input.envelope,
            (1..=FAULT_HARMONICS)
                .map(|h| fault * h as f64)
                .collect::<Vec<_>>(),
        ),
        (
            input.raw,
            (1..=SHAFT_LINES).map(|h| h as f64).collect::<Vec<_>>(),
        ),
    ] {
        let max_order = lines.iter().copied().fold(0.0, f64::max) + 1.0;
        let cut = max_order * top_hz;
        let (x, rate_hz) = spec.lowpass(cut, 0.1 * cut, TIME_OVERSAMPLING * cut, &mut rp);
        let n = ((input.duration_s * rate_hz).round() as usize).min(x.len());
        channels.push(Channel {
            x: x[..n].to_vec(),
            rate_hz,
            lines,
        });
    }
    let mut used = Vec::new();
    let mut est = input.coarse_rpm.to_vec();
    for _ in 0..PASSES {
        let Ok(profile) = Tabulated::new(input.time_s.to_vec(), est.clone()) else {
            break;
        };
        let row_rev: Vec<f64> = input
            .time_s
            .iter()
            .map(|&t| profile.eval(t).2 / 60.0)
            .collect();
        let mut num = vec![0.0; est.len()];
        let mut den = vec![0.0; est.len()];
        used.clear();
        for ch in &channels {
            let max_order = ch.lines.iter().copied().fold(0.0, f64::max) + 1.0;
            let spr = (ANGLE_OVERSAMPLING * max_order).ceil();
            let y = resample_to_angle(&ch.x, ch.rate_hz, &profile, spr);
            if y.len() < 16 {
                continue;
            }
            let spec = Spectrum::of(&y, spr, &mut rp);
            for &o in &ch.lines {
                if o + BAND_HALF_WIDTH_ORDERS >= 0.5 * spr {
                    continue;
                }
                demodulate(&spec, o, &row_rev, &mut num, &mut den, &mut cp);
                used.push(o);
            }
        }
        for (i, e) in est.iter_mut().enumerate() {
            if input.trusted[i] && den[i] >= MIN_WEIGHT {
                *e *= num[i] / den[i];
            }
        }
    }
    (est, used)
}

/// Demodulates the line at order `o` and adds, at every row, its weight
/// o²·SNR into `den` and weight × (o_inst / o) into `num`.
fn demodulate(
    spec: &Spectrum,
    o: f64,
    row_rev: &[f64],
    num: &mut [f64],
    den: &mut [f64],
    cp: &mut FftPlanner<f64>,
) {
    let band = spec.analytic_band(
        o - BAND_HALF_WIDTH_ORDERS,
        o + BAND_HALF_WIDTH_ORDERS,
        BAND_TAPER_ORDERS,
        LINE_SAMPLES_PER_REV,
        cp,
    );
    let noise_var =
        spec.noise_power_near(o, NOISE_GAP_ORDERS, NOISE_REACH_ORDERS) * band.noise_gain;
    if noise_var <= 0.0 {
        return;
    }
    let z = &band.samples;
    // The analytic band wraps around the ends of the angle record: only
    // the part actually covered by the record is read.
    let covered = (row_rev.last().copied().unwrap_or(0.0) * band.rate_hz).floor() as usize;
    let last = covered.min(z.len()).saturating_sub(1);
    if last < 2 {
        return;
    }
    for ((&rev, n), d) in row_rev.iter().zip(num.iter_mut()).zip(den.iter_mut()) {
        let u = rev * band.rate_hz;
        let m = (u.floor() as usize).min(last - 1);
        let prod = z[m + 1] * z[m].conj();
        // Instantaneous order: the baseband phase step per revolution plus
        // the shift.
        let o_inst = band.shift_hz + prod.arg() / std::f64::consts::TAU * band.rate_hz;
        let snr = (prod.norm() / noise_var - 1.0).max(0.0);
        let w = o * o * snr;
        *n += w * o_inst / o;
        *d += w;
    }
}

/// `x` (sampled at `rate_hz`) at `spr` uniform steps per revolution of the
/// angle of `profile`, by linear interpolation in time.
fn resample_to_angle(x: &[f64], rate_hz: f64, profile: &Tabulated, spr: f64) -> Vec<f64> {
    if x.len() < 2 {
        return Vec::new();
    }
    let rev: Vec<f64> = (0..x.len())
        .map(|n| profile.eval(n as f64 / rate_hz).2 / 60.0)
        .collect();
    let total = rev[rev.len() - 1];
    let m_len = (total * spr).floor() as usize;
    let mut out = Vec::with_capacity(m_len);
    let mut n = 0usize;
    for m in 0..m_len {
        let target = m as f64 / spr;
        while n + 2 < rev.len() && rev[n + 1] < target {
            n += 1;
        }
        let span = rev[n + 1] - rev[n];
        let u = if span > 0.0 {
            ((target - rev[n]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        out.push(x[n] + u * (x[n + 1] - x[n]));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angle_resampling_turns_a_chirp_into_a_pure_order() {
        // Speed 600 → 1200 rpm over 2 s; a line at order 3 becomes a
        // constant 3 cycles per revolution.
        let rate = 2000.0;
        let times: Vec<f64> = (0..=20).map(|i| i as f64 * 0.1).collect();
        let rpm: Vec<f64> = times.iter().map(|t| 600.0 + 300.0 * t).collect();
        let profile = Tabulated::new(times, rpm).unwrap();
        let x: Vec<f64> = (0..4000)
            .map(|n| {
                let rev = profile.eval(n as f64 / rate).2 / 60.0;
                (std::f64::consts::TAU * 3.0 * rev).cos()
            })
            .collect();
        let y = resample_to_angle(&x, rate, &profile, 32.0);
        for (m, v) in y.iter().enumerate() {
            let want = (std::f64::consts::TAU * 3.0 * m as f64 / 32.0).cos();
            // Linear interpolation of a tone sampled 30+ times per cycle.
            assert!((v - want).abs() < 0.01, "m {m}: {v} vs {want}");
        }
    }
}
