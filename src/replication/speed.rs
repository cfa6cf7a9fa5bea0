//! Tacholess speed for a case: estimate from the vibration, fit, score.

use super::outcome::SpeedComparison;
use super::ReplicationError;
use crate::bearing::{CharacteristicOrders, FaultLine};
use crate::speed::SpeedProfile;
use crate::tracker::{track, Family, TrackerOptions};

/// The scored span: rows where the true speed exceeds this fraction of its
/// maximum (where any speed is worth scoring)…
pub const SCORED_MIN_SPEED_FRACTION: f64 = 0.2;
/// …with this fraction of the record cut at each end, where any tracker's
/// frames are partial.
pub const SCORED_EDGE_FRACTION: f64 = 0.05;

/// An estimated speed and how it compares with the truth.
pub struct EstimatedSpeed {
    /// The estimate as a profile for the analysis.
    pub profile: SpeedProfile,
    /// Estimate, fit and truth side by side, with their scores.
    pub comparison: SpeedComparison,
}

/// Relative RMS difference of `a` from `truth` over the scored span.
pub fn scored_rel_rms(time_s: &[f64], a: &[f64], truth: &[f64], duration_s: f64) -> f64 {
    let top = truth.iter().copied().fold(0.0f64, f64::max);
    let (lo, hi) = (
        SCORED_EDGE_FRACTION * duration_s,
        (1.0 - SCORED_EDGE_FRACTION) * duration_s,
    );
    let (mut num, mut den) = (0.0, 0.0);
    for ((&t, &x), &y) in time_s.iter().zip(a).zip(truth) {
        if t >= lo && t <= hi && y > SCORED_MIN_SPEED_FRACTION * top {
            num += (x - y).powi(2);
            den += y * y;
        }
    }
    if den > 0.0 {
        (num / den).sqrt()
    } else {
        f64::NAN
    }
}

/// The tracker's comb family of a fault line.
///
/// The paper's speed curves were extracted from seeded-fault records, so the
/// family is known there, and it must be: in the paper variant the record
/// holds only the fault's own comb, and the fault families are scale copies
/// of each other (a BPFI comb at speed s is a 2×BSF comb at 1.731 s), so
/// the record alone does not fix the speed (`docs/validation_speed.md`).
/// The roller line is the one the variant produces
/// ([`crate::simulation::SimulationSpec::fault_line`]).
impl From<FaultLine> for Family {
    fn from(line: FaultLine) -> Self {
        match line {
            FaultLine::Outer => Family::Outer,
            FaultLine::Inner => Family::Inner,
            FaultLine::RollerSpin => Family::RollerSpin,
            FaultLine::RollerBothRaces => Family::RollerBothRaces,
        }
    }
}

/// Tracks the speed of `x` (scoring only `known_fault`'s comb and the shaft
/// lines when given), fits a polynomial of `fit_degree` if asked, and scores
/// both against `truth`.
pub fn estimate_speed(
    x: &[f64],
    fs_hz: f64,
    orders: &CharacteristicOrders,
    truth: &SpeedProfile,
    fit_degree: Option<usize>,
    known_fault: Option<Family>,
) -> Result<EstimatedSpeed, ReplicationError> {
    let opts = TrackerOptions {
        fit_degree,
        known_fault,
        ..TrackerOptions::default()
    };
    let est = track(x, fs_hz, orders, &opts)?;
    let duration_s = x.len() as f64 / fs_hz;
    // Rows without an estimate (NaN: the shaft at rest or too slow for the
    // record to show it) have nothing to compare or draw.
    let (time_s, estimated_rpm): (Vec<f64>, Vec<f64>) = est
        .time_s
        .iter()
        .zip(&est.speed_rpm)
        .filter(|(_, v)| v.is_finite())
        .unzip();
    let true_rpm: Vec<f64> = time_s.iter().map(|&t| truth.speed_rpm(t)).collect();
    let estimate_rel_rms = scored_rel_rms(&time_s, &estimated_rpm, &true_rpm, duration_s);
    let (fitted_rpm, fit_coefficients_rpm, fit_formula, fit_rel_rms) = match &est.fit {
        Some(fit) => {
            let fitted: Vec<f64> = time_s.iter().map(|&t| fit.eval(t)).collect();
            let score = scored_rel_rms(&time_s, &fitted, &true_rpm, duration_s);
            (fitted, fit.coefficients_rpm.clone(), fit.formula(), score)
        }
        None => (Vec::new(), Vec::new(), String::new(), f64::NAN),
    };
    Ok(EstimatedSpeed {
        profile: est.to_profile(),
        comparison: SpeedComparison {
            time_s,
            estimated_rpm,
            true_rpm,
            fitted_rpm,
            fit_coefficients_rpm,
            fit_formula,
            estimate_rel_rms,
            fit_rel_rms,
        },
    })
}
