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
//! Each stretch between jumps (and between rows without an estimate) is
//! refined on its own: a band-pass across a jump would mix the two speeds.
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

use super::angle::to_angle;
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
/// Time-domain oversampling of a signal before it is resampled onto the
/// angle grid: 8× its highest frequency keeps the interpolation error of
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
/// (Randall & Antoni, MSSP 25 (2011) 485–520, Sec. 2.1), rarely more; a
/// larger measured ratio is taken for what it is, not a slip.
const MAX_SLIP: f64 = 0.05;
/// Summed SNR (line power over noise, less one) of the shaft lines in a
/// row for it to measure the slip. Noise alone gives each line e⁻¹ ≈ 0.37
/// on average and exceeds 3 in 2 % of rows; a row counts when the shaft
/// lines together stand this far above it.
const MIN_SHAFT_SNR: f64 = 3.0;
/// Share of the trusted rows that must measure the slip for it to be
/// divided out; with fewer the kinematic orders are taken as exact. Half:
/// a record whose shaft lines are real shows them through most of it
/// (the consistent model's inner race: 79 % of rows), while records
/// without shaft lines reach the SNR by chance or through a passing
/// resonance in 20–40 % of rows, with ratios scattered over ±9 % that
/// averaged to a false slip of 1–3 %.
const MIN_CALIBRATION_SHARE: f64 = 0.5;
/// Largest relative correction a pass applies to a row; a larger one keeps
/// the row's estimate. The order-domain ridge is interpolated to a fraction
/// of its 0.4 % grid step; a demodulated phase that moves it by more than
/// 1 % (2.5 grid steps) has slipped a cycle or caught a neighbouring line
/// (a cage sideband, 0.42 order from a roller's 5.73, leaks into its band
/// on Eq. 25's sine stage), and is no refinement. Without this bound the
/// consistent roller record at 512 kHz read 7.7 % relative RMS against
/// 1.1 % with it; the 60 s inner quartic case 0.54 % against 0.13 %.
const MAX_CORRECTION: f64 = 0.01;
/// Rows fewer than this make no stretch worth refining.
const MIN_ROWS: usize = 4;

/// What [`refine`] works on.
pub(crate) struct RefineInput<'a> {
    /// Spectrum of the squared envelope.
    pub envelope: &'a Spectrum,
    /// Spectrum of the raw record.
    pub raw: &'a Spectrum,
    pub orders: &'a CharacteristicOrders,
    /// Fault family whose lines are demodulated (with the shaft lines).
    pub dominant: Family,
    /// Output rows: times, s, and the ridge's speed there, rpm (NaN where
    /// there is no estimate).
    pub time_s: &'a [f64],
    pub coarse_rpm: &'a [f64],
    /// Rows whose ridge is trusted (the others keep the ridge value).
    pub trusted: &'a [bool],
    /// Row indices at which a new stretch starts (a jump).
    pub breaks: &'a [usize],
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

/// Per-row speed ratio (true / current), its weight and the summed SNR,
/// of one line group.
#[derive(Clone)]
struct Votes {
    num: Vec<f64>,
    den: Vec<f64>,
    snr: Vec<f64>,
}

impl Votes {
    fn new(n: usize) -> Self {
        Self {
            num: vec![0.0; n],
            den: vec![0.0; n],
            snr: vec![0.0; n],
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
    let top_hz = 1.1
        * input
            .coarse_rpm
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max)
        / 60.0;
    let fault = input.dominant.order(input.orders);
    let shaft: Vec<(f64, bool)> = (1..=SHAFT_LINES).map(|h| (h as f64, true)).collect();
    let mut env_lines: Vec<(f64, bool)> = (1..=FAULT_HARMONICS)
        .map(|h| (fault * h as f64, false))
        .collect();
    env_lines.extend(shaft.iter().copied());
    let mut channels = Vec::new();
    for (spec, lines) in [(input.envelope, env_lines), (input.raw, shaft)] {
        let max_order = lines.iter().map(|l| l.0).fold(0.0, f64::max) + 1.0;
        let cut = (max_order * top_hz).max(1.0);
        let (x, rate_hz) = spec.lowpass(cut, 0.1 * cut, TIME_OVERSAMPLING * cut, &mut rp);
        let n = ((input.duration_s * rate_hz).round() as usize).min(x.len());
        channels.push(Channel {
            x: x[..n].to_vec(),
            rate_hz,
            lines,
        });
    }
    let rows = input.time_s.len();
    let stretches = stretches(input.coarse_rpm, input.breaks);
    let mut used = Vec::new();
    let mut est = input.coarse_rpm.to_vec();
    let mut fault_order_ratio = 1.0;
    for _ in 0..PASSES {
        let mut shaft_votes = Votes::new(rows);
        let mut fault_votes = Votes::new(rows);
        used.clear();
        for &(a, b) in &stretches {
            let ctx = Stretch {
                time_s: &input.time_s[a..b],
                rpm: &est[a..b],
                first: a,
            };
            for ch in &channels {
                for o in ctx.demodulate(ch, &mut shaft_votes, &mut fault_votes, &mut rp, &mut cp) {
                    if !used.contains(&o) {
                        used.push(o);
                    }
                }
            }
        }
        // Real bearings slip: fault lines sit 0.5–2 % below their kinematic
        // orders, shaft lines never do. Where both are seen, the fault
        // lines' ratio to the shaft lines measures the slip; the fault lines
        // then add their precision without their bias.
        let (mut c_num, mut c_den, mut c_rows, mut n_trusted) = (0.0, 0.0, 0usize, 0usize);
        for i in 0..rows {
            if !input.trusted[i] {
                continue;
            }
            n_trusted += 1;
            let w = fault_votes.den[i].min(shaft_votes.den[i]);
            if shaft_votes.snr[i] >= MIN_SHAFT_SNR && w > 0.0 {
                c_num += w * fault_votes.ratio(i) / shaft_votes.ratio(i);
                c_den += w;
                c_rows += 1;
            }
        }
        // A ratio beyond any slip is not one (a roller's lines among its
        // cage sidebands read against the shaft's): the kinematic orders
        // stand.
        let measured = c_num / c_den;
        fault_order_ratio = if c_rows as f64 >= MIN_CALIBRATION_SHARE * n_trusted as f64
            && c_den > 0.0
            && (measured - 1.0).abs() <= MAX_SLIP
        {
            measured
        } else {
            1.0
        };
        for (i, e) in est.iter_mut().enumerate() {
            let den = shaft_votes.den[i] + fault_votes.den[i];
            if input.trusted[i] && e.is_finite() && den >= MIN_WEIGHT {
                let num = shaft_votes.num[i] + fault_votes.num[i] / fault_order_ratio;
                if (num / den - 1.0).abs() <= MAX_CORRECTION {
                    *e *= num / den;
                }
            }
        }
    }
    Refined {
        speed_rpm: est,
        orders: used,
        fault_order_ratio,
    }
}

/// Row ranges `[a, b)` of consecutive finite speeds, split at `breaks`.
fn stretches(rpm: &[f64], breaks: &[usize]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    for i in 0..=rpm.len() {
        let cut = i == rpm.len() || !rpm[i].is_finite() || breaks.contains(&i);
        if cut {
            if let Some(a) = start.take() {
                if i - a >= MIN_ROWS {
                    out.push((a, i));
                }
            }
        }
        if i < rpm.len() && rpm[i].is_finite() && start.is_none() {
            start = Some(i);
        }
    }
    out
}

/// One stretch of rows and its current estimate.
struct Stretch<'a> {
    time_s: &'a [f64],
    rpm: &'a [f64],
    /// Index of the stretch's first row in the whole track.
    first: usize,
}

