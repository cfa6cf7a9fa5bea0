//! MATLAB level-5 (v5 … v7, not v7.3/HDF5) MAT-file input through `matrw`.
//!
//! # References
//! - The MathWorks, "MAT-File Format", MATLAB documentation (level 5:
//!   128-byte header, tagged data elements, miMATRIX / miCOMPRESSED).

use std::path::Path;

use matrw::{MatFile, MatVariable, MatlabType};

use super::recording::{first_non_finite, reconcile_rate, STORED_RATE_REL_TOL};
use super::{ReadOptions, Recording, RecordingError};

/// Suffix of the CWRU drive-end accelerometer variables (`X105_DE_time`),
/// the default signal when `var` is absent.
const DRIVE_END_SUFFIX: &str = "_DE_time";

/// Scalar fields that store the sample rate next to a signal, in order of
/// preference. MFPT files keep it in `bearing.sr`.
const RATE_FIELDS: [&str; 3] = ["sr", "fs", "fs_hz"];

/// MAT-file header length (text, subsystem offset, version, endian).
const HEADER_BYTES: usize = 128;
/// Byte range of the subsystem-data offset inside the header.
const SUBSYSTEM_OFFSET: std::ops::Range<usize> = 116..124;
/// Byte range of the version flag inside the header.
const VERSION_FIELD: std::ops::Range<usize> = 124..126;
/// The descriptive text matrw requires at the start of a level-5 file.
const HEADER_TEXT: &[u8] = b"MATLAB 5.0 MAT-file, ";

/// A variable as seen through its dotted path.
struct Entry<'a> {
    path: String,
    var: &'a MatVariable,
    /// Fields (or top-level variables) next to it, for the rate lookup.
    siblings: Vec<(&'a str, &'a MatVariable)>,
}

fn load(path: &Path) -> Result<MatFile, RecordingError> {
    let mut bytes = std::fs::read(path).map_err(|source| RecordingError::Open {
        path: path.to_path_buf(),
        source,
    })?;
    let mat_error = |reason: String| RecordingError::Mat {
        path: path.to_path_buf(),
        reason,
    };
    if bytes.len() < HEADER_BYTES {
        return Err(mat_error(format!(
            "{} bytes, shorter than the {HEADER_BYTES}-byte header",
            bytes.len()
        )));
    }
    if !bytes.starts_with(b"MATLAB") {
        return Err(mat_error("no `MATLAB` header text".into()));
    }
    // Version 0x0100 (bytes 124..126 in the file's byte order) is the
    // level-5 format used up to v7; v7.3 files are HDF5 (version 0x0200).
    match &bytes[VERSION_FIELD] {
        [0x01, 0x00] | [0x00, 0x01] => {}
        [0x02, 0x00] | [0x00, 0x02] => {
            return Err(mat_error(
                "MATLAB v7.3 (HDF5) files are not supported; save with -v7".into(),
            ))
        }
        v => {
            return Err(mat_error(format!(
                "unknown MAT-file version bytes {:#04x} {:#04x}",
                v[0], v[1]
            )))
        }
    }
    // The text field is free-form descriptive text (MAT-File Format, p. 1-6)
    // and writers differ ("MAT-file, Platform" from MATLAB, "MAT-file
    // Platform" from SciPy); matrw 0.1.4 insists on MATLAB's exact prefix,
    // so the text is replaced by it before parsing.
    bytes[..HEADER_TEXT.len()].copy_from_slice(HEADER_TEXT);
    bytes[HEADER_TEXT.len()..SUBSYSTEM_OFFSET.start].fill(b' ');
    // Data after the subsystem offset holds MATLAB objects that matrw does
    // not parse (its own file loader skips it the same way).
    let mut offset_bytes = [0u8; 8];
    offset_bytes.copy_from_slice(&bytes[SUBSYSTEM_OFFSET]);
    let subsystem = u64::from_le_bytes(offset_bytes);
    let end = usize::try_from(subsystem)
        .ok()
        .filter(|&o| o > HEADER_BYTES && o < bytes.len())
        .unwrap_or(bytes.len());
    let data = &bytes[..end];
    // matrw 0.1.4 unwraps internally on some malformed inputs; a corrupt
    // file must give an error, not abort the caller.
    let parsed = std::panic::catch_unwind(|| matrw::load_matfile_from_u8(data));
    match parsed {
        Ok(Ok(mat)) => Ok(mat),
        Ok(Err(e)) => Err(mat_error(describe(&e))),
        Err(_) => Err(mat_error("malformed data (the parser gave up)".into())),
    }
}

