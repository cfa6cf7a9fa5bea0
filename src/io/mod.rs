//! Reading vibration recordings and writing outputs.
//!
//! [`read_recording`] reads one channel of a WAV, delimited-text or MAT
//! file into a [`Recording`] (samples in the file's units, sample rate in
//! Hz); [`list_channels`] says what can be chosen. [`read_text`] and
//! [`parse_toml`] read the TOML input files (case, sweep and bearing
//! files), failing with an [`InputFileError`].
//!
//! Writers ([`AtomicFile`], [`WavSink`], [`CsvSink`], [`write_json`]) never
//! leave a half-written file: data goes to a temporary file in the target's
//! directory that is renamed into place only when the writer finishes.

mod atomic;
mod csv_in;
mod csv_sink;
mod error;
mod mat;
mod record_check;
mod recording;
mod time_axis;
mod toml_in;
mod wav;
mod wav_sink;

pub use atomic::{AtomicFile, WRITEBACK_CHUNK_BYTES};
pub use csv_sink::{write_json, CsvColumn, CsvSink};
pub use error::{InputFileError, RecordingError, WriteError};
pub use recording::{list_channels, read_recording, ChannelSelector, ReadOptions, Recording};
pub use time_axis::{TIME_RATE_REL_TOL, TIME_STEP_REL_TOL};
pub use toml_in::{parse_toml, read_text};
pub use wav_sink::WavSink;
