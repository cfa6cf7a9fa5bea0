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

/// A sample type a record can hold.
pub(super) trait Value: Copy + Into<f64> {
    /// Neither NaN nor infinite, tested in the type's own width.
    fn is_finite_value(self) -> bool;
}

impl Value for f32 {
    #[inline(always)]
    fn is_finite_value(self) -> bool {
        self.is_finite()
    }
}

impl Value for f64 {
    #[inline(always)]
    fn is_finite_value(self) -> bool {
        self.is_finite()
    }
}

/// Checks that `values` has `expected` entries, all finite.
#[inline]
pub(super) fn check_record<T: Value>(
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
    if let Some(i) = values.iter().position(|v| !v.is_finite_value()) {
        return Err(WriteError::NonFinite {
            path: place.path.to_path_buf(),
            what: place.what,
            index: place.index,
            column: place.first_column + i,
            value: values[i].into(),
        });
    }
    Ok(())
}
