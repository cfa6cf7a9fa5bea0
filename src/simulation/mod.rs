//! One simulation run: spec → model → integrator → sampled channels, written
//! to disk as a record plus a ground-truth sidecar.

mod channels;
mod error;
mod noise;
mod output;
mod run;
mod spec;
mod truth;

pub use channels::{channel_index, ChannelInfo, ACCELERATION_CHANNELS, CHANNELS, CHANNEL_COUNT};
pub use error::SimulationError;
pub use noise::{NoisePlan, PowerTally};
pub use output::{write_record, RecordFormat, RecordSummary};
pub use run::Simulation;
pub use spec::{
    default_integrator, NoiseEnvelope, NoiseSpec, SimulationSpec, DEFAULT_DOPRI_ATOL,
    DEFAULT_DOPRI_MAX_STEP_S, DEFAULT_DOPRI_RTOL, PAPER_FS_HZ,
};
pub use truth::{expected_fault_order, Sidecar, SolverSummary, Truth};
