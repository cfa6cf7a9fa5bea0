//! Charts (PNG) and self-contained HTML pages for the replication reports.
//!
//! This layer knows nothing about bearings, models or signal processing: it
//! draws plain numbers it is given. Every chart takes a parameter struct
//! (title, axis labels with units, size in px, options) and data slices, and
//! returns PNG bytes, so the caller decides where they go — embedded in a
//! page by [`html`], or written with [`write_png`], which replaces a file
//! atomically.
//!
//! Text is drawn with DejaVu Sans compiled into the binary ([`font`]), so
//! charts render identically on a machine with no fonts installed.

mod axes;
mod base64;
pub mod envelope;
mod error;
pub mod font;
mod heatmap;
pub mod html;
mod lines;
mod matrix;
mod png;
mod spectrum;
mod style;
mod sweep;
mod waveform;

pub use axes::LegendPosition;
pub use error::ReportError;
pub use heatmap::{heatmap, viridis, ColourScale, Grid, HeatmapChart};
pub use lines::{lines, LinesChart, Series, Span, Stroke};
pub use matrix::{matrix, Cells, MatrixChart};
pub use png::write_png;
pub use spectrum::{order_spectrum, OrderFamily, Peak, SpectrumChart};
pub use style::{colour, Frame, SizePx, BACKGROUND, MAX_SIDE_PX, MIN_SIZE_PX, PALETTE};
pub use sweep::{sweep, Marker, SweepChart, SweepSeries};
pub use waveform::{waveform, Channel, WaveformChart};
