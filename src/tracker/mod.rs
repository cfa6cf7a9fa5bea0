//! Tacholess shaft-speed estimation from vibration, and speed from a tacho
//! channel.
//!
//! The paper's rig had no tachometer; its speed curves were extracted from
//! the vibration and fitted with quartics (Sec. 4.2). [`track`] does the
//! same from a raw acceleration record:
//!
//! 1. the resonance band with the highest spectral kurtosis is chosen and
//!    its squared envelope formed ([`kurtosis`], [`spectrum`]);
//! 2. short-time spectra of the envelope and of the raw low band are formed
//!    with windows of a fixed number of shaft revolutions, one per octave of
//!    candidate speed ([`tfr`]);
//! 3. a multi-order comb (shaft 1×–3×, BPFO, BPFI, 2×BSF, BSF and their
//!    harmonics) scores every candidate speed in every frame ([`comb`]);
//! 4. a Viterbi ridge with an acceleration bound picks the path ([`ridge`]);
//!    the comb is then re-evaluated with one window per frame, sized for the
//!    speed found there, and the ridge re-run ([`adaptive`]); each frame
//!    gets a confidence and flags ([`confidence`]);
//! 5. order-domain passes: the signals resampled at uniform angle steps of
//!    the current estimate (sweeping lines stand still), the comb and ridge
//!    there, repeated until the ridge stops moving ([`iterate`],
//!    [`order_domain`]); speed jumps are located between frames by the
//!    phase coherence of the fault lines across them ([`jump`]);
//! 6. frames become rows: no estimate (NaN, confidence 0) where the record
//!    has no evidence, jumps as steps ([`rows`]);
//! 7. the ridge is refined by angular resampling, order-domain band-pass and
//!    phase demodulation of the strongest lines ([`refine`]);
//! 8. optionally a polynomial is fitted ([`fit`]).
//!
//! # References
//! - Q. Leclère, H. André, J. Antoni, *A multi-order probabilistic approach
//!   for instantaneous angular speed tracking*, MSSP 81 (2016) 375–386.
//! - J. Urbanek, T. Barszcz, J. Antoni, *A two-step procedure for estimation
//!   of instantaneous rotational speed with large fluctuations*, MSSP 38
//!   (2013) 96–102.

mod adaptive;
mod angle;
pub mod chart;
mod comb;
mod confidence;
mod error;
mod family;
mod first_pass;
pub mod fit;
mod iterate;
mod jump;
mod kurtosis;
mod order_domain;
mod pipeline;
mod refine;
mod ridge;
mod rows;
mod scale;
pub mod score;
mod signals;
mod spectrum;
pub mod tacho;
mod tfr;
mod validate;

pub use comb::Family;
pub use error::TrackerError;
pub use fit::PolyFit;
pub use kurtosis::Band;
pub use pipeline::track;
pub use scale::ScaleRival;
pub use tacho::{tacho_speed, TachoSpeed};

use crate::speed::{SpeedProfile, Tabulated};

/// Whether the ridge is refined by phase demodulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Refinement {
    /// Ridge only: resolution of the speed grid and the windows.
    None,
    /// Two-step refinement: angular resampling by the ridge, band-pass of
    /// the strongest order lines, phase demodulation (Urbanek et al. 2013).
    PhaseDemodulation,
}

/// Settings of [`track`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrackerOptions {
    /// Lowest speed to look for, rpm.
    pub min_rpm: f64,
    /// Highest speed to look for, rpm.
    pub max_rpm: f64,
    /// Largest shaft acceleration the ridge may follow, rpm/s.
    pub max_accel_rpm_per_s: f64,
    /// Degree of the polynomial fitted to the confident part, if any (the
    /// paper fits quartics, degree 4).
    pub fit_degree: Option<usize>,
    /// Analysis window, shaft revolutions (at the speed a window serves).
    pub window_revolutions: f64,
    /// Frame hop of the ridge, s.
    pub hop_s: f64,
    /// Rows per second of the returned track.
    pub output_rate_hz: f64,
    /// Whether to refine the ridge.
    pub refinement: Refinement,
    /// The fault family the record is known to carry (a seeded-fault test,
    /// a diagnosed bearing), or `None` to let the comb choose.
    ///
    /// The fault families are scale copies of one another: a BPFI comb at
    /// speed s is a 2×BSF comb at s·BPFI/(2·BSF). Only other lines at the
    /// same speed (shaft harmonics, shaft or cage sidebands) tell them
    /// apart; a record with a single unmodulated comb (the paper's literal
    /// inner-race and roller rules) determines the speed only up to that
    /// factor, and without this option the track is then flagged (see
    /// [`TrackDiagnostics::scale_margin`]).
    pub known_fault: Option<Family>,
}

