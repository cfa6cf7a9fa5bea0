//! The `axlebox` binary as a black box, one module per command
//! (`src/commands/`); `replicate`, `simulate` and `sweep` are tested beside
//! their library modules (`tests/replication/`, `tests/sweep/`).

#[path = "../common/mod.rs"]
mod common;

mod analyze;
mod orders;
mod speed;
