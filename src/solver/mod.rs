//! Time integrators for the equations of motion.

mod system;

pub use system::OdeSystem;
