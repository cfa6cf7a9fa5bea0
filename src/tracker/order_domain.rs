//! The comb in the order domain: the likelihood re-evaluated on signals
//! resampled at uniform angle steps of the current speed estimate.
//!
//! A line that sweeps within a window smears over the bins it crosses: at
//! 1257 rpm/s (Eq. 25's sine stage) a 6-revolution window at 1600 rpm sees
//! the speed change by 18 %, and the first BPFO harmonic by 1.2 orders,
//! seven times the window's resolution. Resampled by an estimate ŝ(t), the
//! same line sits at order o · s/ŝ, stationary wherever the estimate has
//! the shape of the true speed, whatever its acceleration. Every frame's
//! window then spans a fixed number of *estimated* revolutions, and the
//! comb scores the ratio r = s/ŝ on a band around 1. The ridge through
//! those scores is the next estimate; repeated until it stops changing,
//! this generalises the two-step procedure of Urbanek et al. (a ridge, then
//! the lines in the order domain) to as many steps as the record needs.
//!
//! A frame's candidates all read the same window (one per source), so the
//! comparison is fair at every speed, and a slow stretch gets windows as
//! long in time as its revolutions need.
//!
//! # References
//! - J. Urbanek, T. Barszcz, J. Antoni, *A two-step procedure for estimation
//!   of instantaneous rotational speed with large fluctuations*, MSSP 38
//!   (2013) 96–102.
//! - K. R. Fyfe, E. D. S. Munck, *Analysis of computed order tracking*, MSSP
//!   11 (1997) 187–205.

use realfft::RealFftPlanner;

use crate::bearing::CharacteristicOrders;
use crate::speed::Tabulated;

use super::angle::{revolutions_at_samples, to_angle};
use super::comb::{max_order, Comb, Family, Sidebands, Source, SpeedGrid, TfrChoice};
use super::confidence::zscore_rows;
use super::tfr::{FrameAnalyser, Tfr};

/// Candidate ratios s/ŝ span [1/reach, reach]: ±25 % catches the error of
/// a ridge through smeared lines (2–8 % on Eq. 25 records) with room, and
/// stays clear of the factor-2 readings (a sub- or super-harmonic), which
/// the time-domain passes have already weighed on the whole grid.
pub(crate) const RATIO_REACH: f64 = 1.25;
/// Where the time-domain ridge is steady (its windows did not have to be
/// shortened for acceleration) and stands above noise, the order-domain
/// ridge is held within this ratio of it: steady lines are resolved as
/// well in time, by windows that may be longer, and a band of ±25 % lets a
/// weak comb (CWRU OR007@3, whose kurtosis band shows BPFO at 2–4 × the
/// floor in 6 revolutions) drift to a stronger chance match 20 % away.
/// ±2 % is four times the time-domain ridge's error on such records.
pub(crate) const HOLD_REACH: f64 = 1.02;

/// The evidence of a frame's ridge: its order-domain z-score, or the
/// time-domain ridge's where the order-domain ridge stays within
/// [`HOLD_REACH`] of it and that is stronger.
pub(crate) fn evidence_z(order_z: f64, rpm: f64, time_rpm: f64, time_z: f64) -> f64 {
    if (rpm / time_rpm).ln().abs() <= HOLD_REACH.ln() {
        order_z.max(time_z)
    } else {
        order_z
    }
}

/// Value given to speeds outside the band, z-units: below anything a noise
/// row reaches in the band, so the ridge stays inside it.
pub(crate) const OUT_OF_BAND_Z: f32 = -10.0;
/// The comb is evaluated, and each frame z-scored, over ratios in
/// [1/reach, reach] with this wider reach: a z-score over a band as
/// narrow as the ridge's is the peak's own skirt against itself (ridges
/// of clear combs came out at z 3–5), while over a factor of 4 either
/// way it is, as in the time-domain passes, the ridge against every other
/// reading of the same spectrum.
const Z_REACH: f64 = 4.0;
/// Angle-domain samples per revolution per order of the highest line read:
/// the box filter of the resampler is then down by at most 10 % there.
const SAMPLES_PER_ORDER: f64 = 4.0;
/// Fewest samples per revolution: the raw low band carries content up to
/// tens of orders at low speed, which a coarser step would fold onto the
/// shaft lines.
const MIN_SAMPLES_PER_REV: f64 = 64.0;
/// Speed below which an estimate turns too little to resample by, rpm.
const MIN_REFERENCE_RPM: f64 = 1e-3;

/// Signals and settings of the order-domain pass.
pub(crate) struct OrderInput<'a> {
    pub envelope: &'a [f64],
    pub env_rate_hz: f64,
    pub raw: &'a [f64],
    pub raw_rate_hz: f64,
    pub orders: &'a CharacteristicOrders,
    /// The tracker's (absolute) speed grid.
    pub grid: &'a SpeedGrid,
    /// Window length, revolutions of the estimate.
    pub window_revolutions: f64,
    pub hop_s: f64,
    pub known_fault: Option<Family>,
    /// Per frame, the speed the ridge is held near, and how near (as a
    /// ratio); an infinite reach holds it only to the band around the
    /// current estimate.
    pub anchor_rpm: &'a [f64],
    pub anchor_reach: &'a [f64],
}

