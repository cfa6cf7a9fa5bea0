//! What a case verifies.

use crate::model::{FaultKind, Variant};

/// Gated checks fail the run; claims are reported only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CheckKind {
    /// A bound that must hold.
    Gated,
    /// A statement of the paper, reported as reproduced or not.
    Claim,
}

/// A fault family's characteristic order (Eqs. 22–24).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// BPFO, Eq. 22.
    Outer,
    /// BPFI, Eq. 23.
    Inner,
    /// BSF, Eq. 24 (sign corrected); a defect striking both races shows at
    /// its k = 2.
    Roller,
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

/// One check of a case.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "check", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Check {
    /// The k-th harmonic of a family's order is found within `bound`
    /// (relative) of k × theory, in every run of `variant` (every size).
    Order {
        kind: CheckKind,
        variant: Variant,
        family: Family,
        k: u32,
        /// Relative error bound, e.g. 0.001 for 0.1 %.
        bound: f64,
        /// Why this family and harmonic (shown in the report).
        #[serde(default)]
        note: Option<String>,
    },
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
    /// The analysis's verdict on every run of `variant` is `expected`.
    Diagnosis {
        kind: CheckKind,
        variant: Variant,
        expected: FaultKind,
    },
    /// The speed estimated from the vibration is within `bound` (relative RMS
    /// over the part above 20 % of max speed, first and last 5 % excluded) of
    /// the simulated speed.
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
    /// Gated or claim.
    pub fn kind(&self) -> CheckKind {
        match self {
            Check::Order { kind, .. }
            | Check::BeatsControl { kind, .. }
            | Check::AboveOther { kind, .. }
            | Check::GrowsWithSize { kind, .. }
            | Check::Diagnosis { kind, .. }
            | Check::SpeedEstimate { kind, .. }
            | Check::SpeedFit { kind, .. } => *kind,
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
