//! The angle–time approach (the paper's Eqs. 20–21): short-time spectra of
//! the signal at uniform shaft-angle steps, then a Fourier transform over
//! angle of their squared magnitude, giving an order–frequency map; summed
//! over the band it is an enhanced envelope order spectrum.
//!
//! The short-time window has a fixed duration T (the frequency axis stays
//! in Hz) and is positioned at uniform angle steps (Eq. 17's τ(φ)). The
//! squared magnitude is normalised by its local mean over a window of whole
//! revolutions (Eqs. 17–19, see [`super::normalise`]). T is chosen so the
//! window does not smear the highest order of interest at top speed:
//! T = 1/(Ω_max·f_max); the window's own smoothing then scales an order Ω
//! at speed f by the Hann² window's transform at Ω·f (≥ 2/3 up to Ω_max at
//! top speed), which lowers high harmonics slightly but not their
//! significance over the neighbouring floor.
//!
//! # References
//! - D. Abboud, J. Antoni, S. Sieg-Zieba, M. Eltabach, *Envelope analysis
//!   of rotating machine vibrations in variable speed conditions: a
//!   comprehensive treatment*, MSSP 84 (2017) 200–226, and D. Abboud et
//!   al., *The spectral analysis of cyclo-non-stationary signals*, MSSP 75
//!   (2016) 280–300 (angle–time cyclic spectrum, order–frequency spectral
//!   correlation, its integration over frequency).
//! - Liu et al., Eqs. 20–21.

use super::angle::AngleTrack;
use super::fft::Planner;
use super::normalise::{local_mean, normalising_gain};
use super::order_spectrum::{OrderMethod, OrderSpectrum};

/// Fewest samples in a short-time window: below this the window has too
/// few frequency bins to tell the band from the rest of the spectrum.
pub const MIN_WINDOW_SAMPLES: usize = 16;

/// Parameters of the angle–time analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngleTimeParams {
    /// Band to integrate over, Hz.
    pub band_hz: (f64, f64),
    /// Short-time window length, samples.
    pub window_samples: usize,
    /// Angle steps per revolution.
    pub steps_per_rev: f64,
    /// Normalisation window, revolutions.
    pub normalisation_revs: f64,
    /// Highest order kept.
    pub max_order: f64,
}

/// Order–frequency map ATS(Ω, f) (Eq. 21), amplitudes.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OrderFrequencyMap {
    /// Frequency of each column, Hz.
    pub frequency_hz: Vec<f64>,
    /// Order of each row.
    pub order: Vec<f64>,
    /// `amplitude[row][column]`.
    pub amplitude: Vec<Vec<f64>>,
}

/// Result of the angle–time analysis.
pub struct AngleTimeResult {
    /// Enhanced envelope order spectrum (the map summed over the band).
    pub spectrum: OrderSpectrum,
    /// The map itself, when asked for.
    pub map: Option<OrderFrequencyMap>,
}

