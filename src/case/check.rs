//! What a case verifies.

use super::SpeedSource;
use crate::bearing::Family;
use crate::model::Variant;

/// Gated checks fail the run; claims are reported only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CheckKind {
    /// A bound that must hold.
    Gated,
    /// A statement of the paper, reported as reproduced or not.
    Claim,
}

/// A level that "grows", "beats the control" or "stays above".
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Metric {
    /// The paper's ACSF: amplitude of the normalised order spectrum at the
    /// family's 1× order (k× where a check names k).
    Acsf,
    /// Significance of the 1× line (k× where a check names k) over the
    /// local noise floor, dB.
    SnrDb,
    /// Peak absolute acceleration of the analysed channel, m/s².
    PeakAccel,
    /// RMS acceleration of the analysed channel, m/s².
    RmsAccel,
}

impl Metric {
    /// The name used in case files, JSON and reports.
    pub const fn name(self) -> &'static str {
        match self {
            Metric::Acsf => "acsf",
            Metric::SnrDb => "snr-db",
            Metric::PeakAccel => "peak-accel",
            Metric::RmsAccel => "rms-accel",
        }
    }
}

/// One harmonic of a family, searched on its own around k × theory: the
/// fields of an `order` check (the line is there, within `bound`) and of an
/// `absent` check (no significant line of the family is there).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineCheck {
    /// Gated or claim.
    pub kind: CheckKind,
    /// Model variant whose runs are checked.
    pub variant: Variant,
    /// Fault family.
    pub family: Family,
    /// Harmonic, 1..=3.
    pub k: u32,
    /// Relative error bound, e.g. 0.001 for 0.1 %.
    pub bound: f64,
    /// Half-width of the search window relative to k × theory (default
    /// `[analysis] search_window`); at least 3 × `bound`, so that a value
    /// outside the bound can be found. The spectrum's resolution (3 bins)
    /// only widens it.
    pub window: Option<f64>,
    /// Speed source whose analysis is read (default: the case's first).
    pub speed: Option<SpeedSource>,
    /// Why this family and harmonic (shown in the report).
    pub note: Option<String>,
}

/// One check of a case.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "check", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Check {
    /// The k-th harmonic of a family is found on its own around k × theory,
    /// significant over its local floor, not explained by a shaft line or
    /// another family, and within `bound` (relative) of k × theory, in every
    /// run of `variant` (every size). A harmonic above the family's main
    /// lines also needs a main line that passes.
    Order(LineCheck),
    /// The family is not present at harmonic k in any run of `variant`: no
    /// significant line in the window that nothing else explains (above the
    /// main lines: or no main line of the family either).
    Absent(LineCheck),
    /// Every run of `variant` beats the same analysis of the healthy control
    /// case by at least `margin` in `metric` (dB for levels: 20·log10 ratio).
    BeatsControl {
        kind: CheckKind,
        variant: Variant,
        family: Family,
        control: String,
        metric: Metric,
        /// Harmonic whose line `acsf` and `snr-db` read (default 1): a
        /// roller defect striking both races shows at 2×BSF and has no
        /// line at BSF, so its significance is read at k = 2.
        #[serde(default = "first_harmonic")]
        k: u32,
        /// Minimum margin, dB.
        margin_db: f64,
    },
    /// At every fault size, `metric` of this case stays above the same metric
    /// of the `other` case (another sweep).
    AboveOther {
        kind: CheckKind,
        variant: Variant,
        other: String,
        metric: Metric,
    },
    /// `metric` grows with fault size (Spearman rank correlation ≥
    /// `min_rank_correlation`, and the largest size above the smallest).
    GrowsWithSize {
        kind: CheckKind,
        variant: Variant,
        metric: Metric,
        min_rank_correlation: f64,
    },
    /// The analysis's verdict on every run of `variant` is `expected`, with
    /// the level gate of `[analysis]` (a healthy control or a fixed limit).
    Diagnosis {
        kind: CheckKind,
        variant: Variant,
        /// The family the verdict names, or `"none"`.
        #[serde(with = "crate::bearing::or_none")]
        expected: Option<Family>,
        /// Speed source whose analysis is read (default: the case's first).
        speed: Option<SpeedSource>,
    },
    /// The speed estimated from the vibration is within `bound` of the
    /// simulated speed: relative RMS over the rows above 20 % of top speed,
    /// first and last 5 % and 25 ms either side of a speed jump excluded
    /// (`axlebox::tracker::score`).
    SpeedEstimate {
        kind: CheckKind,
        variant: Variant,
        bound: f64,
    },
    /// The polynomial fitted to the estimated speed reproduces the input
    /// curve within `bound` (relative RMS, same span as `speed-estimate`).
    SpeedFit {
        kind: CheckKind,
        variant: Variant,
        bound: f64,
    },
}

fn first_harmonic() -> u32 {
    1
}

impl Check {
    /// The two fields every check has: gated or claim, and the model
    /// variant whose runs it reads.
    fn kind_and_variant(&self) -> (CheckKind, Variant) {
        match self {
            Check::Order(line) | Check::Absent(line) => (line.kind, line.variant),
            Check::BeatsControl { kind, variant, .. }
            | Check::AboveOther { kind, variant, .. }
            | Check::GrowsWithSize { kind, variant, .. }
            | Check::Diagnosis { kind, variant, .. }
            | Check::SpeedEstimate { kind, variant, .. }
            | Check::SpeedFit { kind, variant, .. } => (*kind, *variant),
        }
    }

    /// Gated or claim.
    pub fn kind(&self) -> CheckKind {
        self.kind_and_variant().0
    }

    /// The model variant whose runs the check reads.
    pub fn variant(&self) -> Variant {
        self.kind_and_variant().1
    }

    /// The speed source the check names, if it names one.
    pub fn speed(&self) -> Option<SpeedSource> {
        match self {
            Check::Order(line) | Check::Absent(line) => line.speed,
            Check::Diagnosis { speed, .. } => *speed,
            _ => None,
        }
    }

    /// Other cases whose results this check needs.
    pub fn depends_on(&self) -> Option<&str> {
        match self {
            Check::BeatsControl { control, .. } => Some(control),
            Check::AboveOther { other, .. } => Some(other),
            _ => None,
        }
    }
}
