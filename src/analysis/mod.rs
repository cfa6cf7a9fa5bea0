//! The whole analysis of one record: its order spectrum and band evidence
//! ([`crate::signal`]), then each fault family's harmonics and the verdict
//! ([`crate::diagnosis`]). Neither of those two knows the other's results;
//! this is where they meet.

mod chart;

pub use chart::spectrum_png;

use crate::bearing::{CharacteristicOrders, Family};
use crate::diagnosis::{diagnose, find_harmonics, Diagnosis, DiagnosisOptions, FaultFinding};
use crate::signal::{order_analysis, AnalysisError, OrderAnalysis, SpectrumOptions};
use crate::speed::SpeedProfile;

/// Options of [`analyze`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AnalysisOptions {
    /// The order spectrum: band, method, kept speeds, orders.
    pub signal: SpectrumOptions,
    /// Peak search and verdict.
    pub diagnosis: DiagnosisOptions,
}

impl AnalysisOptions {
    /// Checks every field's rule.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        self.signal.validate()?;
        self.diagnosis.validate()
    }
}

/// Everything the analysis of a record found. In JSON the order analysis's
/// fields stand beside `faults` and `diagnosis`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Analysis {
    /// The order spectrum and the band's evidence.
    #[serde(flatten)]
    pub signal: OrderAnalysis,
    /// One entry per fault family, in [`Family::ALL`] order.
    pub faults: Vec<FaultFinding>,
    /// The verdict.
    pub diagnosis: Diagnosis,
}

/// Analyses one record: `samples` at `fs_hz` under shaft speed `speed`,
/// for a bearing with fault orders `orders`.
///
/// # Errors
/// Too short a record, non-finite samples, a shaft that barely turns, or a
/// band/option that breaks its rule.
pub fn analyze(
    samples: &[f64],
    fs_hz: f64,
    speed: &SpeedProfile,
    orders: &CharacteristicOrders,
    opts: &AnalysisOptions,
) -> Result<Analysis, AnalysisError> {
    opts.validate()?;
    let signal = order_analysis(samples, fs_hz, speed, orders, &opts.signal)?;
    let mut faults: Vec<FaultFinding> = Family::ALL
        .into_iter()
        .map(|f| find_harmonics(&signal.spectrum, f, f.order(orders), &opts.diagnosis))
        .collect();
    let diagnosis = diagnose(
        &mut faults,
        signal.evidence,
        signal.spectrum.resolution_orders,
        &opts.diagnosis,
    );
    Ok(Analysis {
        signal,
        faults,
        diagnosis,
    })
}
