//! The bearing model (`axlebox::model`): parameters, equilibrium, modes,
//! fault geometry, the two variants, and the right-hand side as the
//! solver samples it.

mod common;

mod dynamics;
mod equilibrium;
mod fault;
mod modes;
mod params;
mod sample_batch;
mod sampled;
mod switches;
mod variants;