/// One source resampled to angle, with its analyser.
struct AngleSource {
    y: Vec<f64>,
    spr: f64,
    analyser: FrameAnalyser,
}

impl AngleSource {
    fn new(
        x: &[f64],
        rate_hz: f64,
        max_order: f64,
        profile: &Tabulated,
        window_revolutions: f64,
        planner: &mut RealFftPlanner<f64>,
    ) -> Self {
        let spr = (SAMPLES_PER_ORDER * max_order * Z_REACH)
            .max(MIN_SAMPLES_PER_REV)
            .ceil();
        let rev = revolutions_at_samples(profile, x.len(), rate_hz);
        let y = to_angle(x, &rev, spr);
        let n_win = (window_revolutions * spr).round() as usize;
        // Bins up to the highest line read, and a floor's width beyond.
        let top = max_order * Z_REACH + 2.0;
        let analyser =
            FrameAnalyser::new(spr, n_win, top.min(0.5 * spr), planner).with_median_floor();
        Self { y, spr, analyser }
    }
}

/// Likelihood (frames × grid, row-major, z-scored within each frame's
/// band) of every speed of the grid, given the speed estimate `profile`,
/// into `lik` (frame f at f · hop_s): the frames marked `active` only, the
/// others keep their rows.
pub(crate) fn order_likelihood(
    input: &OrderInput,
    profile: &Tabulated,
    active: &[bool],
    lik: &mut [f32],
) {
    let n_grid = input.grid.speed_rpm.len();
    let n_frames = active.len();
    let times: Vec<f64> = (0..n_frames).map(|f| f as f64 * input.hop_s).collect();
    let mut planner = RealFftPlanner::<f64>::new();
    let mut env = AngleSource::new(
        input.envelope,
        input.env_rate_hz,
        max_order(input.orders, Source::Envelope) + 1.0,
        profile,
        input.window_revolutions,
        &mut planner,
    );
    let mut raw = AngleSource::new(
        input.raw,
        input.raw_rate_hz,
        max_order(input.orders, Source::Raw),
        profile,
        input.window_revolutions,
        &mut planner,
    );
    // Ratios on the grid's own log step, as "speeds" of 60·r rpm: a line at
    // order o of ratio r sits at o·r cycles per estimated revolution.
    let rel_step = input.grid.log_step.exp_m1();
    let ratios = SpeedGrid::new(60.0 / Z_REACH, 60.0 * Z_REACH, rel_step);
    let k_lo = ratios.index_of(60.0 / RATIO_REACH);
    let k_hi = ratios.index_of(60.0 * RATIO_REACH);
    let n_ratio = ratios.speed_rpm.len();
    let mut tfrs = [
        Tfr::single_frame(&env.analyser),
        Tfr::single_frame(&raw.analyser),
    ];
    let comb = Comb::new(
        input.orders,
        &ratios,
        &tfrs,
        &TfrChoice {
            raw: &vec![1; n_ratio],
            envelope: &vec![0; n_ratio],
            envelope_shaft: &vec![0; n_ratio],
        },
        input.known_fault,
        Sidebands::ShaftAndCage,
    );
    let mut r_row = vec![0.0f32; n_ratio];
    let ln_r0 = (ratios.speed_rpm[0] / 60.0).ln();
    let ln_g0 = input.grid.speed_rpm[0].ln();
    for (f, row) in lik.chunks_exact_mut(n_grid).enumerate() {
        if !active[f] {
            continue;
        }
        row.fill(OUT_OF_BAND_Z);
        let (s_hat, _, centre_rpm_s) = profile.eval(times[f]);
        if s_hat.is_nan() || s_hat <= MIN_REFERENCE_RPM {
            continue;
        }
        let centre_rev = centre_rpm_s / 60.0;
        let [env_tfr, raw_tfr] = &mut tfrs;
        env.analyser
            .analyse(&env.y, env.spr, centre_rev, env_tfr.row_mut());
        raw.analyser
            .analyse(&raw.y, raw.spr, centre_rev, raw_tfr.row_mut());
        comb.frame_likelihood(&tfrs, 0, &mut r_row);
        zscore_rows(&mut r_row, n_ratio);
        // Grid speed j is ratio grid[j]/ŝ, at fractional ratio index k.
        let offset = (s_hat.ln() + ln_r0 - ln_g0) / input.grid.log_step;
        let j_lo = offset.ceil().max(0.0) as usize;
        let j_hi = ((offset + (n_ratio - 1) as f64).floor().max(0.0) as usize).min(n_grid - 1);
        for (j, v) in row.iter_mut().enumerate().take(j_hi + 1).skip(j_lo) {
            let k = j as f64 - offset;
            let off_anchor = (input.grid.speed_rpm[j] / input.anchor_rpm[f]).ln().abs();
            if k < k_lo as f64 || k > k_hi as f64 || off_anchor > input.anchor_reach[f].ln() {
                continue;
            }
            let k0 = (k.floor() as usize).min(n_ratio - 2);
            let a = (k - k0 as f64) as f32;
            *v = r_row[k0] + a * (r_row[k0 + 1] - r_row[k0]);
        }
    }
}
