//! Bearing geometry, characteristic orders and the named bearings we ship.
//!
//! Everything here is kinematics of a rolling-element bearing with a
//! stationary outer ring: no masses, no forces. The dynamic model lives in
//! [`crate::model`].

mod error;
pub mod file;
pub mod geometry;
pub mod kinematics;
pub mod preset;

pub use error::BearingError;
pub use file::{load_bearing_file, BearingFile};
pub use geometry::Geometry;
pub use kinematics::CharacteristicOrders;
pub use preset::{resolve_bearing, Bearing, Preset};
