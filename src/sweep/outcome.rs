//! What the analysis of a record found, and running it.
//!
//! The analysis reads the record back from its WAV (float32, as a user
//! would), so it judges the record that ships. A refusal of the analysis
//! (no confident speed row, a band too quiet) is a result, kept in the
//! record with its reason; only a record that cannot be read fails the
//! task.

use std::path::Path;

use crate::analysis::analyze;
use crate::bearing::Family;
use crate::io::{read_recording, ChannelSelector, ReadOptions};
use crate::simulation::{channel_index, Simulation};
use crate::speed::SpeedProfile;
use crate::tracker::score::series_rel_rms;
use crate::tracker::{track, SpeedTrack};

use super::analysis::{KnownFault, OrdersRun, SweepAnalysis};

/// What the analysis of one record found.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisOutcome {
    /// The order analysis, when it ran.
    pub orders: Option<OrdersOutcome>,
    /// The tracker, when it ran.
    pub tracker: Option<TrackerOutcome>,
}

/// The order analysis of a record.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrdersOutcome {
    /// The speed analysed under.
    pub speed: SpeedUsed,
    /// The verdict: a family or `"none"`; `None` (JSON `null`) when the
    /// analysis refused (see `reason`).
    #[serde(with = "crate::bearing::or_none::or_null")]
    pub verdict: Option<Option<Family>>,
    /// The verdict is the record's label.
    pub correct: bool,
    /// The verdict's confidence, 0..1.
    pub confidence: Option<f64>,
    /// Why: the verdict's reason, or the refusal.
    pub reason: String,
    /// Demodulation band, Hz.
    pub band_hz: Option<[f64; 2]>,
    /// RMS of the band-passed signal, m/s².
    pub band_rms_m_s2: Option<f64>,
    /// The first harmonics of every fault family.
    pub families: Vec<FamilyLines>,
}

/// The speed an order analysis ran under.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpeedUsed {
    /// The simulated speed.
    True,
    /// The tracker's estimate.
    Estimated,
}

impl SpeedUsed {
    /// The name, as in JSON and the manifest.
    pub fn name(self) -> &'static str {
        match self {
            SpeedUsed::True => "true",
            SpeedUsed::Estimated => "estimated",
        }
    }
}

/// The harmonics found for one fault family.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FamilyLines {
    /// The family.
    pub family: Family,
    /// Its theoretical fundamental order.
    pub theory_order: f64,
    /// Orders found for k = 1, 2, 3 (`None` where no finite peak was).
    pub found_orders: Vec<Option<f64>>,
    /// Those lines over the local floor, dB (`None` where not finite).
    pub snr_db: Vec<Option<f64>>,
    /// Joint evidence of the family (−log10 false-alarm probability).
    pub evidence: f64,
}

/// The tracker on a record, scored against the true speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackerOutcome {
    /// Fraction of rows the tracker vouches for.
    pub confident_fraction: f64,
    /// Relative RMS difference from the true speed over the scored span
    /// (speed above 20 % of its top, 5 % cut at each end), as `replicate`
    /// scores it; `None` when no row is confident or the tracker refused.
    pub speed_rel_rms: Option<f64>,
    /// The tracker's refusal, when it refused.
    pub error: Option<String>,
    /// Its warnings.
    pub warnings: Vec<String>,
}

