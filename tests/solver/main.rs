//! The integrators (`axlebox::solver`) against closed-form solutions.

mod common;

mod convergence;
mod events;
mod sampled;
mod switches;
