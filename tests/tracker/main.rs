//! The tacholess speed tracker (`axlebox::tracker`) on synthetic records,
//! known speed laws, noise, the simulator's output and real recordings.

#[path = "../common/mod.rs"]
mod common;

mod laws;
mod noise;
mod recordings;
mod simulated;
mod synthetic;
mod tacho;
