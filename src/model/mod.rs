//! The 12-DOF dynamic model of the shaft and two axle-box bearings (Sec. 2,
//! Eqs. 1–16), in two named variants.
//!
//! - [`ModelParams`]: SI parameters (Tables 1–3); [`ModelParams::crh_axlebox`]
//!   is the paper's bearing with the corrections of `docs/paper-notes.md`, and
//!   [`ModelParams::from_bearing_file`] reads the bearing file's tables.
//! - [`Fault`]: a [`crate::bearing::Family`] (or none), with size, bearing
//!   and angle; [`fault_line`] the line it shows under each variant's
//!   kinematics.
//! - [`Variant`]: [`Variant::Paper`] (as published) or
//!   [`Variant::Consistent`] (reciprocal coupling, load through the rollers,
//!   exact unbalance, physical fault kinematics); see `docs/model.md`.
//! - [`BearingModel`]: implements [`crate::solver::OdeSystem<24>`]; the state
//!   layout is [`Dof`]. [`BearingModel::equilibrium`] gives a static start,
//!   [`BearingModel::outputs`] the sensor channels, and
//!   [`BearingModel::fault_passages`] the ground-truth fault events.
//!
//! # References
//! - Y. Liu, B. Wang, B. Zhang, S. Yang, *Establishment of dynamic model for
//!   axle box bearing of high-speed trains under variable speed conditions*,
//!   Sec. 2 and Tables 1–3.

mod contact;
mod eom;
mod equilibrium;
mod error;
mod fault;
mod modes;
mod outputs;
mod params;
mod preset;
mod roller_loop;
mod state;
mod switches;
mod variant;

pub use contact::{pow_10_9, pow_10_9_cbrt, pow_10_9_powf, HERTZ_EXPONENT};
pub use eom::{BearingModel, SampledBearings};
pub use equilibrium::{Equilibrium, EQUILIBRIUM_RELATIVE_FORCE_TOL};
pub use error::ModelError;
pub use fault::{
    fault_depth_m, fault_line, Fault, FaultGeometry, LOAD_ZONE_CENTRE_RAD,
    ROLLER_INNER_CONTACT_RAD, ROLLER_OUTER_CONTACT_RAD,
};
pub use modes::LinearMode;
pub use outputs::{
    BearingAcceleration, BearingContacts, FaultPassage, PassageContact, SensorOutputs,
};
pub use params::{
    ContactParams, LoadParams, ModelParams, ResonatorParams, RingParams, ShaftParams, MAX_ROLLERS,
};
pub use preset::crh_axlebox_tables;
pub use state::{BearingDofs, Dof, Side, DOF_COUNT, STATE_LEN, VELOCITY_OFFSET};
pub use variant::{FaultKinematics, LoadPath, ModelRules, ShaftCoupling, Unbalance, Variant};
