//! The optional `[analysis]` table of a sweep: what runs on each record
//! once it is written (`outcome` runs it and holds what it found).

use crate::analysis::AnalysisOptions;
use crate::case::AnalysedChannel;
use crate::signal::{BandSelection, OrderMethod};
use crate::tracker::{Family, TrackerOptions};

use super::axes::AxisError;

/// Which speed the order analysis runs under.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OrdersRun {
    /// The simulated speed, as the paper analyses its records.
    TrueSpeed,
    /// The tacholess tracker's estimate (needs `tracker = "on"`).
    EstimatedSpeed,
    /// No order analysis.
    Off,
}

impl OrdersRun {
    /// The name used in sweep files and reports.
    pub const fn name(self) -> &'static str {
        match self {
            OrdersRun::TrueSpeed => "true-speed",
            OrdersRun::EstimatedSpeed => "estimated-speed",
            OrdersRun::Off => "off",
        }
    }
}

/// Whether a stage runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Switch {
    On,
    Off,
}

/// What the tracker is told about the record's fault.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KnownFault {
    /// The record's own fault family, as on a seeded-fault rig (the fault
    /// combs are scale copies of each other, so a record of one comb does
    /// not fix the speed by itself).
    Label,
    /// Nothing: the comb chooses.
    Unknown,
}

/// The `[analysis]` table of a sweep file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepAnalysis {
    /// The order analysis and its verdict (default `true-speed`).
    #[serde(default = "default_orders")]
    pub orders: OrdersRun,
    /// The tacholess tracker, scored against the true speed (default: on
    /// when `orders = "estimated-speed"`, which needs it, else off).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tracker: Option<Switch>,
    /// What the tracker is told (default `label`).
    #[serde(default = "default_known_fault")]
    pub known_fault: KnownFault,
    /// The channel analysed (default `right-outer-y`).
    #[serde(default)]
    pub channel: AnalysedChannel,
    /// Order-spectrum method (default `computed-order-tracking`).
    #[serde(default)]
    pub method: OrderMethod,
    /// Fixed demodulation band, Hz (default: the fast kurtogram's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub band_hz: Option<[f64; 2]>,
    /// Band RMS below which no fault verdict is given, m/s².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub healthy_band_rms_m_s2: Option<f64>,
    /// Tracker search range and acceleration limit (default: the tracker's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_rpm: Option<f64>,
    /// See `min_rpm`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_rpm: Option<f64>,
    /// See `min_rpm`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_accel_rpm_per_s: Option<f64>,
}

fn default_orders() -> OrdersRun {
    OrdersRun::TrueSpeed
}
fn default_known_fault() -> KnownFault {
    KnownFault::Label
}

impl SweepAnalysis {
    /// Whether the tracker runs.
    pub fn tracks(&self) -> bool {
        match self.tracker {
            Some(s) => s == Switch::On,
            None => self.orders == OrdersRun::EstimatedSpeed,
        }
    }

    /// Checks the rules the fields must keep together.
    pub fn validate(&self) -> Result<(), AxisError> {
        let bad = |key: &str, rule: &str| Err((format!("analysis.{key}"), rule.to_string()));
        if self.orders == OrdersRun::EstimatedSpeed && self.tracker == Some(Switch::Off) {
            return bad(
                "tracker",
                "is off, but orders = \"estimated-speed\" analyses under the tracker's estimate",
            );
        }
        if self.orders == OrdersRun::Off && !self.tracks() {
            return bad(
                "orders",
                "is off and the tracker too: the analysis runs nothing (leave [analysis] out)",
            );
        }
        self.order_options()
            .validate()
            .map_err(|e| ("analysis".to_string(), e.to_string()))?;
        let positive = |v: Option<f64>| v.is_none_or(|v| v.is_finite() && v > 0.0);
        for (key, v) in [
            ("min_rpm", self.min_rpm),
            ("max_rpm", self.max_rpm),
            ("max_accel_rpm_per_s", self.max_accel_rpm_per_s),
        ] {
            if !positive(v) {
                return bad(key, "must be a positive number");
            }
        }
        let opts = self.tracker_options(None);
        if opts.min_rpm >= opts.max_rpm {
            return bad("max_rpm", "must exceed min_rpm");
        }
        Ok(())
    }

    pub(super) fn order_options(&self) -> AnalysisOptions {
        let mut opts = AnalysisOptions::default();
        opts.signal.method = self.method;
        opts.diagnosis.min_band_rms = self.healthy_band_rms_m_s2;
        if let Some([lo_hz, hi_hz]) = self.band_hz {
            opts.signal.band = BandSelection::Fixed { lo_hz, hi_hz };
        }
        opts
    }

    pub(super) fn tracker_options(&self, known_fault: Option<Family>) -> TrackerOptions {
        let d = TrackerOptions::default();
        TrackerOptions {
            min_rpm: self.min_rpm.unwrap_or(d.min_rpm),
            max_rpm: self.max_rpm.unwrap_or(d.max_rpm),
            max_accel_rpm_per_s: self.max_accel_rpm_per_s.unwrap_or(d.max_accel_rpm_per_s),
            known_fault,
            ..d
        }
    }
}

#[cfg(test)]
mod names {
    use super::OrdersRun;

    #[test]
    fn names_are_the_serde_names() {
        for v in [
            OrdersRun::TrueSpeed,
            OrdersRun::EstimatedSpeed,
            OrdersRun::Off,
        ] {
            assert_eq!(serde_json::to_value(v).unwrap(), v.name());
        }
    }
}
