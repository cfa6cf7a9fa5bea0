//! The sweep file format and its loader.
//!
//! ```toml
//! id = "fault-snr"                 # must equal the file name without .toml
//! title = "Verdicts against noise"
//!
//! [simulation]                     # a case's [simulation] table, complete;
//! bearing = "crh-axlebox"          # its seed is the sweep seed
//! fault = "none"
//! speed = { profile = "polynomial", coefficients_rpm = [500.0, 1500.0] }
//! duration_s = 2.0
//! fs_hz = 51200.0
//! seed = 2024
//!
//! [axes]                           # each replaces its [simulation] field
//! fault = ["none", "outer", "inner", "roller"]
//! snr_db = [20.0, 10.0, 0.0, -10.0]
//! replicates = 3
//!
//! [analysis]                       # optional: see `SweepAnalysis`
//! orders = "true-speed"
//! ```

use std::path::{Path, PathBuf};

use crate::io::{parse_toml, read_text, InputFileError};
use crate::simulation::SimulationSpec;
use crate::speed::SpeedSpec;

use super::digest::sha256_hex;
use super::{Axes, SweepAnalysis, SweepError, Task};

/// First line of the text the fingerprint is the digest of.
const FINGERPRINT_SCHEME: &str = "axlebox-sweep-v1";

/// A sweep file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Identifier; must equal the file name without `.toml`.
    pub id: String,
    /// One-line title (shown in the report).
    pub title: String,
    /// What the reader should know.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub notes: Option<String>,
    /// The base simulation, with the sweep seed.
    pub simulation: SimulationSpec,
    /// The axes (none: one task, the base simulation).
    #[serde(default)]
    pub axes: Axes,
    /// What runs on each record.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis: Option<SweepAnalysis>,
}

/// A checked sweep and its tasks in plan order.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The file as read.
    pub file: SweepFile,
    /// Where it was read from.
    pub path: PathBuf,
    /// Directory a tabulated speed's relative path is read from (the sweep
    /// file's); `None` for a sweep read back from an output directory,
    /// which runs nothing.
    pub source_dir: Option<PathBuf>,
    /// SHA-256 of the sweep's id, base simulation, axes and analysis:
    /// what an output directory's records must carry.
    pub fingerprint: String,
    /// The tasks.
    pub tasks: Vec<Task>,
}

/// Reads, parses and checks a sweep file.
pub fn load_sweep(path: &Path) -> Result<Sweep, SweepError> {
    let text = read_text(path, "sweep file")?;
    let file: SweepFile = parse_toml(path, &text)?;
    // A NaN or an infinity can never run, and would not survive the JSON
    // the output directory keeps the sweep in.
    if let Some((key, v)) = text
        .parse::<toml::Table>()
        .ok()
        .and_then(|t| non_finite(&toml::Value::Table(t), String::new()))
    {
        let rule = format!("is {v}; every number of a sweep file must be finite");
        return Err(InputFileError::invalid(path, key, rule).into());
    }
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
    if file.id != stem {
        let rule = format!("is `{}` but the file is `{stem}.toml`", file.id);
        return Err(InputFileError::invalid(path, "id", rule).into());
    }
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Sweep::new(file, path, Some(dir))
}

/// The first NaN or infinite number under `value` and its key path
/// (`axes.snr_db[1]`).
fn non_finite(value: &toml::Value, path: String) -> Option<(String, f64)> {
    match value {
        toml::Value::Float(v) if !v.is_finite() => Some((path, *v)),
        toml::Value::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, v)| non_finite(v, format!("{path}[{i}]"))),
        toml::Value::Table(table) => table.iter().find_map(|(k, v)| {
            let key = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            non_finite(v, key)
        }),
        _ => None,
    }
}

impl Sweep {
    /// Checks `file` (read from `path`) and expands its tasks.
    pub fn new(
        file: SweepFile,
        path: &Path,
        source_dir: Option<PathBuf>,
    ) -> Result<Self, SweepError> {
        let invalid = |(key, rule): (String, String)| {
            SweepError::from(InputFileError::invalid(path, key, rule))
        };
        let id_ok = !file.id.is_empty()
            && file
                .id
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b"-_.".contains(&b));
        if !id_ok {
            return Err(invalid((
                "id".into(),
                format!(
                    "is `{}`; use letters, digits, '-', '_' and '.' only",
                    file.id
                ),
            )));
        }
        if let Some(analysis) = &file.analysis {
            analysis.validate().map_err(invalid)?;
        }
        let tasks = file.axes.expand(&file.simulation).map_err(invalid)?;
        let fingerprint = fingerprint(&file);
        Ok(Self {
            file,
            path: path.to_path_buf(),
            source_dir,
            fingerprint,
            tasks,
        })
    }

    /// The simulation of `task` as it runs: a tabulated speed's relative
    /// path is read from the sweep file's directory. (Records keep the
    /// task's own spec, so that they do not depend on where the sweep was
    /// run from.)
    pub fn runnable_spec(&self, task: &Task) -> SimulationSpec {
        let mut spec = task.spec.clone();
        if let (SpeedSpec::Table { path }, Some(dir)) = (&mut spec.speed, &self.source_dir) {
            if path.is_relative() {
                *path = dir.join(&*path);
            }
        }
        spec
    }
}

/// The fingerprint of a sweep: id, base simulation, axes and analysis (not
/// the title or notes, which change no record).
fn fingerprint(file: &SweepFile) -> String {
    #[derive(serde::Serialize)]
    struct Identity<'a> {
        id: &'a str,
        simulation: &'a SimulationSpec,
        axes: &'a Axes,
        analysis: &'a Option<SweepAnalysis>,
    }
    let identity = Identity {
        id: &file.id,
        simulation: &file.simulation,
        axes: &file.axes,
        analysis: &file.analysis,
    };
    let json = serde_json::to_string(&identity).expect("plain data serialises");
    sha256_hex(format!("{FINGERPRINT_SCHEME}\n{json}\n").as_bytes())
}