impl Stretch<'_> {
    /// Demodulates `ch`'s lines over the stretch into the votes; returns
    /// the orders used.
    fn demodulate(
        &self,
        ch: &Channel,
        shaft: &mut Votes,
        fault: &mut Votes,
        rp: &mut RealFftPlanner<f64>,
        cp: &mut FftPlanner<f64>,
    ) -> Vec<f64> {
        let (t0, t1) = (self.time_s[0], self.time_s[self.time_s.len() - 1]);
        let Ok(profile) = Tabulated::new(
            self.time_s.iter().map(|t| t - t0).collect(),
            self.rpm.iter().map(|v| v.max(0.0)).collect(),
        ) else {
            return Vec::new();
        };
        let n0 = (t0 * ch.rate_hz).ceil() as usize;
        let n1 = ((t1 * ch.rate_hz).floor() as usize + 1).min(ch.x.len());
        if n1 <= n0 + 2 {
            return Vec::new();
        }
        let offset_s = n0 as f64 / ch.rate_hz - t0;
        let rev: Vec<f64> = (0..n1 - n0)
            .map(|k| profile.eval(offset_s + k as f64 / ch.rate_hz).2 / 60.0)
            .collect();
        let max_order = ch.lines.iter().map(|l| l.0).fold(0.0, f64::max) + 1.0;
        let spr = (ANGLE_OVERSAMPLING * max_order).ceil();
        let y = to_angle(&ch.x[n0..n1], &rev, spr);
        if y.len() < 16 {
            return Vec::new();
        }
        // Angle of each row from the stretch's first resampled sample.
        let row_rev: Vec<f64> = self
            .time_s
            .iter()
            .map(|&t| profile.eval(t - t0).2 / 60.0 - rev[0])
            .collect();
        let spec = Spectrum::of(&y, spr, rp);
        let mut used = Vec::new();
        for &(o, is_shaft) in &ch.lines {
            if o + BAND_HALF_WIDTH_ORDERS >= 0.5 * spr {
                continue;
            }
            let votes = if is_shaft { &mut *shaft } else { &mut *fault };
            demodulate(&spec, o, &row_rev, self.first, votes, cp);
            used.push(o);
        }
        used
    }
}

/// Demodulates the line at order `o` and adds, at every row (row k of the
/// stretch is row `first + k` of the votes), its weight o²·SNR into
/// `votes.den`, weight × (o_inst / o) into `votes.num` and its SNR into
/// `votes.snr`.
fn demodulate(
    spec: &Spectrum,
    o: f64,
    row_rev: &[f64],
    first: usize,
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
    for (k, &rev) in row_rev.iter().enumerate() {
        let u = (rev * band.rate_hz).max(0.0);
        let m = (u.floor() as usize).min(last - 1);
        let prod = z[m + 1] * z[m].conj();
        // Instantaneous order: the baseband phase step per revolution plus
        // the shift.
        let o_inst = band.shift_hz + prod.arg() / std::f64::consts::TAU * band.rate_hz;
        let snr = (prod.norm() / noise_var - 1.0).max(0.0);
        let w = o * o * snr;
        let i = first + k;
        votes.num[i] += w * o_inst / o;
        votes.den[i] += w;
        votes.snr[i] += snr;
    }
}
