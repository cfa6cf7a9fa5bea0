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
/// Shaft harmonics used, in the raw signal and in the envelope (1×, 2×).
const SHAFT_LINES: usize = 2;
/// Largest fault-order slip accepted, fraction: rolling bearings slip 1–2 %
/// (Randall & Antoni, MSSP 25 (2011) 485–520, Sec. 2.1), rarely more.
const MAX_SLIP: f64 = 0.05;
/// Mean per-row weight (o²·SNR, shaft and fault lines both seen) needed to
/// measure the slip; below it the kinematic orders are taken as exact.
const MIN_CALIBRATION_WEIGHT: f64 = 1.0;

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

/// What the refinement found besides the speed.
pub(crate) struct Refined {
    /// Speed per row, rpm.
    pub speed_rpm: Vec<f64>,
    /// Orders demodulated.
    pub orders: Vec<f64>,
    /// Measured / kinematic order of the fault lines (slip), 1 when the
    /// shaft lines were too weak to measure it.
    pub fault_order_ratio: f64,
}

/// One signal and the orders demodulated in it.
struct Channel {
    x: Vec<f64>,
    rate_hz: f64,
    /// (order, is a shaft harmonic).
    lines: Vec<(f64, bool)>,
}

/// Per-row speed ratio (true / current) and its weight, of one line group.
#[derive(Clone)]
struct Votes {
    num: Vec<f64>,
    den: Vec<f64>,
}

impl Votes {
    fn new(n: usize) -> Self {
        Self {
            num: vec![0.0; n],
            den: vec![0.0; n],
        }
    }

    fn ratio(&self, i: usize) -> f64 {
        self.num[i] / self.den[i]
    }
}

/// Refined speed per row, the orders used and the measured slip.
pub(crate) fn refine(input: &RefineInput) -> Refined {
    let mut rp = RealFftPlanner::<f64>::new();
    let mut cp = FftPlanner::<f64>::new();
    let top_hz = 1.1 * input.coarse_rpm.iter().copied().fold(0.0, f64::max) / 60.0;
    let fault = input.dominant.order(input.orders);
    let shaft: Vec<(f64, bool)> = (1..=SHAFT_LINES).map(|h| (h as f64, true)).collect();
    let mut env_lines: Vec<(f64, bool)> = (1..=FAULT_HARMONICS)
        .map(|h| (fault * h as f64, false))
        .collect();
    env_lines.extend(shaft.iter().copied());
    let mut channels = Vec::new();
    for (spec, lines) in [(input.envelope, env_lines), (input.raw, shaft)] {
        let max_order = lines.iter().map(|l| l.0).fold(0.0, f64::max) + 1.0;
        let cut = max_order * top_hz;
        let (x, rate_hz) = spec.lowpass(cut, 0.1 * cut, TIME_OVERSAMPLING * cut, &mut rp);
        let n = ((input.duration_s * rate_hz).round() as usize).min(x.len());
        channels.push(Channel {
            x: x[..n].to_vec(),
            rate_hz,
            lines,
        });
    }
    let rows = input.time_s.len();
    let mut used = Vec::new();
    let mut est = input.coarse_rpm.to_vec();
    let mut fault_order_ratio = 1.0;
    for _ in 0..PASSES {
        let Ok(profile) = Tabulated::new(input.time_s.to_vec(), est.clone()) else {
            break;
        };
        let row_rev: Vec<f64> = input
            .time_s
            .iter()
            .map(|&t| profile.eval(t).2 / 60.0)
            .collect();
        let mut shaft_votes = Votes::new(rows);
        let mut fault_votes: Vec<Votes> = Vec::new();
        used.clear();
        for ch in &channels {
            let max_order = ch.lines.iter().map(|l| l.0).fold(0.0, f64::max) + 1.0;
            let spr = (ANGLE_OVERSAMPLING * max_order).ceil();
            let y = resample_to_angle(&ch.x, ch.rate_hz, &profile, spr);
            if y.len() < 16 {
                continue;
            }
            let spec = Spectrum::of(&y, spr, &mut rp);
            for &(o, is_shaft) in &ch.lines {
                if o + BAND_HALF_WIDTH_ORDERS >= 0.5 * spr {
                    continue;
                }
                let votes = if is_shaft {
                    &mut shaft_votes
                } else {
                    fault_votes.push(Votes::new(rows));
                    fault_votes.last_mut().expect("just pushed")
                };
                demodulate(&spec, o, &row_rev, votes, &mut cp);
                used.push(o);
            }
        }
        // Real bearings slip: fault lines sit 0.5–2 % below their kinematic
        // orders, shaft lines never do. Where both are seen, the fault
        // lines' ratio to the shaft lines measures the slip; the fault lines
        // then add their precision without their bias.
        let mut fault_all = Votes::new(rows);
        for v in &fault_votes {
            for i in 0..rows {
                fault_all.num[i] += v.num[i];
                fault_all.den[i] += v.den[i];
            }
        }
        let (mut c_num, mut c_den) = (0.0, 0.0);
        for i in 0..rows {
            let w = fault_all.den[i].min(shaft_votes.den[i]);
            if input.trusted[i] && w > 0.0 {
                c_num += w * fault_all.ratio(i) / shaft_votes.ratio(i);
                c_den += w;
            }
        }
        fault_order_ratio = if c_den >= MIN_CALIBRATION_WEIGHT * rows as f64 {
            (c_num / c_den).clamp(1.0 - MAX_SLIP, 1.0 + MAX_SLIP)
        } else {
            1.0
        };
        for (i, e) in est.iter_mut().enumerate() {
            let den = shaft_votes.den[i] + fault_all.den[i];
            if input.trusted[i] && den >= MIN_WEIGHT {
                let num = shaft_votes.num[i] + fault_all.num[i] / fault_order_ratio;
                *e *= num / den;
            }
        }
    }
    Refined {
        speed_rpm: est,
        orders: used,
        fault_order_ratio,
    }
}

/// Demodulates the line at order `o` and adds, at every row, its weight
/// o²·SNR into `votes.den` and weight × (o_inst / o) into `votes.num`.
fn demodulate(
    spec: &Spectrum,
    o: f64,
    row_rev: &[f64],
    votes: &mut Votes,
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
    for ((&rev, n), d) in row_rev
        .iter()
        .zip(votes.num.iter_mut())
        .zip(votes.den.iter_mut())
    {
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