impl Default for TrackerOptions {
    fn default() -> Self {
        Self {
            min_rpm: 60.0,
            max_rpm: 6000.0,
            // Eq. 25's sine stage reaches 400π ≈ 1257 rpm/s; a lab motor
            // spins up by ~1000 rpm/s, a train wheelset (0.46 m radius at
            // 1 m/s²) by ~20 rpm/s. The bound only limits how far the ridge
            // may move per frame; the order-domain passes, which see the
            // lines stationary, decide where it lies.
            max_accel_rpm_per_s: 2000.0,
            fit_degree: None,
            // 6 revolutions resolve 1/6 order: the cage sidebands (±0.4
            // order) of a roller line and the shaft sidebands (±1) of an
            // inner-race line stay apart.
            window_revolutions: 6.0,
            // 10 frames/s: the ridge samples a 1000 rpm/s run-up every 100 rpm;
            // the refinement follows faster changes. (0.05 s cost 1.3 s per
            // 60 s record at 51.2 kHz for no measurable gain in accuracy.)
            hop_s: 0.1,
            // ≥ 100 rows/s is the contract of `axlebox speed`.
            output_rate_hz: 200.0,
            refinement: Refinement::PhaseDemodulation,
            known_fault: None,
        }
    }
}

/// Why a row of the track is not a confident estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RowFlag {
    /// The comb's evidence stands well above noise.
    Confident,
    /// The evidence is weak: the value is the ridge's best guess only.
    LowConfidence,
    /// The evidence points below `min_rpm` (or the shaft is near standstill).
    BelowRange,
    /// The evidence points above `max_rpm`.
    AboveRange,
    /// No estimate: the shaft turns too slowly (or not at all) for the
    /// record to hold the revolutions a window needs, or no line stands
    /// above the noise there; the row's speed is NaN.
    NoEstimate,
}

/// A discontinuity of the shaft speed (a speed step, a wheel slip) found by
/// the ridge and located between two rows.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Jump {
    /// When the speed jumps, s.
    pub time_s: f64,
    /// Speed just before, rpm.
    pub before_rpm: f64,
    /// Speed just after, rpm.
    pub after_rpm: f64,
}

/// What the tracker found, besides the speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrackDiagnostics {
    /// Resonance band whose envelope was analysed.
    pub envelope_band: Band,
    /// The fault family with the most evidence along the ridge.
    pub dominant_family: Family,
    /// Orders whose phase refined the ridge (empty without refinement).
    pub refinement_orders: Vec<f64>,
    /// Measured over kinematic order of the dominant fault family's lines
    /// (roller slip, typically 0.98–1.0 on real bearings); 1 when the shaft
    /// lines were too weak to measure it or without refinement.
    pub fault_order_ratio: f64,
    /// The fault family whose comb, at another speed, best rivals the
    /// ridge's (the families are scale copies), with the ridge's margin
    /// over it; `None` when no copy lies in range or the fault is known.
    pub scale_rival: Option<ScaleRival>,
    /// Mean evidence of the shaft harmonics at the confident ridge (raw,
    /// plus the envelope's as corroboration, as in the comb): the lines
    /// that tie the fault comb to one speed. Zero-mean on noise.
    pub shaft_evidence: f64,
    /// Robust z-score of the comb likelihood at the ridge, per frame (frame
    /// i at i · hop_s): the evidence behind each confidence value.
    #[serde(skip)]
    pub ridge_z: Vec<f64>,
}

/// An estimated speed curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SpeedTrack {
    /// Row times, s from the start of the record.
    pub time_s: Vec<f64>,
    /// Shaft speed, rpm.
    pub speed_rpm: Vec<f64>,
    /// Confidence in [0, 1]; below [`CONFIDENT`] the row is flagged.
    pub confidence: Vec<f64>,
    /// Per-row flag.
    pub flags: Vec<RowFlag>,
    /// Speed jumps, in time order.
    pub jumps: Vec<Jump>,
    /// Polynomial fit to the confident rows, when asked for.
    pub fit: Option<PolyFit>,
    /// Human-readable warnings (noise only, speed out of range, …).
    pub warnings: Vec<String>,
    /// How the estimate was made.
    pub diagnostics: TrackDiagnostics,
}

/// Confidence at and above which a row is [`RowFlag::Confident`].
pub const CONFIDENT: f64 = 0.5;

