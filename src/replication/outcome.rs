//! What a replication produced: per run, per check, per case.

use super::level::LevelSpectrum;
use crate::analysis::Analysis;
use crate::case::{CheckKind, SpeedSource};
use crate::model::Variant;
use crate::tracker::Jump;

/// The speed used by an analysis that estimated it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SpeedComparison {
    /// Times of the estimate, s.
    pub time_s: Vec<f64>,
    /// Estimated speed, rpm.
    pub estimated_rpm: Vec<f64>,
    /// True (simulated) speed at the same times, rpm.
    pub true_rpm: Vec<f64>,
    /// The fitted polynomial at the same times, rpm (empty without a fit).
    pub fitted_rpm: Vec<f64>,
    /// Fit coefficients, highest power first, rpm (empty without a fit).
    pub fit_coefficients_rpm: Vec<f64>,
    /// The fit in the paper's form `f(t) = a4 t^4 + … + a0` (empty without).
    pub fit_formula: String,
    /// Relative RMS error of the estimate over the scored rows
    /// (`axlebox::tracker::score`): NaN when no row has an estimate.
    pub estimate_rel_rms: f64,
    /// Share of the scored rows the tracker is confident in.
    pub confident_share: f64,
    /// The speed jumps the tracker reports.
    pub jumps: Vec<Jump>,
    /// Per true jump of the simulated speed, the reported minus true time,
    /// s (`None` when the tracker missed it).
    pub jump_errors_s: Vec<Option<f64>>,
    /// Relative RMS error of the fit against the true speed (NaN without).
    pub fit_rel_rms: f64,
}

/// The verdict's level gate as applied to one analysis.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "from", rename_all = "kebab-case")]
pub enum LevelGate {
    /// A fixed limit from the case file.
    Fixed {
        /// Band RMS below which no fault is named, m/s².
        limit_band_rms_m_s2: f64,
    },
    /// The healthy control's level through this run's band-pass filter,
    /// plus a margin.
    Control {
        /// The control case.
        case: String,
        /// The control run's band RMS in this run's band, m/s².
        control_band_rms_m_s2: f64,
        /// Margin over it, dB.
        margin_db: f64,
        /// Band RMS below which no fault is named, m/s².
        limit_band_rms_m_s2: f64,
    },
    /// The case names a control that has no matching run: the verdict is
    /// the spectrum's alone and a verdict check fails.
    Missing {
        /// What is missing, in words.
        reason: String,
    },
}

impl LevelGate {
    /// The limit, when there is one.
    pub fn limit_band_rms_m_s2(&self) -> Option<f64> {
        match self {
            LevelGate::Fixed {
                limit_band_rms_m_s2,
            }
            | LevelGate::Control {
                limit_band_rms_m_s2,
                ..
            } => Some(*limit_band_rms_m_s2),
            LevelGate::Missing { .. } => None,
        }
    }

    /// The gate in words: "healthy control eq25-healthy 1.43e-8 m/s² in
    /// this band + 20.0 dB = 1.43e-7 m/s²".
    pub fn describe(&self) -> String {
        match self {
            LevelGate::Fixed {
                limit_band_rms_m_s2,
            } => format!("fixed healthy limit {limit_band_rms_m_s2:.3e} m/s²"),
            LevelGate::Control {
                case,
                control_band_rms_m_s2,
                margin_db,
                limit_band_rms_m_s2,
            } => format!(
                "healthy control {case} {control_band_rms_m_s2:.3e} m/s² in this band + \
                 {margin_db:.1} dB = {limit_band_rms_m_s2:.3e} m/s²"
            ),
            LevelGate::Missing { reason } => reason.clone(),
        }
    }
}

/// One analysis of a run's record, under one speed source.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SourcedAnalysis {
    /// Where the analysis took the shaft speed from.
    pub speed_source: SpeedSource,
    /// The order analysis (its verdict with the case's level gate).
    pub analysis: Analysis,
    /// The analysis after the paper's re-simulation loop, when run.
    pub refit_analysis: Option<Analysis>,
    /// Estimated vs true speed, when the speed was estimated.
    pub speed: Option<SpeedComparison>,
    /// The verdict's level gate, when the case has one.
    pub level_gate: Option<LevelGate>,
}

/// What a run is for, as far as its level spectrum goes: only a healthy
/// control's is read (by the cases it is the control of), and it costs
/// about 0.1 s per 7.5 s record at 512 kHz, so other runs skip it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunRole {
    /// Some case's healthy control: its level spectrum is kept.
    Control,
    /// Any other run: no level spectrum.
    Other,
}

/// A speed source a run could not be analysed under: the tracker found no
/// usable speed in the record, or the analysis refused the one it found.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Unanalysed {
    /// The speed source.
    pub speed_source: SpeedSource,
    /// Why, in words.
    pub reason: String,
    /// The estimated speed, when the tracker gave one.
    pub speed: Option<SpeedComparison>,
}

/// How a run is named in headings and charts: "paper, L0 = 1 mm".
pub fn run_label(variant: Variant, fault_size_mm: f64) -> String {
    format!("{}, L0 = {fault_size_mm} mm", variant.name())
}

