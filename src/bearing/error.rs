use std::path::PathBuf;

/// Why a bearing could not be built from a preset name or a bearing file.
#[derive(Debug, thiserror::Error)]
pub enum BearingError {
    /// The geometry breaks a physical rule; `field` is the bearing-file key.
    #[error("bearing geometry: {0}")]
    InvalidGeometry(#[from] crate::rule::Broken),
    /// `--bearing` was neither a preset name nor an existing file.
    #[error("unknown bearing `{name}`: not a preset ({known}) and no such file")]
    Unknown { name: String, known: String },
    /// The bearing file could not be read or is not valid TOML of the
    /// expected shape.
    #[error(transparent)]
    File(#[from] crate::io::InputFileError),
    /// A value in the bearing file breaks a rule; the path names the file.
    #[error("{path}: {source}")]
    InFile {
        path: PathBuf,
        #[source]
        source: Box<BearingError>,
    },
}
