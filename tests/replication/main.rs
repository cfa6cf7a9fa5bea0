//! The replication (`axlebox::replication`): the gate's checks failing on
//! wrong input, and `axlebox replicate` / `axlebox simulate` as black boxes.

mod common;

mod cli;
mod gate_families;
mod gate_mutations;
