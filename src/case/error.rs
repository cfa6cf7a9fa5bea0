use std::path::PathBuf;

/// Why a case file could not be used.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// The file could not be read.
    #[error("{path}: cannot read case file: {source}")]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The case directory could not be listed.
    #[error("{path}: cannot read the case directory: {source}")]
    ReadDir {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Not valid TOML of the case shape (message names line and key).
    #[error("{path}: {message}")]
    Parse { path: PathBuf, message: String },
    /// A value breaks a rule.
    #[error("{path}: `{key}` {rule}")]
    Invalid {
        path: PathBuf,
        key: String,
        rule: String,
    },
    /// `replicate NAME` named no case in the case directory.
    #[error("unknown case `{name}` (known: {known})")]
    Unknown { name: String, known: String },
}
