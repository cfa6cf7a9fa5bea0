//! The views of the record every stage works on: the squared envelope of
//! the most impulsive band and the raw low band, each at a rate just high
//! enough for the orders it must show, with their whole-record spectra.

use realfft::RealFftPlanner;
use rustfft::FftPlanner;

use crate::bearing::CharacteristicOrders;

use super::comb::{max_order, Source};
use super::kurtosis::{kurtosis_band, Band};
use super::spectrum::Spectrum;

/// Narrowest envelope band, Hz: a resonance with 5 % damping at 15 kHz is
/// 1.5 kHz wide; narrower bands lose the impacts' energy.
const MIN_BAND_HZ: f64 = 1500.0;
/// The band may use at most this fraction of the room between the raw low
/// band and Nyquist.
const MAX_BAND_FRACTION: f64 = 0.9;
/// Low-pass edges keep this fraction of the new Nyquist: room for the
/// raised-cosine roll-off.
pub(crate) const PASSBAND_OF_NYQUIST: f64 = 0.8;
/// Roll-off width of the low-pass edges, fraction of the cut.
pub(crate) const TAPER_FRACTION: f64 = 0.1;

/// The record's envelope and raw low band.
pub(crate) struct Signals {
    pub duration_s: f64,
    pub fs_hz: f64,
    /// Resonance band whose envelope is analysed.
    pub band: Band,
    /// Spectrum of the raw record.
    pub raw_spec: Spectrum,
    /// Squared envelope of the band, its rate and spectrum.
    pub envelope: Vec<f64>,
    pub env_rate_hz: f64,
    pub env_spec: Spectrum,
    /// Highest envelope frequency worth reading, Hz.
    pub env_max_hz: f64,
    /// The raw record low-passed at `raw_cut_hz`, and its rate.
    pub raw_low: Vec<f64>,
    pub raw_rate_hz: f64,
    pub raw_cut_hz: f64,
}

impl Signals {
    /// The views of `samples` (at `fs_hz`) for speeds up to `hi_rpm` (the
    /// guarded grid's top) and lines up to `max_rpm` in the envelope.
    pub(crate) fn prepare(
        samples: &[f64],
        fs_hz: f64,
        orders: &CharacteristicOrders,
        max_rpm: f64,
        hi_rpm: f64,
        rp: &mut RealFftPlanner<f64>,
    ) -> Self {
        let duration_s = samples.len() as f64 / fs_hz;
        let mut cp = FftPlanner::<f64>::new();
        let nyquist = 0.5 * fs_hz;
        let raw_cut_hz = (max_order(orders, Source::Raw) * hi_rpm / 60.0).min(0.25 * nyquist);
        let env_need_hz = max_order(orders, Source::Envelope) * max_rpm / 60.0;
        let room_hz = nyquist - raw_cut_hz;
        let width_hz = env_need_hz
            .max(MIN_BAND_HZ)
            .min(MAX_BAND_FRACTION * room_hz);
        let band = kurtosis_band(samples, fs_hz, width_hz, raw_cut_hz);
        let raw_spec = Spectrum::of(samples, fs_hz, rp);
        let band_w = band.hi_hz - band.lo_hz;
        let baseband = raw_spec.analytic_band(
            band.lo_hz,
            band.hi_hz,
            TAPER_FRACTION * band_w,
            // |z|² spans twice the band's half-width on each side.
            2.0 * band_w / PASSBAND_OF_NYQUIST,
            &mut cp,
        );
        let env_rate_hz = baseband.rate_hz;
        let n_env = ((duration_s * env_rate_hz).round() as usize).min(baseband.samples.len());
        let envelope: Vec<f64> = baseband.samples[..n_env]
            .iter()
            .map(|c| c.norm_sqr())
            .collect();
        drop(baseband);
        let env_spec = Spectrum::of(&envelope, env_rate_hz, rp);
        let (mut raw_low, raw_rate_hz) = raw_spec.lowpass(
            raw_cut_hz,
            TAPER_FRACTION * raw_cut_hz,
            (1.0 + TAPER_FRACTION) * raw_cut_hz / (0.5 * PASSBAND_OF_NYQUIST),
            rp,
        );
        raw_low.truncate(((duration_s * raw_rate_hz).round() as usize).min(raw_low.len()));
        Self {
            duration_s,
            fs_hz,
            band,
            raw_spec,
            env_max_hz: (max_order(orders, Source::Envelope) * hi_rpm / 60.0).min(band_w),
            envelope,
            env_rate_hz,
            env_spec,
            raw_low,
            raw_rate_hz,
            raw_cut_hz,
        }
    }
}
