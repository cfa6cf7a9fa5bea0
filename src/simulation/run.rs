//! Building and running one simulation.

use indicatif::ProgressBar;

use super::channels::{frame, CHANNEL_COUNT};
use super::{SimulationError, SimulationSpec};
use crate::bearing::{resolve_bearing, CharacteristicOrders};
use crate::model::{BearingModel, Fault, ModelParams, SampledBearings, STATE_LEN};
use crate::solver::{integrate_sampled, steps_forced_by_pieces, Method, Stats};
use crate::speed::SpeedProfile;

/// Progress is redrawn every this many samples: often enough to look live,
/// rare enough to cost nothing beside the integration.
const PROGRESS_STRIDE: usize = 1 << 14;

/// Most Dormand–Prince steps per second of record the fault's passages may
/// force (every step stays under the shortest passage, `solver/switch.rs`).
/// The Eq. 25 outer case takes 62 k a second, so 5e6 is ~80× its cost
/// (~10 s of computing per second of record at the ~2 µs a step measured
/// on the 2-core host); it still admits faults down to ~2.3 µm at
/// 2000 rpm, far below any seeded or natural defect. A request beyond it
/// is almost surely a slip (a width in m typed as mm), and an error before
/// the run beats a run that does not end.
const MAX_FORCED_STEPS_PER_S: f64 = 5e6;

/// A validated, ready-to-run simulation (model built, equilibrium solved).
pub struct Simulation {
    spec: SimulationSpec,
    model: BearingModel,
    y0: [f64; STATE_LEN],
    n_samples: usize,
    orders: CharacteristicOrders,
}

impl Simulation {
    /// Checks `spec`, builds the model and solves its static equilibrium.
    pub fn new(spec: &SimulationSpec) -> Result<Self, SimulationError> {
        let invalid = |field: &'static str, rule: String| SimulationError::Invalid { field, rule };
        if !(spec.duration_s.is_finite() && spec.duration_s > 0.0) {
            return Err(invalid(
                "duration_s",
                format!("is {}; must be positive", spec.duration_s),
            ));
        }
        if !(spec.fs_hz.is_finite() && spec.fs_hz > 0.0) {
            return Err(invalid(
                "fs_hz",
                format!("is {}; must be positive", spec.fs_hz),
            ));
        }
        let bearing = resolve_bearing(&spec.bearing)?;
        let params = ModelParams::from_bearing(&bearing)?;
        // The unit resonator (Table 3) is the highest mode the model has; a
        // record that cannot represent it aliases the very impacts it shows.
        let r = &params.resonator;
        let resonator_hz =
            (r.resonator_stiffness_n_per_m / r.resonator_mass_kg).sqrt() / std::f64::consts::TAU;
        if spec.fs_hz < 2.0 * resonator_hz {
            return Err(invalid(
                "fs_hz",
                format!(
                    "is {} Hz; must be at least twice the resonator frequency ({:.0} Hz)",
                    spec.fs_hz,
                    2.0 * resonator_hz
                ),
            ));
        }
        // Checked against the bearing by `BearingModel::new`.
        let mut fault = Fault::new(spec.fault, spec.fault_size_mm * 1e-3).on(spec.fault_bearing);
        if let Some(angle_deg) = spec.fault_angle_deg {
            fault = fault.at_angle(angle_deg.to_radians());
        }
        let speed = spec.speed.build(spec.duration_s)?;
        let orders = bearing.geometry.orders();
        let model = BearingModel::new(params, fault, spec.variant, speed)?;
        // One scan of the profile for both checks.
        let top_speed_rad_s = model.top_speed_rad_s(0.0, spec.duration_s);
        check_fault_lines_below_nyquist(spec, top_speed_rad_s, &orders)?;
        check_forced_steps(spec, &model, top_speed_rad_s)?;
        let y0 = model.equilibrium(0.0)?;
        let n_samples = (spec.duration_s * spec.fs_hz).round() as usize;
        if n_samples < 2 {
            return Err(invalid(
                "duration_s",
                "gives fewer than two samples at fs_hz".into(),
            ));
        }
        Ok(Self {
            spec: spec.clone(),
            model,
            y0,
            n_samples,
            orders,
        })
    }

    /// Computes the per-sample derivative only for `sampled` (see
    /// [`SampledBearings`]): the channels of the other bearing come out NaN.
    /// For a run that reads one channel; the integration is unchanged and
    /// the channels kept are the same bits.
    pub fn with_sampled_bearings(mut self, sampled: SampledBearings) -> Self {
        self.model = self.model.with_sampled_bearings(sampled);
        self
    }