/// Analyses the record at `wav`, simulated by `sim`, as `spec` asks. The
/// error is a one-line message (the record could not be read).
pub fn analyse_record(
    wav: &Path,
    sim: &Simulation,
    spec: &SweepAnalysis,
) -> Result<AnalysisOutcome, String> {
    let channel = channel_index(spec.channel.column()).expect("a simulated channel");
    let rec = read_recording(
        wav,
        &ReadOptions {
            channel: Some(ChannelSelector::Index(channel)),
            var: None,
            fs_hz: None,
        },
    )
    .map_err(|e| e.to_string())?;
    let run = sim.spec();
    let orders = sim.orders();
    let truth = sim.speed();
    let mut estimate: Option<SpeedTrack> = None;
    let tracker = spec.tracks().then(|| {
        let known = match spec.known_fault {
            KnownFault::Label => run.fault_line().map(Into::into),
            KnownFault::Unknown => None,
        };
        match track(
            &rec.samples,
            rec.fs_hz,
            &orders,
            &spec.tracker_options(known),
        ) {
            Ok(est) => {
                let outcome = score_track(&est, truth, rec.samples.len() as f64 / rec.fs_hz);
                estimate = Some(est);
                outcome
            }
            Err(e) => TrackerOutcome {
                confident_fraction: 0.0,
                speed_rel_rms: None,
                error: Some(e.to_string()),
                warnings: Vec::new(),
            },
        }
    });
    let input = Input {
        samples: &rec.samples,
        fs_hz: rec.fs_hz,
        sim,
        spec,
        label: run.fault,
    };
    let orders_outcome = match spec.orders {
        OrdersRun::Off => None,
        OrdersRun::TrueSpeed => Some(input.orders(truth, SpeedUsed::True)),
        OrdersRun::EstimatedSpeed => Some(match estimate.as_ref().map(|e| e.require_confident()) {
            Some(Ok(est)) => input.orders(&est.to_profile(), SpeedUsed::Estimated),
            Some(Err(e)) => refused(SpeedUsed::Estimated, e.to_string()),
            None => refused(
                SpeedUsed::Estimated,
                tracker
                    .as_ref()
                    .and_then(|t| t.error.clone())
                    .unwrap_or_else(|| "the tracker did not run".into()),
            ),
        }),
    };
    Ok(AnalysisOutcome {
        orders: orders_outcome,
        tracker,
    })
}

/// `v` when finite: JSON has no NaN or infinity.
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

fn score_track(est: &SpeedTrack, truth: &SpeedProfile, duration_s: f64) -> TrackerOutcome {
    let confident = est.require_confident().is_ok();
    let speed_rel_rms =
        confident.then(|| series_rel_rms(&est.time_s, &est.speed_rpm, truth, duration_s));
    TrackerOutcome {
        confident_fraction: est.confident_fraction(),
        speed_rel_rms: speed_rel_rms.filter(|v| v.is_finite()),
        error: None,
        warnings: est.warnings.clone(),
    }
}

/// What the order analysis of a record works on.
struct Input<'a> {
    samples: &'a [f64],
    fs_hz: f64,
    sim: &'a Simulation,
    spec: &'a SweepAnalysis,
    label: Option<Family>,
}

impl Input<'_> {
    /// The order analysis under `profile`; a refusal is an outcome too.
    fn orders(&self, profile: &SpeedProfile, speed: SpeedUsed) -> OrdersOutcome {
        let opts = self.spec.order_options();
        match analyze(self.samples, self.fs_hz, profile, &self.sim.orders(), &opts) {
            Ok(a) => OrdersOutcome {
                speed,
                verdict: Some(a.diagnosis.kind),
                correct: a.diagnosis.kind == self.label,
                confidence: finite(a.diagnosis.confidence),
                reason: a.diagnosis.reason.clone(),
                band_hz: Some([a.signal.band_hz.0, a.signal.band_hz.1]),
                band_rms_m_s2: finite(a.signal.evidence.band_rms),
                families: a
                    .faults
                    .iter()
                    .map(|f| FamilyLines {
                        family: f.kind,
                        theory_order: f.theory_order,
                        found_orders: f.harmonics.iter().map(|h| finite(h.found_order)).collect(),
                        snr_db: f.harmonics.iter().map(|h| finite(h.snr_db)).collect(),
                        evidence: f.evidence,
                    })
                    .collect(),
            },
            Err(e) => refused(speed, e.to_string()),
        }
    }
}

fn refused(speed: SpeedUsed, reason: String) -> OrdersOutcome {
    OrdersOutcome {
        speed,
        verdict: None,
        correct: false,
        confidence: None,
        reason,
        band_hz: None,
        band_rms_m_s2: None,
        families: Vec::new(),
    }
}
