//! `axlebox`: the command-line front end. Each subcommand lives in
//! `commands/`; argument definitions in `cli/`.

mod alloc_tuning;
mod cli;
mod commands;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    alloc_tuning::tune();
    let cli = cli::Cli::parse();
    match commands::run(cli) {
        Ok(code) => code,
        Err(err) => {
            eprintln!("axlebox: {}", commands::message(&err).replace('\n', " "));
            ExitCode::from(err.exit_code())
        }
    }
}
