//! Charts and report pages (`axlebox::report`).

mod charts;
mod html;
mod inputs;
