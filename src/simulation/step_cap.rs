//! The adaptive integrator's step cap, lowered where a fault passage is
//! shorter than it.
//!
//! Dormand–Prince finds a fault edge by the change of the model's piece
//! label between a step's ends (`solver/switch.rs`). A step longer than a
//! whole passage of a roller over the fault could start before it and end
//! after it with the same label at both ends, and if its stages also fell
//! outside, the passage would be missed without a trace. So the cap is
//! held below the shortest passage (or gap) the run's fastest speed
//! allows ([`BearingModel::shortest_fault_passage_s`]). The cases' 20 µs
//! cap binds only for the 0.2 mm outer fault at 2000 rpm, whose passage is
//! 19.1 µs.

use crate::model::BearingModel;
use crate::solver::Method;

/// How often the speed is read to find its maximum over the record, Hz.
const MAX_SPEED_SCAN_HZ: f64 = 1000.0;
/// Fraction of the shortest passage the step may reach. Between two scan
/// points a smooth profile can rise above the larger by about
/// (π·f·Δt)²/2 of its swing, under 0.05 % for a 10 Hz oscillation read
/// every millisecond; 0.9 covers that and the rounding of the edge tests
/// with a wide margin.
const PASSAGE_STEP_FRACTION: f64 = 0.9;

/// `method` with its step cap no longer than [`PASSAGE_STEP_FRACTION`] of
/// the shortest fault passage over the first `duration_s` of the model's
/// speed profile. RK4, which does not look for edges, and a healthy
/// bearing keep their method as it is.
pub(crate) fn capped_to_fault_passages(
    method: &Method,
    model: &BearingModel,
    duration_s: f64,
) -> Method {
    let mut method = method.clone();
    if let Method::DormandPrince { max_step_s, .. } = &mut method {
        let scans = (duration_s * MAX_SPEED_SCAN_HZ).ceil() as usize;
        let max_speed_rad_s = (0..=scans)
            .map(|i| (i as f64 / MAX_SPEED_SCAN_HZ).min(duration_s))
            .map(|t_s| model.speed().state(t_s).speed_rad_s.abs())
            .fold(0.0, f64::max);
        if let Some(passage_s) = model.shortest_fault_passage_s(max_speed_rad_s) {
            *max_step_s = max_step_s.min(PASSAGE_STEP_FRACTION * passage_s);
        }
    }
    method
}
