//! The rule every streamed output record keeps before it is written: as
//! many values as the file has columns, all finite (readers reject NaN).

use std::path::Path;

use super::WriteError;

/// Where a record goes and how errors name it.
#[derive(Clone, Copy)]
pub(super) struct RecordPlace<'a> {
    /// The file being written.
    pub path: &'a Path,
    /// What a record is called (`"row"`, `"frame"`).
    pub what: &'static str,
    /// The record's number, as the format counts them.
    pub index: u64,
    /// The number the first value's column is given (1 for a spreadsheet
    /// row, 0 for a WAV channel).
    pub first_column: usize,
}

/// Checks that `values` has `expected` entries, all finite.
#[inline]
pub(super) fn check_record<T: Copy + Into<f64>>(
    place: RecordPlace<'_>,
    values: &[T],
    expected: usize,
) -> Result<(), WriteError> {
    if values.len() != expected {
        return Err(WriteError::Width {
            path: place.path.to_path_buf(),
            what: place.what,
            index: place.index,
            got: values.len(),
            expected,
        });
    }
    let first_bad = values
        .iter()
        .map(|&v| v.into())
        .enumerate()
        .find(|(_, v)| !v.is_finite());
    if let Some((i, value)) = first_bad {
        return Err(WriteError::NonFinite {
            path: place.path.to_path_buf(),
            what: place.what,
            index: place.index,
            column: place.first_column + i,
            value,
        });
    }
    Ok(())
}
