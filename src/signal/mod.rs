//! Order-ratio analysis of a vibration record under variable speed, from
//! samples and a shaft speed profile to an envelope order spectrum and the
//! band's evidence (impulsiveness, level). What the spectrum says about a
//! fault is [`crate::diagnosis`]'s; [`crate::analysis`] runs both.
//!
//! Pipeline ([`order_analysis`]): shaft angle from the exact integral of the speed
//! ([`angle`]); the slow start/stop stretches left out; the resonance band
//! found by the fast kurtogram ([`kurtogram`]) or given; a linear-phase FIR
//! band-pass ([`fir`]); the squared envelope of its analytic signal
//! ([`analytic`]); then either computed order tracking (anti-aliasing
//! low-pass, resampling on a uniform angle grid, local normalisation by
//! Eqs. 17–19 ([`normalise`]), FFT) or the angle–time approach of
//! Eqs. 20–21 ([`angle_time`]).

pub mod analytic;
pub mod angle;
pub mod angle_time;
pub mod band_envelope;
mod error;
pub mod fft;
pub mod fir;
pub mod kurtogram;
pub mod normalise;
mod options;
pub mod order_spectrum;
mod overlap_save;
mod pipeline;

pub use angle_time::OrderFrequencyMap;
pub use error::AnalysisError;
pub use options::{
    BandSelection, MapOutput, SpectrumOptions, DEFAULT_MAX_ORDER_FACTOR,
    DEFAULT_MIN_SPEED_FRACTION, DEFAULT_NORMALISATION_REVS,
};
pub use order_spectrum::{OrderMethod, OrderSpectrum, Peak};
pub use pipeline::{order_analysis, BandEvidence, BandSource, OrderAnalysis};