impl SpeedTrack {
    /// The track as a speed profile (monotone cubic through the rows) for
    /// angular resampling by the analysis. Rows without an estimate are
    /// bridged linearly between the estimates either side; before the
    /// first estimate and after the last the shaft is taken at rest (those
    /// rows have no estimate because the shaft turns too slowly, or not at
    /// all, for the record to show it).
    pub fn to_profile(&self) -> SpeedProfile {
        let known: Vec<usize> = (0..self.speed_rpm.len())
            .filter(|&i| self.speed_rpm[i].is_finite())
            .collect();
        let speeds: Vec<f64> = (0..self.speed_rpm.len())
            .map(|i| {
                let v = self.speed_rpm[i];
                if v.is_finite() {
                    return v.max(0.0);
                }
                let k = known.partition_point(|&j| j < i);
                match (k.checked_sub(1).map(|k| known[k]), known.get(k)) {
                    (Some(a), Some(&b)) => {
                        let w =
                            (self.time_s[i] - self.time_s[a]) / (self.time_s[b] - self.time_s[a]);
                        ((1.0 - w) * self.speed_rpm[a] + w * self.speed_rpm[b]).max(0.0)
                    }
                    _ => 0.0,
                }
            })
            .collect();
        SpeedProfile::Tabulated(
            Tabulated::new(self.time_s.clone(), speeds)
                .expect("track rows have increasing times and finite speeds"),
        )
    }

    /// Fraction of rows flagged confident.
    pub fn confident_fraction(&self) -> f64 {
        let n = self.flags.len().max(1) as f64;
        self.flags
            .iter()
            .filter(|f| **f == RowFlag::Confident)
            .count() as f64
            / n
    }

    /// The track itself when at least one row is confident, or
    /// [`TrackerError::NotConfident`]: a curve with no confident row follows
    /// noise, and nothing downstream (an order spectrum, a verdict) may be
    /// built on it. A partly confident track passes; its
    /// [`Self::warnings`] say how much of it is flagged.
    pub fn require_confident(&self) -> Result<&Self, TrackerError> {
        if self.flags.contains(&RowFlag::Confident) {
            Ok(self)
        } else {
            Err(TrackerError::NotConfident {
                rows: self.flags.len(),
            })
        }
    }

    /// Contiguous stretches of non-confident rows: (start s, end s, flag).
    pub fn flagged_intervals(&self) -> Vec<(f64, f64, RowFlag)> {
        let mut out: Vec<(f64, f64, RowFlag)> = Vec::new();
        for (i, &f) in self.flags.iter().enumerate() {
            if f == RowFlag::Confident {
                continue;
            }
            let t = self.time_s[i];
            match out.last_mut() {
                Some(last) if last.2 == f && i > 0 && self.flags[i - 1] == f => last.1 = t,
                _ => out.push((t, t, f)),
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A track of `flags`, every other field a placeholder.
    pub(super) fn track_with(flags: Vec<RowFlag>) -> SpeedTrack {
        let n = flags.len();
        SpeedTrack {
            // Rows 5 ms apart, the tracker's default 200 rows/s.
            time_s: (0..n).map(|i| i as f64 * 0.005).collect(),
            speed_rpm: vec![1500.0; n],
            confidence: vec![0.0; n],
            flags,
            jumps: Vec::new(),
            fit: None,
            warnings: Vec::new(),
            diagnostics: TrackDiagnostics {
                envelope_band: Band {
                    lo_hz: 1000.0,
                    hi_hz: 2000.0,
                    kurtosis: 0.0,
                },
                dominant_family: Family::Outer,
                refinement_orders: Vec::new(),
                fault_order_ratio: 1.0,
                scale_rival: None,
                shaft_evidence: 0.0,
                ridge_z: Vec::new(),
            },
        }
    }

    #[test]
    fn a_profile_bridges_rows_without_estimate_and_rests_beyond_the_ends() {
        let mut t = track_with(vec![RowFlag::Confident; 6]);
        t.speed_rpm = vec![f64::NAN, 1000.0, f64::NAN, f64::NAN, 1600.0, f64::NAN];
        let p = t.to_profile();
        // Rows 5 ms apart: row 2 lies a third of the way from row 1 to 4.
        assert_eq!(p.speed_rpm(0.0), 0.0);
        assert!((p.speed_rpm(0.010) - 1200.0).abs() < 1e-9);
        assert!((p.speed_rpm(0.015) - 1400.0).abs() < 1e-9);
        assert_eq!(p.speed_rpm(0.025), 0.0);
    }

    #[test]
    fn a_track_without_a_confident_row_is_refused_and_one_with_any_passes() {
        let none = track_with(vec![
            RowFlag::LowConfidence,
            RowFlag::BelowRange,
            RowFlag::AboveRange,
        ]);
        assert!(matches!(
            none.require_confident(),
            Err(TrackerError::NotConfident { rows: 3 })
        ));
        let one = track_with(vec![RowFlag::LowConfidence, RowFlag::Confident]);
        assert!(one.require_confident().is_ok());
    }
}
