//! One module per subcommand; `run` dispatches.

mod analyze;
mod message;
mod orders;
mod replicate;
mod simulate;
mod speed;
mod sweep;

use std::process::ExitCode;

use crate::cli::{Cli, Command};

pub use message::message;

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<ExitCode, axlebox::Error> {
    match cli.command {
        Command::Orders(args) => orders::run(&args),
        Command::Analyze(args) => analyze::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Replicate(args) => replicate::run(&args),
        Command::Speed(args) => speed::run(&args),
        Command::Sweep(args) => sweep::run(&args),
    }
}
