//! Errors of the sweep layer: what the user wrote (exit 2) or what failed
//! while running (exit 1). A task's own failure is not an error here: it is
//! recorded in `failed/` and the others go on.

use std::path::PathBuf;

/// Why a sweep could not be planned, run or merged.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The sweep file could not be read, is not valid TOML of the sweep
    /// shape (the message names line and key), or a value breaks a rule.
    #[error(transparent)]
    File(#[from] crate::io::InputFileError),
    /// A choice of what to run or draw (`shard`, `task`, `jobs`, the map
    /// axes `x` and `y`) the sweep refuses; `field` names the option.
    #[error("{field} {value}: {rule}")]
    Selection {
        field: &'static str,
        value: String,
        rule: String,
    },
    /// The output directory cannot hold this sweep (another sweep's
    /// records, no sweep at all, a damaged marker).
    #[error("{path}: {rule}")]
    Directory { path: PathBuf, rule: String },
    /// The output directory holds what is not this sweep's: another
    /// sweep's records, or records without a marker. Another directory is
    /// the way out.
    #[error("{path}: {rule}")]
    Occupied { path: PathBuf, rule: String },
    /// The directory a merge or report reads has no sweep marker.
    #[error("{path}: has no {marker}: not a sweep's output directory")]
    NotASweep { path: PathBuf, marker: &'static str },
    /// A file or directory operation failed while running.
    #[error("{path}: cannot {action}: {source}")]
    Io {
        path: PathBuf,
        action: &'static str,
        #[source]
        source: std::io::Error,
    },
    /// Writing an output file failed.
    #[error(transparent)]
    Write(#[from] crate::io::WriteError),
    /// Drawing the report.
    #[error(transparent)]
    Report(#[from] crate::report::ReportError),
}

impl SweepError {
    /// 2 for bad input (nothing was written), 1 for a failure while running.
    pub fn exit_code(&self) -> u8 {
        match self {
            SweepError::Io { .. } | SweepError::Write(_) => 1,
            SweepError::Report(crate::report::ReportError::InvalidInput { .. }) => 2,
            SweepError::Report(_) => 1,
            _ => 2,
        }
    }

    /// Shorthand for [`SweepError::Io`].
    pub(crate) fn io(
        path: impl Into<PathBuf>,
        action: &'static str,
    ) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| SweepError::Io {
            path,
            action,
            source,
        }
    }
}
