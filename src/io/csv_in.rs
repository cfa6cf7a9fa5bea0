//! Delimited-text input (CSV, TSV, whitespace-separated ASCII such as the
//! IMS snapshots), one column at a time.

use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::Path;

use super::recording::reconcile_rate;
use super::time_axis::{rate_from_times, TIME_RATE_REL_TOL};
use super::{ChannelSelector, ReadOptions, Recording, RecordingError};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Delimiter {
    Comma,
    Semicolon,
    Tab,
    /// Runs of spaces.
    Blanks,
}

impl Delimiter {
    /// Tab, then semicolon (which a decimal-comma locale pairs with), then
    /// comma; otherwise runs of spaces. Cells are trimmed, so spaces padding
    /// a tab- or comma-separated cell are harmless.
    fn detect(line: &str) -> Self {
        if line.contains('\t') {
            Self::Tab
        } else if line.contains(';') {
            Self::Semicolon
        } else if line.contains(',') {
            Self::Comma
        } else {
            Self::Blanks
        }
    }

    /// The trimmed, unquoted cells of `line`.
    fn cells(self, line: &str) -> impl Iterator<Item = &str> {
        let blanks = self == Self::Blanks;
        line.split(move |c: char| match self {
            Self::Comma => c == ',',
            Self::Semicolon => c == ';',
            Self::Tab => c == '\t',
            Self::Blanks => c.is_whitespace(),
        })
        .filter(move |c| !(blanks && c.is_empty()))
        .map(unquote)
    }
}

fn unquote(cell: &str) -> &str {
    let c = cell.trim();
    c.strip_prefix('"')
        .and_then(|c| c.strip_suffix('"'))
        .unwrap_or(c)
}

/// Is a header cell the time axis?
fn is_time_column(name: &str) -> bool {
    let n = name.trim().to_ascii_lowercase();
    n == "time_s" || n == "time [s]" || n == "time (s)"
}

/// `accel [g]` → `Some("g")`.
fn bracketed_unit(name: &str) -> Option<String> {
    let n = name.trim();
    let inner = n.strip_suffix(']')?.rsplit_once('[')?.1.trim();
    (!inner.is_empty()).then(|| inner.to_string())
}

/// What the first non-blank line says about the file.
struct Layout {
    delimiter: Delimiter,
    /// Column names, when the first row is a header.
    header: Option<Vec<String>>,
    /// Cells per row.
    width: usize,
    time_column: Option<usize>,
}

impl Layout {
    /// Columns that are signals, in file order (`time_s` excluded).
    fn data_columns(&self) -> Vec<usize> {
        (0..self.width)
            .filter(|&c| Some(c) != self.time_column)
            .collect()
    }

    fn names(&self) -> Vec<String> {
        let data = self.data_columns();
        match &self.header {
            Some(h) => data.iter().map(|&c| h[c].clone()).collect(),
            None => (0..data.len()).map(|i| i.to_string()).collect(),
        }
    }
}

/// Line reader that counts lines and skips blank ones.
struct Lines {
    reader: BufReader<File>,
    buf: String,
    line: usize,
}

