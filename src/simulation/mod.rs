//! One simulation run: spec → model → integrator → sampled channels.

mod spec;

pub use spec::{
    FaultName, IntegratorSpec, NoiseEnvelope, NoiseSpec, SideName, SimulationSpec, VariantName,
    PAPER_FS_HZ,
};
