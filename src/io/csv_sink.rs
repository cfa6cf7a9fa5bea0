//! Streaming CSV tables and atomic JSON documents.

use std::io::Write;
use std::path::Path;

use serde::Serialize;

use super::record_check::{check_record, RecordPlace};
use super::{AtomicFile, WriteError};

/// One output column: a quantity and its unit, written as the header cell
/// `<name>_<unit>` (the project's naming rule: `time_s`, `speed_rpm`,
/// `accel_m_s2`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CsvColumn {
    /// Quantity, e.g. `time`, `accel_x`.
    pub name: String,
    /// Unit spelled out as an identifier, e.g. `s`, `rpm`, `m_s2`.
    pub unit: String,
}

impl CsvColumn {
    /// A column named `name` in `unit`.
    pub fn new(name: impl Into<String>, unit: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            unit: unit.into(),
        }
    }

    /// The header cell, `<name>_<unit>`.
    pub fn header(&self) -> String {
        format!("{}_{}", self.name, self.unit)
    }
}

/// Writes a comma-separated table row by row.
///
/// Values are formatted with `{}`, Rust's shortest representation that
/// parses back to the identical `f64`, so a table read back is bit-exact.
/// Non-finite values are refused (the readers reject them). The file
/// appears at its path only when [`finish`](Self::finish) succeeds.
#[derive(Debug)]
pub struct CsvSink {
    file: AtomicFile,
    columns: usize,
    rows: u64,
}

impl CsvSink {
    /// Start a table with a header row built from `columns`.
    pub fn create(path: &Path, columns: &[CsvColumn]) -> Result<Self, WriteError> {
        let parameter = |rule: String| WriteError::Parameter {
            path: path.to_path_buf(),
            rule,
        };
        if columns.is_empty() {
            return Err(parameter("a table needs at least one column".into()));
        }
        for (i, c) in columns.iter().enumerate() {
            let valid = |s: &str| {
                !s.is_empty() && s.chars().all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
            };
            if !valid(&c.name) || !valid(&c.unit) {
                return Err(parameter(format!(
                    "column {} (`{}` in `{}`): name and unit must be non-empty and use only ASCII letters, digits and `_`",
                    i + 1,
                    c.name,
                    c.unit
                )));
            }
        }
        let mut file = AtomicFile::create(path)?;
        let header: Vec<String> = columns.iter().map(CsvColumn::header).collect();
        if let Err(e) = writeln!(file, "{}", header.join(",")) {
            return Err(file.io_error(e));
        }
        Ok(Self {
            file,
            columns: columns.len(),
            rows: 0,
        })
    }

    /// Append one row, one value per column.
    pub fn write_row(&mut self, row: &[f64]) -> Result<(), WriteError> {
        // Rows are numbered as a spreadsheet shows them: the header is row 1.
        let row_number = self.rows + 2;
        let place = RecordPlace {
            path: self.file.path(),
            what: "row",
            index: row_number,
            first_column: 1,
        };
        check_record(place, row, self.columns)?;
        let mut result = Ok(());
        for (i, value) in row.iter().enumerate() {
            let sep = if i + 1 == row.len() { "\n" } else { "," };
            result = write!(self.file, "{value}{sep}");
            if result.is_err() {
                break;
            }
        }
        if let Err(e) = result {
            return Err(self.file.io_error(e));
        }
        self.rows += 1;
        Ok(())
    }

    /// Data rows written so far (not counting the header).
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Move the finished table into place.
    pub fn finish(self) -> Result<(), WriteError> {
        self.file.commit()
    }
}

/// Write `value` as pretty-printed JSON (with a final newline) atomically.
pub fn write_json<T: Serialize + ?Sized>(path: &Path, value: &T) -> Result<(), WriteError> {
    let mut file = AtomicFile::create(path)?;
    serde_json::to_writer_pretty(&mut file, value).map_err(|source| WriteError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    if let Err(e) = file.write_all(b"\n") {
        return Err(file.io_error(e));
    }
    file.commit()
}
