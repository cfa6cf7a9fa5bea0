//! Time integrators for the equations of motion.
//!
//! Two methods, chosen by [`Method`]: classic fixed-step RK4 (the paper's
//! reading: 512 kHz, one step per output sample) and adaptive
//! Dormand–Prince 5(4) with dense output. [`integrate_sampled`] runs either
//! and delivers the state and its derivative at a uniform output rate that
//! is independent of the internal step. A system whose right-hand side
//! jumps in time at instants it can label ([`OdeSystem::piece`], the
//! bearing model's fault edges) gets its Dormand–Prince steps ended on them.
//!
//! Everything is generic over the system and its const dimension: states
//! are stack arrays, the loop allocates nothing and the right-hand side is
//! called by static dispatch.
//!
//! # References
//! - E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential
//!   Equations I: Nonstiff Problems*, 2nd ed., Springer 1993.
//! - J. R. Dormand, P. J. Prince, "A family of embedded Runge–Kutta
//!   formulae", *J. Comput. Appl. Math.* 6 (1980) 19–26.
//! - L. F. Shampine, "Some practical Runge–Kutta formulas", *Math. Comp.* 46
//!   (1986) 135–150.

mod batch;
mod code_path;
mod dense;
mod dopri5;
mod error;
mod grid;
mod initial_step;
mod method;
mod power;
mod rk4;
mod sampled;
mod stats;
mod switch;
mod system;

pub use batch::{SampleBatch, SAMPLE_BATCH};
#[cfg(target_arch = "x86_64")]
pub use code_path::Avx2;
pub use code_path::CodePath;
pub use dense::{hermite_cubic, Dopri5Dense};
pub use dopri5::{dopri5_step, Dopri5Step};
pub use error::SolverError;
pub use method::{
    Atol, Method, DEFAULT_RK4_STEP_S, DEFAULT_RUNAWAY_BOUND, MIN_RTOL, PAPER_SIMULATION_RATE_HZ,
};
pub use rk4::rk4_step;
pub use sampled::{integrate_sampled, Sample};
pub use stats::Stats;
pub(crate) use switch::steps_forced_by_pieces;
pub use system::OdeSystem;
