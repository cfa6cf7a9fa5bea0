//! Sweeps (`axlebox::sweep`, `axlebox sweep`): input checks, shard layouts,
//! failures and resumed runs.

mod common;

mod failures;
mod input;
mod layouts;
mod resume;
