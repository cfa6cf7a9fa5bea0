#![doc = include_str!("../README.md")]

pub mod analysis;
pub mod bearing;
pub mod case;
pub mod diagnosis;
mod error;
#[cfg(test)]
mod fixtures;
pub mod io;
#[cfg(test)]
mod labels;
pub mod model;
pub mod reference;
pub mod replication;
pub mod report;
pub mod rule;
pub mod signal;
pub mod simulation;
pub mod solver;
pub mod speed;
pub mod sweep;
pub mod synth;
pub mod tracker;

pub use error::Error;

/// One-line description of a TOML parse error: `line L, column C: message`.
///
/// `toml`'s own `Display` draws a multi-line snippet; a command-line tool
/// should print one line that still names where and what.
pub fn toml_error_message(text: &str, err: &toml::de::Error) -> String {
    let message = err.message().trim().replace('\n', " ");
    match err.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            format!("line {line}, column {column}: {message}")
        }
        None => message,
    }
}
