//! One module per subcommand; `run` dispatches.

mod analyze;
mod message;
mod orders;
mod replicate;
mod simulate;
mod speed;
mod sweep;

use std::process::ExitCode;

use axlebox::io::{ChannelSelector, ReadOptions};

use crate::cli::{Cli, Command, RecordingArgs};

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

/// How to read `--channel` (or `channel`, when given instead) of the
/// recording the arguments name.
fn read_options(recording: &RecordingArgs, channel: Option<&str>) -> ReadOptions {
    ReadOptions {
        channel: channel
            .or(recording.channel.as_deref())
            .map(ChannelSelector::parse),
        var: recording.var.clone(),
        fs_hz: recording.fs_hz,
    }
}
