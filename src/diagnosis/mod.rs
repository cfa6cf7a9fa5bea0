//! Fault verdicts from an order spectrum: harmonics of each fault family
//! located, their significance over the local noise floor measured, and a
//! family named only when its lines are significant *and* the band signal
//! is impulsive.
//!
//! Why not peak position alone: after the local z-score (Eqs. 17–19) a
//! healthy bearing also shows a line at BPFO, from rollers passing the
//! load zone (varying compliance; `docs/paper-notes.md`), at nearly the
//! z-scored strength of a fault line; only the absolute level tells them
//! apart. The verdict therefore needs (1) significance: lines far above
//! the local noise floor, with lines better explained by shaft orders or
//! by another family discounted, and (2) level: an absolute band level
//! above a healthy limit, which only the user can give
//! ([`DiagnosisOptions::min_band_rms`]); without one the verdict says so.
//! `docs/analysis.md` explains the rules and their numbers.

mod harmonics;
mod line;
mod verdict;

pub use harmonics::{find_harmonics, Explanation, HarmonicPeak};
pub use line::{search_line, LineSearch};
pub use verdict::{diagnose, Diagnosis};

use crate::bearing::Family;
use crate::signal::AnalysisError;

/// Harmonics k = 1..=this are `family`'s main lines: a fault shows at
/// least one of them. For a roller it is 1×BSF or 2×BSF (a defect striking
/// both races shows at 2×BSF and not at BSF, `docs/paper-notes.md`, "Fault
/// kinematics"); for the races the fundamental. Higher harmonics alone are
/// as likely sidebands of something else.
pub fn main_harmonics(family: Family) -> usize {
    match family {
        Family::Roller => 2,
        Family::Outer | Family::Inner => 1,
    }
}

/// One fault family's harmonics as found in a spectrum.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FaultFinding {
    /// Family.
    pub kind: Family,
    /// Its theoretical fundamental order (BPFO, BPFI or BSF).
    pub theory_order: f64,
    /// Harmonics k = 1, 2, ….
    pub harmonics: Vec<HarmonicPeak>,
    /// −log10 of the family's joint false-alarm probability (the product
    /// over its harmonics that nothing else explains): 0 for pure noise,
    /// larger is stronger.
    pub evidence: f64,
}

/// Half-width of the fundamental's search window as a fraction of its
/// expected order. Rolling bearings slip: measured fault orders of real
/// bearings typically differ from kinematic theory by 1–2 % (Randall &
/// Antoni, MSSP 25 (2011) 485–520, Sec. 2.1); the MFPT outer-race lines
/// sit 0.5–1.4 % below theory. Windows of neighbouring families may then
/// overlap (CWRU 3×BPFO = 10.754 and 2×BPFI = 10.830); a line claimed by
/// two families counts only for the stronger one (see [`diagnose`]).
pub const DEFAULT_SLIP_FRACTION: f64 = 0.02;

/// The search window is never narrower than this many resolution bins
/// each side: a line falls within ±0.5 bin of its nearest bin, and the
/// Hann main lobe is ±2 bins.
pub const DEFAULT_MIN_SEARCH_BINS: f64 = 3.0;

/// Probability that noise alone produces a peak this large in a search
/// window, below which a harmonic is called significant. 1e-3 over the
/// 3 × 3 windows of an analysis gives < 1 % chance of any false line.
pub const DEFAULT_HARMONIC_ALPHA: f64 = 1e-3;

/// Joint evidence (−log10 of the product of the harmonics' false-alarm
/// probabilities) a family needs: 5, i.e. 1e-5, e.g. one harmonic 15 dB
/// over the floor or two at 12 dB.
pub const DEFAULT_MIN_EVIDENCE: f64 = 5.0;

/// Peak search and verdict rules.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DiagnosisOptions {
    /// Harmonics searched per family.
    pub harmonics: usize,
    /// See [`DEFAULT_SLIP_FRACTION`].
    pub slip_fraction: f64,
    /// See [`DEFAULT_MIN_SEARCH_BINS`].
    pub min_search_bins: f64,
    /// See [`DEFAULT_HARMONIC_ALPHA`].
    pub harmonic_alpha: f64,
    /// See [`DEFAULT_MIN_EVIDENCE`].
    pub min_evidence: f64,
    /// Least kurtosis of the z-scored squared envelope (E[e²]/E[e]² − 2
    /// with e = |x + jHx|²) for a fault verdict; `None` applies no gate.
    /// Gaussian noise gives 0, a constant tone −1, Gaussian noise
    /// amplitude-modulated by 1 + m·cos at most 1.89 (m = 1). Off by
    /// default: on the real data the clearly faulty CWRU IR007 scores 1.6
    /// while healthy IMS channels reach 2.3 (docs/analysis.md).
    pub min_impulsiveness: Option<f64>,
    /// Least RMS of the band-passed signal (input units) for any fault
    /// verdict; `None` applies no level gate. Only the user knows what a
    /// healthy level is for a given machine and sensor.
    pub min_band_rms: Option<f64>,
}

impl Default for DiagnosisOptions {
    fn default() -> Self {
        Self {
            harmonics: 3,
            slip_fraction: DEFAULT_SLIP_FRACTION,
            min_search_bins: DEFAULT_MIN_SEARCH_BINS,
            harmonic_alpha: DEFAULT_HARMONIC_ALPHA,
            min_evidence: DEFAULT_MIN_EVIDENCE,
            min_impulsiveness: None,
            min_band_rms: None,
        }
    }
}

impl DiagnosisOptions {
    /// Checks every field's rule.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        let bad = |field, rule: &str| {
            Err(AnalysisError::Option {
                field,
                rule: rule.into(),
            })
        };
        if !(1..=10).contains(&self.harmonics) {
            return bad("harmonics", "must be between 1 and 10");
        }
        if !(self.slip_fraction >= 0.0 && self.slip_fraction < 0.2) {
            return bad("slip_fraction", "must be in [0, 0.2)");
        }
        if !(self.min_search_bins >= 1.0 && self.min_search_bins.is_finite()) {
            return bad("min_search_bins", "must be at least 1");
        }
        if !(self.harmonic_alpha > 0.0 && self.harmonic_alpha < 1.0) {
            return bad("harmonic_alpha", "must lie strictly between 0 and 1");
        }
        if !(self.min_evidence.is_finite() && self.min_evidence >= 0.0) {
            return bad("min_evidence", "must be a non-negative number");
        }
        if self.min_impulsiveness.is_some_and(|k| !k.is_finite()) {
            return bad("min_impulsiveness", "must be a finite number");
        }
        if let Some(r) = self.min_band_rms {
            if !(r.is_finite() && r >= 0.0) {
                return bad("min_band_rms", "must be a non-negative number");
            }
        }
        Ok(())
    }
}
