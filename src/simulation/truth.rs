//! The JSON sidecar of a simulated record: what every channel is, the run's
//! full parameters and the ground truth a user checks an analysis against.

use super::channels::{ChannelInfo, CHANNELS};
use super::{RecordSummary, Simulation, SimulationSpec};
use crate::bearing::CharacteristicOrders;
use crate::bearing::Family;
use crate::model::{fault_line, Variant};

/// Points per second at which the speed profile is tabulated in the sidecar:
/// enough to redraw any profile of this crate, small beside the record.
const SPEED_TABLE_RATE_HZ: f64 = 100.0;

/// Sidecar document (`<record>.json`).
#[derive(Debug, Clone, serde::Serialize)]
pub struct Sidecar {
    /// Output sampling rate, Hz.
    pub fs_hz: f64,
    /// Samples per channel.
    pub samples: usize,
    /// Channels in file order.
    pub channels: Vec<ChannelInfo>,
    /// The request, as given.
    pub simulation: SimulationSpec,
    /// The model actually run: variant, rules and SI parameters.
    pub model: serde_json::Value,
    /// Ground truth.
    pub truth: Truth,
    /// Integrator statistics.
    pub solver: SolverSummary,
    /// Noise standard deviation at full speed per acceleration channel, m/s².
    pub noise_rms_at_max_speed_m_s2: Vec<f64>,
}

/// What the record contains, for checking an analysis.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Truth {
    /// Fault family, or `"none"`.
    #[serde(with = "crate::bearing::or_none")]
    pub fault: Option<Family>,
    /// Fault width, mm (0 when healthy).
    pub fault_size_mm: f64,
    /// Kinematic orders of the bearing (Eqs. 22–24, BSF sign-corrected).
    pub theory_orders: CharacteristicOrders,
    /// The order at which this fault's line is expected in this variant
    /// (`None` when healthy). A consistent-variant roller defect strikes both
    /// races: 2 × BSF; the paper's literal rule shows BSF.
    pub expected_fault_order: Option<f64>,
    /// Minimum, maximum speed (rpm) and revolutions over the record.
    pub min_speed_rpm: f64,
    /// See `min_speed_rpm`.
    pub max_speed_rpm: f64,
    /// See `min_speed_rpm`.
    pub revolutions: f64,
    /// The speed profile tabulated at 100 Hz: `[time_s, speed_rpm]` pairs.
    pub speed_table_s_rpm: Vec<[f64; 2]>,
    /// Times at which a roller meets the fault centre, s.
    pub fault_passages_s: Vec<f64>,
}

/// Integrator cost.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SolverSummary {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected: u64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
    /// Mean accepted step, s.
    pub mean_step_s: f64,
    /// Longest accepted step, s: within the spec's cap, and within the cap
    /// the solver sets below the shortest fault passage.
    pub max_step_s: f64,
}

/// The order of the line a fault of `family` shows under `variant` (`None`
/// when healthy).
pub fn expected_fault_order(
    family: Option<Family>,
    variant: Variant,
    orders: &CharacteristicOrders,
) -> Option<f64> {
    family.map(|f| fault_line(f, variant.rules().kinematics).order(orders))
}

impl Sidecar {
    /// The sidecar of a finished run.
    pub fn new(sim: &Simulation, summary: &RecordSummary) -> Self {
        let spec = sim.spec();
        let speed = sim.speed();
        let n_table = (spec.duration_s * SPEED_TABLE_RATE_HZ).ceil() as usize + 1;
        let speed_table_s_rpm: Vec<[f64; 2]> = (0..n_table)
            .map(|i| {
                let t = (i as f64 / SPEED_TABLE_RATE_HZ).min(spec.duration_s);
                [t, speed.speed_rpm(t)]
            })
            .collect();
        let (min_speed_rpm, max_speed_rpm) = speed_table_s_rpm
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), p| {
                (lo.min(p[1]), hi.max(p[1]))
            });
        let orders = sim.orders();
        let healthy = spec.fault.is_none();
        let fault_passages_s = sim
            .model()
            .fault_passages(0.0, spec.duration_s)
            .iter()
            .map(|p| p.time_s)
            .collect();
        Sidecar {
            fs_hz: spec.fs_hz,
            samples: sim.n_samples(),
            channels: CHANNELS.to_vec(),
            simulation: spec.clone(),
            model: serde_json::json!({
                "variant": spec.variant,
                "rules": sim.model().rules(),
                "params": sim.model().params(),
            }),
            truth: Truth {
                fault: spec.fault,
                fault_size_mm: if healthy { 0.0 } else { spec.fault_size_mm },
                theory_orders: orders,
                expected_fault_order: expected_fault_order(spec.fault, spec.variant, &orders),
                min_speed_rpm,
                max_speed_rpm,
                revolutions: speed.revolutions(spec.duration_s),
                speed_table_s_rpm,
                fault_passages_s,
            },
            solver: SolverSummary {
                steps: summary.stats.steps,
                rejected: summary.stats.rejected,
                rhs_evals: summary.stats.rhs_evals,
                mean_step_s: summary.stats.mean_step_s,
                max_step_s: summary.stats.max_step_s,
            },
            noise_rms_at_max_speed_m_s2: summary.noise_rms_at_max_speed_m_s2.clone(),
        }
    }
}
