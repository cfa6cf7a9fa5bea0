//! Reading vibration recordings and writing outputs.
//!
//! Writers ([`AtomicFile`], [`WavSink`], [`CsvSink`], [`write_json`]) never
//! leave a half-written file: data goes to a temporary file in the target's
//! directory that is renamed into place only when the writer finishes.

mod atomic;
mod csv_sink;
mod error;
mod wav_sink;

pub use atomic::AtomicFile;
pub use csv_sink::{write_json, CsvColumn, CsvSink};
pub use error::{RecordingError, WriteError};
pub use wav_sink::WavSink;
