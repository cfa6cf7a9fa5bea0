//! One module per subcommand; `run` dispatches.

mod orders;
mod replicate;
mod simulate;
mod speed;

use std::process::ExitCode;

use crate::cli::{Cli, Command};

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<ExitCode, axlebox::Error> {
    match cli.command {
        Command::Orders(args) => orders::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Replicate(args) => replicate::run(&args),
        Command::Speed(args) => speed::run(&args),
    }
}