impl Lines {
    fn open(path: &Path) -> Result<Self, RecordingError> {
        let file = File::open(path).map_err(|source| RecordingError::Open {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(Self {
            reader: BufReader::new(file),
            buf: String::new(),
            line: 0,
        })
    }

    /// The next non-blank line (1-based number, text without line end).
    fn next(&mut self, path: &Path) -> Result<Option<(usize, &str)>, RecordingError> {
        loop {
            self.buf.clear();
            self.line += 1;
            let n = self.reader.read_line(&mut self.buf).map_err(|e| {
                let rule = if e.kind() == std::io::ErrorKind::InvalidData {
                    "not valid UTF-8 text".to_string()
                } else {
                    format!("read failed: {e}")
                };
                text_error(path, self.line, None, rule)
            })?;
            if n == 0 {
                return Ok(None);
            }
            if !self.buf.trim().is_empty() {
                let text = self.buf.trim_end_matches(['\n', '\r']);
                return Ok(Some((self.line, text)));
            }
        }
    }
}

pub(super) fn text_error(
    path: &Path,
    line: usize,
    column: Option<usize>,
    rule: String,
) -> RecordingError {
    RecordingError::Text {
        path: path.to_path_buf(),
        line,
        column,
        rule,
    }
}

/// Open the file and read its first non-blank line.
fn layout(
    path: &Path,
    lines: &mut Lines,
) -> Result<(Layout, Option<Vec<f64>>, usize), RecordingError> {
    let Some((line, text)) = lines.next(path)? else {
        return Err(RecordingError::Empty {
            path: path.to_path_buf(),
            what: "the file has no non-blank line",
        });
    };
    // Spreadsheet exports often start with a UTF-8 byte-order mark.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let delimiter = Delimiter::detect(text);
    let cells: Vec<&str> = delimiter.cells(text).collect();
    let numbers: Option<Vec<f64>> = cells.iter().map(|c| c.parse::<f64>().ok()).collect();
    let (header, first_row) = match numbers {
        Some(row) => (None, Some(row)),
        None => {
            let names: Vec<String> = cells.iter().map(|c| c.to_string()).collect();
            for (i, n) in names.iter().enumerate() {
                if n.is_empty() {
                    return Err(text_error(
                        path,
                        line,
                        Some(i + 1),
                        "empty column name in the header".into(),
                    ));
                }
                if names[..i].contains(n) {
                    return Err(text_error(
                        path,
                        line,
                        Some(i + 1),
                        format!("duplicate column name `{n}`"),
                    ));
                }
            }
            (Some(names), None)
        }
    };
    let time_columns: Vec<usize> = header
        .iter()
        .flat_map(|h| {
            h.iter()
                .enumerate()
                .filter(|(_, n)| is_time_column(n))
                .map(|(i, _)| i)
        })
        .collect();
    if time_columns.len() > 1 {
        return Err(text_error(
            path,
            line,
            Some(time_columns[1] + 1),
            "second time_s column".into(),
        ));
    }
    let layout = Layout {
        delimiter,
        width: cells.len(),
        header,
        time_column: time_columns.first().copied(),
    };
    if layout.data_columns().is_empty() {
        return Err(text_error(
            path,
            line,
            None,
            "no data column besides time_s".into(),
        ));
    }
    Ok((layout, first_row, line))
}

/// Data column names (or indices as text when there is no header).
pub(super) fn channels(path: &Path) -> Result<Vec<String>, RecordingError> {
    let mut lines = Lines::open(path)?;
    Ok(layout(path, &mut lines)?.0.names())
}

/// Read one data column; see [`super::read_recording`].
pub(super) fn read(path: &Path, opts: &ReadOptions) -> Result<Recording, RecordingError> {
    let mut lines = Lines::open(path)?;
    let (layout, first_row, first_line) = layout(path, &mut lines)?;
    let data = layout.data_columns();
    let names = layout.names();
    let index = match &opts.channel {
        None => 0,
        Some(ChannelSelector::Index(i)) if *i < data.len() => *i,
        Some(ChannelSelector::Name(n)) if names.contains(n) => {
            names.iter().position(|x| x == n).unwrap_or(0)
        }
        Some(sel) => {
            return Err(RecordingError::UnknownChannel {
                path: path.to_path_buf(),
                requested: sel.to_string(),
                available: describe_channels(&names),
            })
        }
    };
    let column = data[index];

    let mut samples = Vec::new();
    let mut times = Vec::new();
    let mut lines_of_rows = Vec::new(); // only kept with a time column
    let mut take = |line: usize, row: &[f64]| -> Result<(), RecordingError> {
        let value = row[column];
        if !value.is_finite() {
            return Err(RecordingError::NonFinite {
                path: path.to_path_buf(),
                location: format!("line {line}, column {}", column + 1),
                value,
            });
        }
        samples.push(value);
        if let Some(tc) = layout.time_column {
            let t = row[tc];
            if !t.is_finite() {
                return Err(RecordingError::NonFinite {
                    path: path.to_path_buf(),
                    location: format!("line {line}, column {} (time_s)", tc + 1),
                    value: t,
                });
            }
            times.push(t);
            lines_of_rows.push(line);
        }
        Ok(())
    };
    if let Some(row) = &first_row {
        take(first_line, row)?;
    }
    let mut row = vec![0.0; layout.width];
    while let Some((line, text)) = lines.next(path)? {
        let mut width = 0;
        for (c, cell) in layout.delimiter.cells(text).enumerate() {
            width = c + 1;
            let Some(slot) = row.get_mut(c) else {
                continue; // counted, reported below
            };
            *slot = cell.parse().map_err(|_| {
                text_error(path, line, Some(c + 1), format!("`{cell}` is not a number"))
            })?;
        }
        if width != layout.width {
            return Err(text_error(
                path,
                line,
                None,
                format!("row has {width} cells, the first row has {}", layout.width),
            ));
        }
        take(line, &row)?;
    }
    if samples.is_empty() {
        return Err(RecordingError::Empty {
            path: path.to_path_buf(),
            what: "the header is followed by no data row",
        });
    }
    let stored = match layout.time_column {
        Some(_) => Some((
            rate_from_times(path, &times, &lines_of_rows)?,
            "time_s column",
        )),
        None => None,
    };
    let fs_hz = reconcile_rate(path, stored, opts.fs_hz, TIME_RATE_REL_TOL, || {
        "the file has no time_s column".into()
    })?;
    let name = layout.header.as_ref().map(|h| h[column].clone());
    Ok(Recording {
        path: path.to_path_buf(),
        channel: name.clone().unwrap_or_else(|| index.to_string()),
        fs_hz,
        samples,
        unit: name.as_deref().and_then(bracketed_unit),
    })
}

fn describe_channels(names: &[String]) -> String {
    let listed: Vec<String> = names
        .iter()
        .enumerate()
        .map(|(i, n)| {
            if n == &i.to_string() {
                n.clone()
            } else {
                format!("{i} = `{n}`")
            }
        })
        .collect();
    listed.join(", ")
}
