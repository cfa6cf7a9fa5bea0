//! TOML input files (case, sweep and bearing files): read and parsed with
//! errors that name the file, and the line, column and key where parsing
//! failed.

use std::path::Path;

use super::InputFileError;

/// The text of the file at `path`; `what` names its kind in the message
/// ("case file").
pub fn read_text(path: &Path, what: &'static str) -> Result<String, InputFileError> {
    std::fs::read_to_string(path).map_err(InputFileError::read(path, what))
}

/// `text`, read from `path`, parsed as a `T`.
pub fn parse_toml<T: serde::de::DeserializeOwned>(
    path: &Path,
    text: &str,
) -> Result<T, InputFileError> {
    toml::from_str(text).map_err(|e| InputFileError::Parse {
        path: path.to_path_buf(),
        message: crate::toml_error_message(text, &e),
    })
}