/// One plain line for a matrw error (binrw wraps its errors in a
/// multi-line, colour-coded backtrace).
fn describe(e: &matrw::MatrwError) -> String {
    let text = match e {
        matrw::MatrwError::BinrwError(b) => {
            let cause = b.root_cause();
            if cause.is_eof() {
                "file ends inside a data element (truncated?)".to_string()
            } else {
                format!("malformed data: {cause}")
            }
        }
        other => other.to_string(),
    };
    let plain: String = text
        .split('\x1b')
        .enumerate()
        .map(|(i, part)| match (i, part.find('m')) {
            // Drop the `[...m` of each ANSI colour sequence.
            (0, _) | (_, None) => part,
            (_, Some(end)) => &part[end + 1..],
        })
        .collect();
    plain.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Every variable and struct field, depth first, with dotted paths.
fn entries(mat: &MatFile) -> Vec<Entry<'_>> {
    let top: Vec<(&str, &MatVariable)> = mat.iter().map(|(k, v)| (k.as_str(), v)).collect();
    let mut out = Vec::new();
    for &(name, var) in &top {
        walk(name.to_string(), var, &top, &mut out);
    }
    out
}

fn walk<'a>(
    path: String,
    var: &'a MatVariable,
    siblings: &[(&'a str, &'a MatVariable)],
    out: &mut Vec<Entry<'a>>,
) {
    let var = match var {
        MatVariable::Compressed(c) => &*c.value,
        v => v,
    };
    out.push(Entry {
        path: path.clone(),
        var,
        siblings: siblings.to_vec(),
    });
    let fields: Vec<(&'a str, &'a MatVariable)> = match var {
        MatVariable::Structure(s) => struct_fields(s),
        // A 1x1 struct array is addressed like a struct.
        MatVariable::StructureArray(a) if a.value.len() == 1 => match &a.value[0] {
            MatVariable::Structure(s) => struct_fields(s),
            _ => Vec::new(),
        },
        _ => Vec::new(),
    };
    for &(name, field) in &fields {
        walk(format!("{path}.{name}"), field, &fields, out);
    }
}

fn struct_fields(s: &matrw::Structure) -> Vec<(&str, &MatVariable)> {
    s.value.iter().map(|(k, v)| (k.as_str(), v)).collect()
}

/// Real numeric data as `f64`, or why not.
fn numeric_values(var: &MatVariable) -> Result<(Vec<usize>, Vec<f64>), String> {
    let MatVariable::NumericArray(a) = var else {
        return Err(format!("is a {}, not a numeric array", kind(var)));
    };
    if a.value_cmp.is_some() {
        return Err("is complex; only real signals are supported".into());
    }
    let values: Vec<f64> = match &a.value {
        MatlabType::F64(v) => v.clone(),
        MatlabType::F32(v) => v.iter().map(|&x| f64::from(x)).collect(),
        MatlabType::I8(v) => v.iter().map(|&x| f64::from(x)).collect(),
        MatlabType::U8(v) => v.iter().map(|&x| f64::from(x)).collect(),
        MatlabType::I16(v) => v.iter().map(|&x| f64::from(x)).collect(),
        MatlabType::U16(v) => v.iter().map(|&x| f64::from(x)).collect(),
        MatlabType::I32(v) => v.iter().map(|&x| f64::from(x)).collect(),
        MatlabType::U32(v) => v.iter().map(|&x| f64::from(x)).collect(),
        // 64-bit integers above 2^53 lose precision; signals never get there.
        MatlabType::I64(v) => v.iter().map(|&x| x as f64).collect(),
        MatlabType::U64(v) => v.iter().map(|&x| x as f64).collect(),
        MatlabType::UTF8(_) | MatlabType::UTF16(_) => return Err("is text, not numbers".into()),
        MatlabType::BOOL(_) => return Err("is logical, not numbers".into()),
    };
    Ok((a.dim.clone(), values))
}

fn kind(var: &MatVariable) -> &'static str {
    match var {
        MatVariable::NumericArray(_) => "numeric array",
        MatVariable::SparseArray(_) => "sparse array",
        MatVariable::StructureArray(_) => "struct array",
        MatVariable::Structure(_) => "struct",
        MatVariable::CellArray(_) => "cell array",
        _ => "unsupported object",
    }
}

