//! Tacholess speed for a case: estimate from the vibration, fit, score.

use super::outcome::SpeedComparison;
use super::ReplicationError;
use crate::bearing::{CharacteristicOrders, FaultLine};
use crate::speed::SpeedProfile;
use crate::tracker::score::{score_track, series_rel_rms};
use crate::tracker::{track, Family, TrackerOptions};

/// An estimated speed and how it compares with the truth.
pub struct EstimatedSpeed {
    /// The estimate as a profile for the analysis.
    pub profile: SpeedProfile,
    /// Estimate, fit and truth side by side, with their scores.
    pub comparison: SpeedComparison,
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
    let true_rpm: Vec<f64> = est.time_s.iter().map(|&t| truth.speed_rpm(t)).collect();
    let score = score_track(&est, truth, duration_s);
    let (fitted_rpm, fit_coefficients_rpm, fit_formula, fit_rel_rms) = match &est.fit {
        Some(fit) => {
            let fitted: Vec<f64> = est.time_s.iter().map(|&t| fit.eval(t)).collect();
            let fit_score = series_rel_rms(&est.time_s, &fitted, truth, duration_s);
            (
                fitted,
                fit.coefficients_rpm.clone(),
                fit.formula(),
                fit_score,
            )
        }
        None => (Vec::new(), Vec::new(), String::new(), f64::NAN),
    };
    Ok(EstimatedSpeed {
        profile: est.to_profile(),
        comparison: SpeedComparison {
            time_s: est.time_s.clone(),
            estimated_rpm: est.speed_rpm.clone(),
            true_rpm,
            fitted_rpm,
            fit_coefficients_rpm,
            fit_formula,
            estimate_rel_rms: score.rel_rms,
            confident_share: score.confident_share,
            jumps: est.jumps.clone(),
            jump_errors_s: score.jumps.iter().map(|j| j.error_s).collect(),
            fit_rel_rms,
        },
    })
}