/// One simulated and analysed run of a case.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RunOutcome {
    /// Model variant.
    pub variant: Variant,
    /// Fault width, mm.
    pub fault_size_mm: f64,
    /// Simulation + analysis wall time, s.
    pub wall_s: f64,
    /// Peak |acceleration| of the analysed channel, m/s².
    pub peak_accel_m_s2: f64,
    /// RMS acceleration of the analysed channel, m/s².
    pub rms_accel_m_s2: f64,
    /// One analysis per speed source, in the case's order (never empty:
    /// the first source's analysis is the run's).
    pub analyses: Vec<SourcedAnalysis>,
    /// Later speed sources the run could not be analysed under, and why.
    pub unanalysed: Vec<Unanalysed>,
    /// Power spectral density of the analysed channel over the analysed
    /// span, for a control: its level in another run's band (empty for
    /// other runs; not in the JSON).
    #[serde(skip)]
    pub level_spectrum: LevelSpectrum,
    /// Waveform, speed and spectrum charts (not in the JSON).
    #[serde(skip)]
    pub charts: Vec<super::charts::Chart>,
}

impl RunOutcome {
    /// A run of `variant` and `fault_size_mm` whose analysed channel `x`
    /// (at `fs_hz`) was analysed as `analyses`; a control's level spectrum
    /// covers the first source's analysed span. No wall time, no charts.
    pub fn new(
        variant: Variant,
        fault_size_mm: f64,
        (x, fs_hz): (&[f64], f64),
        analyses: Vec<SourcedAnalysis>,
        role: RunRole,
    ) -> Self {
        let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let rms = (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt();
        let level_spectrum = match (role, analyses.first()) {
            (RunRole::Control, Some(a)) => {
                let (t0_s, t1_s) = a.analysis.signal.analysed_span_s;
                let at = |t: f64| ((t * fs_hz).round().max(0.0) as usize).min(x.len());
                LevelSpectrum::of_span(x, at(t0_s)..at(t1_s).max(at(t0_s)), fs_hz)
            }
            _ => LevelSpectrum::default(),
        };
        Self {
            variant,
            fault_size_mm,
            wall_s: 0.0,
            peak_accel_m_s2: peak,
            rms_accel_m_s2: rms,
            analyses,
            unanalysed: Vec::new(),
            level_spectrum,
            charts: Vec::new(),
        }
    }

    /// The analysis under `source`, if the run has one.
    pub fn analysis(&self, source: SpeedSource) -> Option<&SourcedAnalysis> {
        self.analyses.iter().find(|a| a.speed_source == source)
    }

    /// The first source's analysis.
    pub fn first(&self) -> &SourcedAnalysis {
        &self.analyses[0]
    }

    /// The first estimated speed of the run, if a source estimated one.
    pub fn estimated_speed(&self) -> Option<&SpeedComparison> {
        self.analyses
            .iter()
            .find_map(|a| a.speed.as_ref())
            .or_else(|| self.unanalysed.iter().find_map(|u| u.speed.as_ref()))
    }

    /// Why the run has no analysis under `source`, when it has none.
    pub fn unanalysed_reason(&self, source: SpeedSource) -> Option<&str> {
        self.unanalysed
            .iter()
            .find(|u| u.speed_source == source)
            .map(|u| u.reason.as_str())
    }
}

/// The result of one check (one row of the report's table): its figures
/// and verdict, as `summary.json` lists them, and how to read them.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CheckOutcome {
    /// Name, figures and verdict (their keys stand at this level in the
    /// JSON, as in `summary.json`).
    #[serde(flatten)]
    pub summary: SummaryCheck,
    /// How to read the numbers.
    pub evidence: String,
}

/// A check's name, figures and verdict: a check in `summary.json`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SummaryCheck {
    /// What was checked, e.g. "outer 1x (paper, L0 = 1 mm)".
    pub name: String,
    /// Gated or claim.
    pub kind: CheckKind,
    /// Expected value (theory, control, bound's reference).
    pub expected: f64,
    /// Value found.
    pub found: f64,
    /// |found − expected| / expected where that is meaningful, else NaN
    /// (null in the JSON).
    pub rel_error: f64,
    /// The bound the check applies (relative error, margin in dB, rank
    /// correlation …).
    pub bound: f64,
    /// The paper's own printed value for this quantity, when it has one.
    pub paper_value: Option<f64>,
    /// Gated: the bound held. Claim: the claim was reproduced.
    pub passed: bool,
    /// Why it did not pass, in words ("absent", "not significant",
    /// "explained by a shaft line", "outside bound", …); `None` when it
    /// passed.
    pub failure: Option<String>,
    /// A line search's window half-width, orders (null for other checks).
    pub window_orders: Option<f64>,
    /// The SNR a line needs in that window to be significant, dB.
    pub threshold_snr_db: Option<f64>,
    /// The line's measured SNR over its local floor, dB.
    pub snr_db: Option<f64>,
}

/// A whole case.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CaseOutcome {
    /// Case id.
    pub id: String,
    /// Title.
    pub title: String,
    /// Paper section and figure.
    pub paper: String,
    /// Notes from the case file.
    pub notes: Option<String>,
    /// Every gated check passed.
    pub passed: bool,
    /// Summed wall time of the case's runs, s.
    pub wall_s: f64,
    /// Checks in file order (expanded per run).
    pub checks: Vec<CheckOutcome>,
    /// Runs in case order.
    pub runs: Vec<RunOutcome>,
}