    /// The request this simulation was built from.
    pub fn spec(&self) -> &SimulationSpec {
        &self.spec
    }

    /// The model.
    pub fn model(&self) -> &BearingModel {
        &self.model
    }

    /// The speed profile.
    pub fn speed(&self) -> &SpeedProfile {
        self.model.speed()
    }

    /// Kinematic orders of the bearing.
    pub fn orders(&self) -> CharacteristicOrders {
        self.orders
    }

    /// Number of output samples.
    pub fn n_samples(&self) -> usize {
        self.n_samples
    }

    /// The static-equilibrium initial state.
    pub fn initial_state(&self) -> &[f64; STATE_LEN] {
        &self.y0
    }

    /// Integrates the whole record, handing every output frame (in
    /// [`super::CHANNELS`] order) to `sink` in time order.
    pub fn run<F>(&self, progress: &ProgressBar, mut sink: F) -> Result<Stats, SimulationError>
    where
        F: FnMut(usize, &[f64; CHANNEL_COUNT]) -> Result<(), crate::io::WriteError>,
    {
        let method: Method = self.spec.integrator.clone();
        progress.set_length(self.n_samples as u64);
        let stats = integrate_sampled(
            &self.model,
            &method,
            self.y0,
            0.0,
            self.spec.fs_hz,
            self.n_samples,
            |s| {
                let out = self.model.outputs(s.t_s, s.y, s.dydt);
                if s.index % PROGRESS_STRIDE == 0 {
                    progress.set_position(s.index as u64);
                }
                sink(s.index, &frame(&out))
            },
        )
        .map_err(SimulationError::from_solver)?;
        progress.set_position(self.n_samples as u64);
        Ok(stats)
    }
}

/// Refuses a Dormand–Prince run whose fault passages would force more than
/// [`MAX_FORCED_STEPS_PER_S`] steps per second of record (RK4 does not
/// locate fault edges, so its step does not depend on them).
/// `top_speed_rad_s` is the profile's fastest speed over the run.
fn check_forced_steps(
    spec: &SimulationSpec,
    model: &BearingModel,
    top_speed_rad_s: f64,
) -> Result<(), SimulationError> {
    if !matches!(spec.integrator, Method::DormandPrince { .. }) {
        return Ok(());
    }
    let Some(passage_s) = model.shortest_fault_passage_s(top_speed_rad_s) else {
        return Ok(());
    };
    let per_s = steps_forced_by_pieces(spec.duration_s, passage_s) / spec.duration_s;
    if per_s <= MAX_FORCED_STEPS_PER_S {
        return Ok(());
    }
    Err(SimulationError::Invalid {
        field: "fault_size_mm",
        rule: format!(
            "is {} mm: at the run's top speed a roller crosses the fault (or the gap between \
             crossings) in {passage_s:.3e} s, and Dormand–Prince steps must stay under that: \
             {per_s:.2e} steps per second of record, more than the \
             {MAX_FORCED_STEPS_PER_S:.0e} allowed; widen the fault, lower the speed, or \
             integrate with RK4, which does not locate fault edges",
            spec.fault_size_mm
        ),
    })
}

/// Refuses a run whose roller-pass and fault lines (BPFO, BPFI, 2·BSF at
/// the top speed) lie at or above the Nyquist frequency: the record would
/// alias the very periodicity it is made to show. Only speeds far beyond
/// any axle's (tens of thousands of rpm at 512 kHz) reach it.
fn check_fault_lines_below_nyquist(
    spec: &SimulationSpec,
    top_speed_rad_s: f64,
    orders: &CharacteristicOrders,
) -> Result<(), SimulationError> {
    let top_hz = top_speed_rad_s / std::f64::consts::TAU;
    let highest_order = orders.bpfo.max(orders.bpfi).max(2.0 * orders.bsf);
    let line_hz = highest_order * top_hz;
    if line_hz < 0.5 * spec.fs_hz {
        return Ok(());
    }
    Err(SimulationError::Invalid {
        field: "speed",
        rule: format!(
            "reaches {:.0} rpm, where order {highest_order:.4} (the highest of BPFO, BPFI and \
             2·BSF) is at {line_hz:.3e} Hz, not below the Nyquist frequency {} Hz of fs_hz",
            60.0 * top_hz,
            0.5 * spec.fs_hz
        ),
    })
}
