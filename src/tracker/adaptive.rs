//! Second pass of the likelihood: in each frame, one window for every
//! candidate speed, its length set by the first pass's ridge (its speed,
//! and its acceleration: see [`window_revolutions`]).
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
use super::first_pass::time_domain_sidebands;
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
    /// Window length for the fault lines in each frame, revolutions of
    /// its reference speed.
    pub window_revolutions: &'a [f64],
    /// Window length for the shaft lines, revolutions.
    pub shaft_revolutions: f64,
    pub hop_s: f64,
    /// The fault family the record is known to carry, if any.
    pub known_fault: Option<Family>,
}

/// One window length's analysers.
struct Analysers {
    env: FrameAnalyser,
    raw: FrameAnalyser,
}

/// One pair of window lengths (fault lines, shaft lines): their one-frame
/// TFRs (envelope for the fault lines, envelope for its shaft lines, raw)
/// and the comb's tables.
struct Pair {
    tfrs: [Tfr; 3],
    comb: Comb,
}

/// The window class (an octave below [`MAX_WINDOW_S`]) of `revolutions`
/// at `rpm`.
fn class_of(revolutions: f64, rpm: f64) -> usize {
    let want_s = revolutions * 60.0 / rpm;
    ((MAX_WINDOW_S / want_s).log2().round().max(0.0) as usize).min(MAX_CLASSES - 1)
}

/// Likelihood (frames × grid, row-major), not yet z-scored.
pub(crate) fn adaptive_likelihood(input: &AdaptiveInput) -> Vec<f32> {
    let mut planner = RealFftPlanner::<f64>::new();
    let n_grid = input.grid.speed_rpm.len();
    let n_frames = input.reference_rpm.len();
    let choice = (
        vec![0usize; n_grid],
        vec![1usize; n_grid],
        vec![2usize; n_grid],
    );
    let mut analysers: Vec<Option<Analysers>> = (0..MAX_CLASSES).map(|_| None).collect();
    let mut pairs: Vec<Option<Pair>> = (0..MAX_CLASSES * MAX_CLASSES).map(|_| None).collect();
    let mut lik = vec![0.0f32; n_frames * n_grid];
    for (f, row) in lik.chunks_exact_mut(n_grid).enumerate() {
        let rpm = input.reference_rpm[f];
        let classes = [
            class_of(input.window_revolutions[f], rpm),
            class_of(input.shaft_revolutions, rpm),
        ];
        for &c in &classes {
            analysers[c].get_or_insert_with(|| {
                let window_s = MAX_WINDOW_S / 2f64.powi(c as i32);
                Analysers {
                    env: FrameAnalyser::new(
                        input.env_rate_hz,
                        (window_s * input.env_rate_hz).round() as usize,
                        input.env_max_hz,
                        &mut planner,
                    ),
                    raw: FrameAnalyser::new(
                        input.raw_rate_hz,
                        (window_s * input.raw_rate_hz).round() as usize,
                        input.raw_max_hz,
                        &mut planner,
                    ),
                }
            });
        }
        let [fault_c, shaft_c] = classes;
        let pair = pairs[fault_c * MAX_CLASSES + shaft_c].get_or_insert_with(|| {
            let fault = analysers[fault_c].as_ref().expect("made above");
            let shaft = analysers[shaft_c].as_ref().expect("made above");
            let tfrs = [
                Tfr::single_frame(&fault.env),
                Tfr::single_frame(&shaft.env),
                Tfr::single_frame(&shaft.raw),
            ];
            let comb = Comb::new(
                input.orders,
                input.grid,
                &tfrs,
                &TfrChoice {
                    envelope: &choice.0,
                    envelope_shaft: &choice.1,
                    raw: &choice.2,
                },
                input.known_fault,
                time_domain_sidebands(input.known_fault),
            );
            Pair { tfrs, comb }
        });
        let t = f as f64 * input.hop_s;
        let [env_tfr, env_shaft_tfr, raw_tfr] = &mut pair.tfrs;
        let fault = analysers[fault_c].as_mut().expect("made above");
        fault
            .env
            .analyse(input.envelope, input.env_rate_hz, t, env_tfr.row_mut());
        let shaft = analysers[shaft_c].as_mut().expect("made above");
        shaft.env.analyse(
            input.envelope,
            input.env_rate_hz,
            t,
            env_shaft_tfr.row_mut(),
        );
        shaft
            .raw
            .analyse(input.raw, input.raw_rate_hz, t, raw_tfr.row_mut());
        pair.comb.frame_likelihood(&pair.tfrs, 0, row);
    }
    lik
}

/// Window length of each frame, revolutions: as many as the ridge's local
/// acceleration lets a line of order `order` stay within one resolution
/// cell, between `fewest` and `most`.
///
/// A line of order o in a window of N revolutions at speed s accelerating
/// at a sweeps o·60·a·N/s² orders against a resolution of 1/N: it stays
/// within one cell for N ≤ s / √(60·o·a). A steady shaft (CWRU, MFPT,
/// the Sec. 4.2 plateaus) keeps `most`; Eq. 25's ramps and sine get
/// `fewest`.
pub(crate) fn window_revolutions(
    reference_rpm: &[f64],
    hop_s: f64,
    order: f64,
    (fewest, most): (f64, f64),
) -> Vec<f64> {
    let n = reference_rpm.len();
    (0..n)
        .map(|f| {
            let (a, b) = (f.saturating_sub(1), (f + 1).min(n - 1));
            if b == a {
                return most;
            }
            let accel = (reference_rpm[b] - reference_rpm[a]).abs() / ((b - a) as f64 * hop_s);
            let fit = reference_rpm[f] / (60.0 * order * accel).sqrt();
            fit.clamp(fewest, most)
        })
        .collect()
}
