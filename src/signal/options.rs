//! What an order analysis is asked to do.

use super::order_spectrum::OrderMethod;
use super::AnalysisError;

/// Default fraction of top speed below which the record is left out of the
/// angle-domain analysis. Under constant acceleration from standstill the
/// angle grows as speed², so the stretch below 20 % of top speed holds only
/// 4 % of the revolutions, yet there impacts are weakest (their energy
/// follows speed) and the angular resampling must stretch the fewest
/// samples over the longest time. It also sets the resampling density:
/// points per revolution scale with 1/fraction (see `pipeline`).
pub const DEFAULT_MIN_SPEED_FRACTION: f64 = 0.2;

/// Default normalisation window (Eqs. 17–19), revolutions: long enough to
/// hold ≥ 4 impacts of every fault family (the slowest, BSF ≈ 2, gives 4
/// in 2 rev), short enough to follow speed changes of a run-up.
pub const DEFAULT_NORMALISATION_REVS: f64 = 2.0;

/// Default highest order as a multiple of the largest fault order: the
/// third harmonic plus 10 % for the floor estimate around it.
pub const DEFAULT_MAX_ORDER_FACTOR: f64 = 3.3;

/// Band selection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BandSelection {
    /// The fast kurtogram's most impulsive band.
    Auto,
    /// A band given by the user, Hz.
    Fixed { lo_hz: f64, hi_hz: f64 },
}

/// Whether to keep the order–frequency map of the angle–time method
/// (tens of MB for a minute of data).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapOutput {
    /// Only the integrated spectrum.
    Discard,
    /// Keep ATS(Ω, f) as well.
    Keep,
}

/// Options of [`super::order_analysis`].
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrumOptions {
    /// How to choose the demodulation band.
    pub band: BandSelection,
    /// Order-spectrum method.
    pub method: OrderMethod,
    /// Stretches slower than this fraction of top speed are excluded.
    pub min_speed_fraction: f64,
    /// Highest order analysed; `None` derives it from the fault orders
    /// ([`DEFAULT_MAX_ORDER_FACTOR`]).
    pub max_order: Option<f64>,
    /// Window of the local normalisation, revolutions.
    pub normalisation_revs: f64,
    /// Keep the order–frequency map (angle–time method only).
    pub map: MapOutput,
}

impl Default for SpectrumOptions {
    fn default() -> Self {
        Self {
            band: BandSelection::Auto,
            method: OrderMethod::ComputedOrderTracking,
            min_speed_fraction: DEFAULT_MIN_SPEED_FRACTION,
            max_order: None,
            normalisation_revs: DEFAULT_NORMALISATION_REVS,
            map: MapOutput::Discard,
        }
    }
}

impl SpectrumOptions {
    /// Checks every field's rule.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        let bad = |field, rule: &str| {
            Err(AnalysisError::Option {
                field,
                rule: rule.into(),
            })
        };
        if !(self.min_speed_fraction > 0.0 && self.min_speed_fraction < 1.0) {
            return bad("min_speed_fraction", "must lie strictly between 0 and 1");
        }
        if let Some(m) = self.max_order {
            if !(m.is_finite() && m > 0.0) {
                return bad("max_order", "must be a positive number");
            }
        }
        if !(self.normalisation_revs.is_finite() && self.normalisation_revs > 0.0) {
            return bad("normalisation_revs", "must be a positive number");
        }
        Ok(())
    }
}
