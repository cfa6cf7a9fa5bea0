//! Building and running one simulation.

use indicatif::ProgressBar;

use super::channels::{frame, CHANNEL_COUNT};
use super::{SimulationError, SimulationSpec};
use crate::bearing::{resolve_bearing, CharacteristicOrders};
use crate::model::{BearingModel, FaultSpec, ModelParams, SampledBearings, STATE_LEN};
use crate::solver::{integrate_sampled, Method, Stats};
use crate::speed::SpeedProfile;

/// Progress is redrawn every this many samples: often enough to look live,
/// rare enough to cost nothing beside the integration.
const PROGRESS_STRIDE: usize = 1 << 14;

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
        let fault = FaultSpec {
            kind: spec.fault,
            width_mm: Some(spec.fault_size_mm),
            bearing: spec.fault_bearing,
            centre_angle_deg: spec.fault_angle_deg,
        }
        .build()?;
        let speed = spec.speed.build(spec.duration_s)?;
        let orders = bearing.geometry.orders();
        let model = BearingModel::new(params, fault, spec.variant, speed)?;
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
