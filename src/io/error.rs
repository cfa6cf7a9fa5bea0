//! Why a recording or an input file could not be read, or an output could
//! not be written.
//!
//! Every message is one line that names the file, where in it (line, column,
//! sample index or variable) and the rule that was broken. An option is
//! named by its [`ReadOptions`](super::ReadOptions) field (`fs_hz`, `var`,
//! `channel`); the binary names the flag that sets it.

use std::path::{Path, PathBuf};

/// Why [`read_recording`](super::read_recording) or
/// [`list_channels`](super::list_channels) failed.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// The file could not be opened or read.
    #[error("{path}: cannot read: {source}")]
    Open {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The extension names no format this reader knows.
    #[error(
        "{path}: unknown recording format `{extension}`: expected .wav, .csv, .txt, .tsv or .mat, or a file that starts like one (RIFF/WAVE or MATLAB 5.0 header, or plain text)"
    )]
    UnknownFormat { path: PathBuf, extension: String },
    /// An option that means nothing for this format was given.
    #[error("{path}: `{option}` does not apply to {format} files, whose signal is chosen by `{instead}`")]
    OptionNotApplicable {
        path: PathBuf,
        /// The option given ([`ReadOptions`](super::ReadOptions) field).
        option: &'static str,
        format: &'static str,
        /// The option that chooses the signal in this format.
        instead: &'static str,
    },
    /// The WAV header or data is malformed or uses an unsupported encoding.
    #[error("{path}: invalid WAV: {reason}")]
    Wav { path: PathBuf, reason: String },
    /// The WAV data chunk ends before the length its header declares.
    #[error("{path}: truncated WAV: header declares {declared_frames} frames, data ends after {complete_frames} complete frames")]
    Truncated {
        path: PathBuf,
        declared_frames: u64,
        complete_frames: u64,
    },
    /// The file holds no samples.
    #[error("{path}: no samples ({what})")]
    Empty { path: PathBuf, what: &'static str },
    /// The requested channel does not exist.
    #[error("{path}: no channel `{requested}`; available: {available}")]
    UnknownChannel {
        path: PathBuf,
        requested: String,
        available: String,
    },
    /// A sample is NaN or infinite; `location` names the sample index or line.
    #[error("{path}: {location}: sample is {value}, samples must be finite")]
    NonFinite {
        path: PathBuf,
        location: String,
        value: f64,
    },
    /// A text cell breaks a rule (not a number, wrong number of columns ...).
    #[error("{path}: line {line}{}: {rule}", column.map(|c| format!(", column {c}")).unwrap_or_default())]
    Text {
        path: PathBuf,
        line: usize,
        /// 1-based column, when one cell is at fault.
        column: Option<usize>,
        rule: String,
    },
    /// The `time_s` column is not uniformly spaced.
    #[error("{path}: line {line}: time step {step_s} s deviates from the median step {median_step_s} s by more than {tolerance_percent} %: time_s must be uniformly sampled")]
    NonUniformTime {
        path: PathBuf,
        line: usize,
        step_s: f64,
        median_step_s: f64,
        tolerance_percent: f64,
    },
    /// No sample rate could be found.
    #[error("{path}: sample rate unknown: {reason}; `fs_hz` must give it")]
    MissingSampleRate { path: PathBuf, reason: String },
    /// A sample rate is not a finite positive number.
    #[error("{path}: sample rate {fs_hz} Hz ({source_of_rate}) must be finite and > 0")]
    InvalidSampleRate {
        path: PathBuf,
        fs_hz: f64,
        source_of_rate: &'static str,
    },
    /// `fs_hz` contradicts the rate stored in the file.
    #[error("{path}: `fs_hz` {given_hz} Hz contradicts the file's {stored_what} ({stored_hz} Hz)")]
    SampleRateConflict {
        path: PathBuf,
        given_hz: f64,
        stored_hz: f64,
        stored_what: &'static str,
    },
    /// The MAT-file could not be parsed.
    #[error("{path}: invalid MAT-file: {reason}")]
    Mat { path: PathBuf, reason: String },
    /// The named MAT variable does not exist.
    #[error("{path}: no variable `{var}`; available: {available}")]
    UnknownVariable {
        path: PathBuf,
        var: String,
        available: String,
    },
    /// `var` is needed to choose among several (or no) signal vectors.
    #[error("{path}: {reason}; `var` must name one (candidates: {candidates})")]
    VariableNotChosen {
        path: PathBuf,
        reason: &'static str,
        candidates: String,
    },
    /// The MAT variable exists but is not a real numeric vector.
    #[error("{path}: variable `{var}`: {rule}")]
    BadVariable {
        path: PathBuf,
        var: String,
        rule: String,
    },
}

/// Why an output file could not be written. No half-written file is left
/// behind in any of these cases.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The output path cannot name a file.
    #[error("{path}: not a valid output file path: {reason}")]
    InvalidPath { path: PathBuf, reason: &'static str },
    /// The temporary file could not be created in the destination directory.
    #[error("{path}: cannot create output file: {source}")]
    Create {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Writing, flushing or syncing failed.
    #[error("{path}: write failed: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The finished temporary file could not be renamed onto the target.
    #[error("{path}: cannot move finished output into place: {source}")]
    Commit {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A sink parameter breaks a rule (sample rate, channel count, column name).
    #[error("{path}: {rule}")]
    Parameter { path: PathBuf, rule: String },
    /// A frame or row does not have one value per channel or column.
    #[error("{path}: {what} {index} has {got} values, expected {expected}")]
    Width {
        path: PathBuf,
        what: &'static str,
        index: u64,
        got: usize,
        expected: usize,
    },
    /// A value to write is NaN or infinite; readers would reject the file.
    #[error("{path}: {what} {index}, column {column}: value is {value}, outputs must be finite")]
    NonFinite {
        path: PathBuf,
        what: &'static str,
        index: u64,
        column: usize,
        value: f64,
    },
    /// The data exceeds what the format can describe.
    #[error("{path}: {rule}")]
    TooLarge { path: PathBuf, rule: String },
    /// Serialising JSON failed.
    #[error("{path}: cannot serialise JSON: {source}")]
    Json {
        path: PathBuf,
        #[source]
        source: serde_json::Error,
    },
}

/// Why a case, sweep or bearing file or a speed table could not be used:
/// the failures every input file shares. Each file's own error wraps it, so
/// that the message is said once for all of them.
#[derive(Debug, thiserror::Error)]
pub enum InputFileError {
    /// The file could not be read; `what` names its kind ("case file").
    #[error("{path}: cannot read {what}: {source}")]
    Read {
        path: PathBuf,
        what: &'static str,
        #[source]
        source: std::io::Error,
    },
    /// Not valid TOML of the file's shape (the message names line and key).
    #[error("{path}: {message}")]
    Parse { path: PathBuf, message: String },
    /// A value breaks a rule of the format; `key` is the file's key.
    #[error("{path}: `{key}` {rule}")]
    Invalid {
        path: PathBuf,
        key: String,
        rule: String,
    },
}

impl InputFileError {
    /// Turns the I/O error of reading `path` into [`InputFileError::Read`].
    pub fn read(path: &Path, what: &'static str) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.to_path_buf();
        move |source| InputFileError::Read { path, what, source }
    }

    /// [`InputFileError::Invalid`] for `key` of the file at `path`.
    pub fn invalid(path: &Path, key: impl Into<String>, rule: impl Into<String>) -> Self {
        InputFileError::Invalid {
            path: path.to_path_buf(),
            key: key.into(),
            rule: rule.into(),
        }
    }
}
