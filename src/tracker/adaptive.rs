//! Second pass of the likelihood: in each frame, one window for every
//! candidate speed, its length set by the first pass's ridge.
//!
//! The first pass gives each octave of candidates its own window of a fixed
//! number of revolutions, which resolves orders at any speed but compares
//! candidates on unequal data: a stationary line seen through a 1 s window
//! scores five times the power it scores through a 0.2 s one. On constant-
//! speed records with strong shaft harmonics in the envelope (CWRU) that
//! lets a slow candidate, whose fault comb happens to fit the shaft
//! harmonics (s/2×BSF), outscore the true speed. Here every candidate of a
//! frame is read from the same window, sized for the speed the first pass
//! found there, so the comparison is fair and the slow ends still get long
//! windows.

use realfft::RealFftPlanner;

use crate::bearing::CharacteristicOrders;

use super::comb::{Comb, Family, SpeedGrid, TfrChoice};
use super::tfr::{FrameAnalyser, Tfr};

/// Longest window, s: six revolutions down to 180 rpm. Longer windows would
/// cost FFTs of the full envelope band far beyond the 1 s budget and smear
/// any speed change; slower stretches are left to the first pass's ridge.
const MAX_WINDOW_S: f64 = 2.0;
/// Window lengths are rounded to octaves below [`MAX_WINDOW_S`] so that a
/// few FFT plans and comb tables serve every frame.
const MAX_CLASSES: usize = 8;

/// Signals and settings of the second pass.
pub(crate) struct AdaptiveInput<'a> {
    pub envelope: &'a [f64],
    pub env_rate_hz: f64,
    pub env_max_hz: f64,
    pub raw: &'a [f64],
    pub raw_rate_hz: f64,
    pub raw_max_hz: f64,
    pub orders: &'a CharacteristicOrders,
    pub grid: &'a SpeedGrid,
    /// Speed the first pass found in each frame, rpm.
    pub reference_rpm: &'a [f64],
    pub window_revolutions: f64,
    pub hop_s: f64,
    /// The fault family the record is known to carry, if any.
    pub known_fault: Option<Family>,
}

/// One window length: analysers, one-frame TFRs and the comb's tables.
struct Class {
    env: FrameAnalyser,
    raw: FrameAnalyser,
    tfrs: [Tfr; 2],
    comb: Comb,
}

/// Likelihood (frames × grid, row-major), not yet z-scored.
pub(crate) fn adaptive_likelihood(input: &AdaptiveInput) -> Vec<f32> {
    let mut planner = RealFftPlanner::<f64>::new();
    let n_grid = input.grid.speed_rpm.len();
    let n_frames = input.reference_rpm.len();
    let env_choice = vec![0usize; n_grid];
    let raw_choice = vec![1usize; n_grid];
    let mut classes: Vec<Option<Class>> = (0..MAX_CLASSES).map(|_| None).collect();
    let mut lik = vec![0.0f32; n_frames * n_grid];
    for (f, row) in lik.chunks_exact_mut(n_grid).enumerate() {
        let want_s = input.window_revolutions * 60.0 / input.reference_rpm[f];
        let c = ((MAX_WINDOW_S / want_s).log2().round().max(0.0) as usize).min(MAX_CLASSES - 1);
        let class = classes[c].get_or_insert_with(|| {
            let window_s = MAX_WINDOW_S / 2f64.powi(c as i32);
            let env = FrameAnalyser::new(
                input.env_rate_hz,
                (window_s * input.env_rate_hz).round() as usize,
                input.env_max_hz,
                &mut planner,
            );
            let raw = FrameAnalyser::new(
                input.raw_rate_hz,
                (window_s * input.raw_rate_hz).round() as usize,
                input.raw_max_hz,
                &mut planner,
            );
            let tfrs = [Tfr::single_frame(&env), Tfr::single_frame(&raw)];
            let comb = Comb::new(
                input.orders,
                input.grid,
                &tfrs,
                &TfrChoice {
                    raw: &raw_choice,
                    envelope: &env_choice,
                },
                input.known_fault,
            );
            Class {
                env,
                raw,
                tfrs,
                comb,
            }
        });
        let t = f as f64 * input.hop_s;
        let [env_tfr, raw_tfr] = &mut class.tfrs;
        class
            .env
            .analyse(input.envelope, input.env_rate_hz, t, env_tfr.row_mut());
        class
            .raw
            .analyse(input.raw, input.raw_rate_hz, t, raw_tfr.row_mut());
        class.comb.frame_likelihood(&class.tfrs, 0, row);
    }
    lik
}
