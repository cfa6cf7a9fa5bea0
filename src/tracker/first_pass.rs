//! The first pass: the comb on short-time spectra in time, one window
//! length per octave of candidate speed.
//!
//! Its windows span [`FIRST_PASS_REVOLUTIONS`] revolutions of the speed
//! they serve. Fewer revolutions resolve fewer orders but smear less: a
//! line of order o in a window of N revolutions at speed s accelerating at
//! a sweeps o·60·a·N/s² orders against a resolution of 1/N, so the smear
//! grows as N². At 3 revolutions the first BPFO harmonic of Eq. 25's sine
//! stage (1257 rpm/s at 1600 rpm) sweeps 0.6 orders, at 6 revolutions 2.5;
//! the first pass only has to land near the speed, and the order-domain
//! passes, whose lines do not sweep, resolve the rest.

use realfft::RealFftPlanner;

use crate::bearing::CharacteristicOrders;

use super::comb::{
    max_order, Comb, Family, Sidebands, Source, SpeedGrid, TfrChoice, SHAFT_HARMONICS,
};
use super::confidence::zscore_rows;
use super::signals::{Signals, PASSBAND_OF_NYQUIST, TAPER_FRACTION};
use super::tfr::{FrameSpec, Tfr};

/// Window of the time-domain passes, revolutions of the speed served.
pub(crate) const FIRST_PASS_REVOLUTIONS: f64 = 3.0;

/// The first pass's spectra, comb and likelihood.
pub(crate) struct FirstPass {
    pub tfrs: Vec<Tfr>,
    pub comb: Comb,
    /// z-scored likelihood, frames × grid.
    pub lik: Vec<f32>,
}

/// The first pass over `n_frames` frames `hop_s` apart, on `grid` (whose
/// lowest speed is `lo_rpm`).
pub(crate) fn first_pass(
    sig: &Signals,
    orders: &CharacteristicOrders,
    grid: &SpeedGrid,
    (n_frames, hop_s): (usize, f64),
    known_fault: Option<Family>,
    shaft_revolutions: f64,
    rp: &mut RealFftPlanner<f64>,
) -> FirstPass {
    let lo_rpm = grid.speed_rpm[0];
    let hi_rpm = grid.speed_rpm[grid.speed_rpm.len() - 1];
    let n_levels = ((hi_rpm / lo_rpm).log2().ceil() as usize).max(1);
    // Per octave: the envelope for the fault lines, the envelope for its
    // shaft lines, the raw low band for the raw shaft lines.
    let mut tfrs = Vec::with_capacity(3 * n_levels);
    for level in 0..n_levels {
        let top_rpm = lo_rpm * 2f64.powi(level as i32 + 1);
        let centre_rpm = top_rpm / std::f64::consts::SQRT_2;
        for (spec, order, nyq_limit, revolutions) in [
            (
                &sig.env_spec,
                max_order(orders, Source::Envelope),
                0.5 * sig.env_rate_hz,
                FIRST_PASS_REVOLUTIONS,
            ),
            (
                &sig.env_spec,
                SHAFT_HARMONICS as f64,
                0.5 * sig.env_rate_hz,
                shaft_revolutions,
            ),
            (
                &sig.raw_spec,
                max_order(orders, Source::Raw),
                0.5 * sig.fs_hz,
                shaft_revolutions,
            ),
        ] {
            let window_s = revolutions * 60.0 / centre_rpm;
            let cut = (order * top_rpm / 60.0).min(PASSBAND_OF_NYQUIST * nyq_limit);
            let (x, rate) = spec.lowpass(
                cut,
                TAPER_FRACTION * cut,
                (1.0 + TAPER_FRACTION) * cut / (0.5 * PASSBAND_OF_NYQUIST),
                rp,
            );
            let n_keep = ((sig.duration_s * rate).round() as usize).min(x.len());
            let frame = FrameSpec {
                n_frames,
                hop_s,
                n_win: (window_s * rate).round() as usize,
                max_hz: cut,
            };
            tfrs.push(Tfr::compute(&x[..n_keep], rate, &frame, rp));
        }
    }
    let n_grid = grid.speed_rpm.len();
    let level_of: Vec<usize> = grid
        .speed_rpm
        .iter()
        .map(|&s| ((s / lo_rpm).log2().floor().max(0.0) as usize).min(n_levels - 1))
        .collect();
    let env_tfr: Vec<usize> = level_of.iter().map(|l| 3 * l).collect();
    let env_shaft_tfr: Vec<usize> = level_of.iter().map(|l| 3 * l + 1).collect();
    let raw_tfr: Vec<usize> = level_of.iter().map(|l| 3 * l + 2).collect();
    let comb = Comb::new(
        orders,
        grid,
        &tfrs,
        &TfrChoice {
            raw: &raw_tfr,
            envelope: &env_tfr,
            envelope_shaft: &env_shaft_tfr,
        },
        known_fault,
        time_domain_sidebands(known_fault),
    );
    let mut lik = vec![0.0f32; n_frames * n_grid];
    for (f, row) in lik.chunks_exact_mut(n_grid).enumerate() {
        comb.frame_likelihood(&tfrs, f, row);
    }
    zscore_rows(&mut lik, n_grid);
    FirstPass { tfrs, comb, lik }
}

/// The sidebands the time-domain passes read: the cage's too when the one
/// fault family scored is a roller's, which then competes with no other
/// family (see [`Sidebands`]).
pub(crate) fn time_domain_sidebands(known_fault: Option<Family>) -> Sidebands {
    match known_fault {
        Some(Family::RollerBothRaces | Family::RollerSpin) => Sidebands::ShaftAndCage,
        _ => Sidebands::Shaft,
    }
}
