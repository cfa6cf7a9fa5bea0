//! Bearing geometry, characteristic orders, fault families and the named
//! bearings we ship.
//!
//! Everything here is kinematics of a rolling-element bearing with a
//! stationary outer ring: no masses, no forces. The dynamic model lives in
//! [`crate::model`].

mod error;
mod family;
pub mod file;
pub mod geometry;
pub mod kinematics;
pub mod preset;

pub use error::BearingError;
pub use family::{fault_name, or_none, Family, FaultLine, FAULTS_OR_NONE, NO_FAULT};
pub use file::{load_bearing_file, BearingFile};
pub use geometry::Geometry;
pub use kinematics::CharacteristicOrders;
pub use preset::{resolve_bearing, Bearing, Preset};
