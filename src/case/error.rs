use std::path::PathBuf;

use crate::io::InputFileError;

/// Why a case file could not be used.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// The file could not be read, is not valid TOML of the case shape
    /// (the message names line and key), or a value breaks a rule.
    #[error(transparent)]
    File(#[from] InputFileError),
    /// The case directory could not be listed.
    #[error("{path}: cannot read the case directory: {source}")]
    ReadDir {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// `replicate NAME` named no case in the case directory.
    #[error("unknown case `{name}` (known: {known})")]
    Unknown { name: String, known: String },
}
