//! The line the binary prints for an error. Library errors name the option
//! field and the rule (`fs_hz`, `var`, `shard`); here the field becomes the
//! flag that sets it (`--fs-hz`, `--var`, `--shard`).

use axlebox::case::CaseError;
use axlebox::io::RecordingError as R;
use axlebox::replication::ReplicationError;
use axlebox::sweep::SweepError;
use axlebox::Error;

/// The error's message, naming the flags the user wrote.
pub fn message(err: &Error) -> String {
    match err {
        Error::Recording(e) => recording(e).unwrap_or_else(|| e.to_string()),
        Error::Case(e @ CaseError::ReadDir { .. })
        | Error::Replication(ReplicationError::Case(e @ CaseError::ReadDir { .. })) => {
            format!("{e} (run from the repository root, or pass --cases-dir)")
        }
        Error::Sweep(SweepError::Selection { field, value, rule }) => {
            format!("{} {value}: {rule}", flag(field))
        }
        Error::Sweep(e @ SweepError::Occupied { .. }) => format!("{e}; choose another --out"),
        Error::Sweep(e @ SweepError::NotASweep { .. }) => {
            format!("{e} (`axlebox sweep run FILE --out DIR` makes one)")
        }
        _ => err.to_string(),
    }
}

/// `--fs-hz` for the field `fs_hz`.
fn flag(field: &str) -> String {
    format!("--{}", field.replace('_', "-"))
}

/// The messages of the errors that name a reading option.
fn recording(e: &R) -> Option<String> {
    Some(match e {
        R::OptionNotApplicable {
            path,
            option,
            format,
            instead,
        } => format!(
            "{}: {} does not apply to {format} files (use {})",
            path.display(),
            flag(option),
            flag(instead)
        ),
        R::MissingSampleRate { path, reason } => format!(
            "{}: sample rate unknown: {reason}; pass --fs-hz",
            path.display()
        ),
        R::InvalidSampleRate {
            path,
            fs_hz,
            source_of_rate: "`fs_hz`",
        } => format!(
            "{}: sample rate {fs_hz} Hz (--fs-hz) must be finite and > 0",
            path.display()
        ),
        R::SampleRateConflict {
            path,
            given_hz,
            stored_hz,
            stored_what,
        } => format!(
            "{}: --fs-hz {given_hz} contradicts the file's {stored_what} ({stored_hz} Hz)",
            path.display()
        ),
        R::VariableNotChosen {
            path,
            reason,
            candidates,
        } => format!(
            "{}: {reason}; pass --var (candidates: {candidates})",
            path.display()
        ),
        _ => return None,
    })
}