/// Runs Eqs. 20–21 on `x` (raw samples) along `track`.
pub fn angle_time(
    x: &[f64],
    track: &AngleTrack,
    params: &AngleTimeParams,
    keep_map: bool,
    planner: &mut Planner,
) -> AngleTimeResult {
    let nw = params.window_samples.max(MIN_WINDOW_SAMPLES);
    let fs = track.fs_hz;
    let fft = planner.forward_real(nw);
    let mut frame = fft.make_input_vec();
    let mut spec = fft.make_output_vec();
    let hann: Vec<f64> = (0..nw)
        .map(|i| 0.5 - 0.5 * (std::f64::consts::TAU * (i as f64 + 0.5) / nw as f64).cos())
        .collect();
    let df = fs / nw as f64;
    let mut k_lo = (params.band_hz.0 / df).ceil() as usize;
    let mut k_hi = ((params.band_hz.1 / df).floor() as usize).min(nw / 2);
    if k_lo > k_hi {
        // Band narrower than one bin: the bin nearest its centre.
        let k = ((0.5 * (params.band_hz.0 + params.band_hz.1) / df).round() as usize).min(nw / 2);
        (k_lo, k_hi) = (k, k);
    }
    let n_f = k_hi - k_lo + 1;

    // Angle grid → window centres, as in computed order tracking.
    let (i0, i1) = track.span();
    let start_rev = track.rev(i0);
    let m = ((track.rev(i1 - 1) - start_rev) * params.steps_per_rev).floor() as usize;
    let mut energy = Vec::with_capacity(m);
    let mut kept = Vec::with_capacity(m);
    let mut cells = if keep_map {
        Vec::with_capacity(m * n_f)
    } else {
        Vec::new()
    };
    let mut i = i0;
    // The next kept sample's angle, evaluated once as i walks forward
    // (none past the span).
    let next_rev = |i: usize| {
        if i + 1 < i1 {
            track.rev(i + 1)
        } else {
            f64::INFINITY
        }
    };
    let mut rev_next = next_rev(i);
    for j in 0..m {
        let theta = start_rev + j as f64 / params.steps_per_rev;
        while rev_next <= theta {
            i += 1;
            rev_next = next_rev(i);
        }
        let start = i as isize - (nw / 2) as isize;
        let inside = start >= 0 && (start as usize + nw) <= x.len() && track.is_kept(i);
        if inside {
            let seg = &x[start as usize..start as usize + nw];
            let mean = seg.iter().sum::<f64>() / nw as f64;
            for ((f, &v), &w) in frame.iter_mut().zip(seg).zip(&hann) {
                *f = (v - mean) * w;
            }
            fft.process(&mut frame, &mut spec)
                .expect("buffer lengths come from the plan");
            let mut e = 0.0;
            for c in &spec[k_lo..=k_hi] {
                let p = c.norm_sqr();
                e += p;
                if keep_map {
                    cells.push(p);
                }
            }
            energy.push(e);
        } else {
            energy.push(0.0);
            if keep_map {
                cells.extend(std::iter::repeat_n(0.0, n_f));
            }
        }
        kept.push(inside);
    }
    let window = (params.normalisation_revs * params.steps_per_rev).round() as usize;
    let gain = normalising_gain(&local_mean(&energy, &kept, window), &kept);
    let normalised = |series: &mut Vec<f64>| {
        for (v, (&g, &k)) in series.iter_mut().zip(gain.iter().zip(&kept)) {
            *v = if k && g > 0.0 { g * *v } else { 0.0 };
        }
        let count = kept.iter().filter(|&&k| k).count().max(1) as f64;
        let mean = series.iter().sum::<f64>() / count;
        for (v, &k) in series.iter_mut().zip(&kept) {
            if k {
                *v -= mean;
            }
        }
    };
    let mut e = energy;
    normalised(&mut e);
    let spectrum = OrderSpectrum::from_angle_signal(
        &e,
        params.steps_per_rev,
        params.max_order,
        OrderMethod::AngleTime,
        planner,
    );
    let map = keep_map.then(|| {
        let mut amplitude: Vec<Vec<f64>> = vec![Vec::with_capacity(n_f); spectrum.order.len()];
        let mut column = vec![0.0; m];
        for f in 0..n_f {
            for (j, c) in column.iter_mut().enumerate() {
                *c = cells[j * n_f + f];
            }
            normalised(&mut column);
            let s = OrderSpectrum::from_angle_signal(
                &column,
                params.steps_per_rev,
                params.max_order,
                OrderMethod::AngleTime,
                planner,
            );
            for (row, a) in amplitude.iter_mut().zip(s.amplitude) {
                row.push(a);
            }
        }
        OrderFrequencyMap {
            frequency_hz: (k_lo..=k_hi).map(|k| k as f64 * df).collect(),
            order: spectrum.order.clone(),
            amplitude,
        }
    });
    AngleTimeResult { spectrum, map }
}