/// A numeric vector: at most one dimension longer than 1, at least 2 values.
fn is_vector(dim: &[usize], len: usize) -> bool {
    len >= 2 && dim.iter().filter(|&&d| d > 1).count() == 1
}

fn signal_candidates<'e>(entries: &'e [Entry<'_>]) -> Vec<&'e Entry<'e>> {
    entries
        .iter()
        .filter(|e| matches!(numeric_values(e.var), Ok((dim, v)) if is_vector(&dim, v.len())))
        .collect()
}

fn list(names: impl Iterator<Item = String>) -> String {
    let v: Vec<String> = names.collect();
    if v.is_empty() {
        "none".into()
    } else {
        v.join(", ")
    }
}

/// Numeric vector variables, as dotted paths.
pub(super) fn channels(path: &Path) -> Result<Vec<String>, RecordingError> {
    let mat = load(path)?;
    let entries = entries(&mat);
    Ok(signal_candidates(&entries)
        .iter()
        .map(|e| e.path.clone())
        .collect())
}

/// Read the `var` vector, or the default one; see [`super::read_recording`].
pub(super) fn read(path: &Path, opts: &ReadOptions) -> Result<Recording, RecordingError> {
    let mat = load(path)?;
    let entries = entries(&mat);
    let entry = match &opts.var {
        Some(name) => entries.iter().find(|e| &e.path == name).ok_or_else(|| {
            RecordingError::UnknownVariable {
                path: path.to_path_buf(),
                var: name.clone(),
                available: list(
                    entries
                        .iter()
                        .map(|e| format!("{} ({})", e.path, kind(e.var))),
                ),
            }
        })?,
        None => default_entry(path, &entries)?,
    };
    let bad = |rule: String| RecordingError::BadVariable {
        path: path.to_path_buf(),
        var: entry.path.clone(),
        rule,
    };
    let (dim, samples) = numeric_values(entry.var).map_err(bad)?;
    if samples.is_empty() {
        return Err(RecordingError::Empty {
            path: path.to_path_buf(),
            what: "the variable is empty",
        });
    }
    if !is_vector(&dim, samples.len()) {
        let shape: Vec<String> = dim.iter().map(|d| d.to_string()).collect();
        return Err(bad(format!("is {}, not a vector", shape.join("x"))));
    }
    first_non_finite(path, &samples, |i| {
        format!("variable `{}`, sample {i} (0-based)", entry.path)
    })?;
    let stored = stored_rate(entry);
    let fs_hz = reconcile_rate(path, stored, opts.fs_hz, STORED_RATE_REL_TOL, || {
        format!(
            "no `sr`/`fs`/`fs_hz` scalar is stored next to `{}` (CWRU files never store one: their 12k sets are 12000 Hz, 48k sets 48000 Hz)",
            entry.path
        )
    })?;
    Ok(Recording {
        path: path.to_path_buf(),
        channel: entry.path.clone(),
        fs_hz,
        samples,
        unit: None,
    })
}

/// Without `var`: the one `*_DE_time` vector, else the only vector.
fn default_entry<'e>(
    path: &Path,
    entries: &'e [Entry<'e>],
) -> Result<&'e Entry<'e>, RecordingError> {
    let candidates = signal_candidates(entries);
    let drive_end: Vec<&&Entry> = candidates
        .iter()
        .filter(|e| e.path.ends_with(DRIVE_END_SUFFIX))
        .collect();
    let names = || list(candidates.iter().map(|e| e.path.clone()));
    match (drive_end.as_slice(), candidates.as_slice()) {
        ([one], _) => Ok(one),
        ([], [only]) => Ok(only),
        ([], []) => Err(RecordingError::VariableNotChosen {
            path: path.to_path_buf(),
            reason: "the file holds no numeric vector",
            candidates: names(),
        }),
        _ => Err(RecordingError::VariableNotChosen {
            path: path.to_path_buf(),
            reason: "several numeric vectors and not exactly one `*_DE_time`",
            candidates: names(),
        }),
    }
}

/// A positive scalar named like a sample rate next to the signal.
fn stored_rate(entry: &Entry<'_>) -> Option<(f64, &'static str)> {
    RATE_FIELDS.iter().find_map(|&field| {
        let (_, var) = entry.siblings.iter().find(|(n, _)| *n == field)?;
        let (_, v) = numeric_values(var).ok()?;
        match v.as_slice() {
            [rate] => Some((*rate, "stored sample rate")),
            _ => None,
        }
    })
}
