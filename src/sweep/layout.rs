//! The output directory of a sweep.
//!
//! ```text
//! DIR/sweep.json          the sweep (definition and fingerprint), written once
//! DIR/records/<id>.wav    the records, each with its JSON; only whole,
//! DIR/records/<id>.json   checksummed records ever appear here
//! DIR/failed/<id>.json    tasks that failed, with the error
//! DIR/work/<id>/          a task's files while it runs (and its lock)
//! DIR/logs/<id>.json      where, when and at what cost each task last ran
//! DIR/manifest.csv        `sweep merge`: one row per record
//! DIR/timings.csv         `sweep merge`: one row per run log
//! ```
//!
//! Everything under `records/` and `manifest.csv` depends on the sweep
//! alone, never on the shard layout, host or time of the run; what does
//! (wall and CPU time, host, shard) lives in `logs/` and `timings.csv`.

use std::path::{Path, PathBuf};

use super::{Sweep, SweepError, SweepFile};
use crate::io::write_json;

/// Name of the marker that says which sweep a directory holds.
const MARKER: &str = "sweep.json";
/// `format` of the marker.
const MARKER_FORMAT: &str = "axlebox-sweep-v1";

/// The marker document.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Marker {
    format: String,
    fingerprint: String,
    tasks: usize,
    sweep: SweepFile,
}

/// Paths of a sweep's output directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    root: PathBuf,
}

impl Layout {
    /// The layout under `root`.
    pub fn new(root: &Path) -> Self {
        Self {
            root: root.to_path_buf(),
        }
    }

    /// The directory itself.
    pub fn root(&self) -> &Path {
        &self.root
    }
    /// `records/`.
    pub fn records(&self) -> PathBuf {
        self.root.join("records")
    }
    /// `failed/`.
    pub fn failed(&self) -> PathBuf {
        self.root.join("failed")
    }
    /// `work/`.
    pub fn work(&self) -> PathBuf {
        self.root.join("work")
    }
    /// `logs/`.
    pub fn logs(&self) -> PathBuf {
        self.root.join("logs")
    }
    /// A record's WAV.
    pub fn record_wav(&self, id: &str) -> PathBuf {
        self.records().join(format!("{id}.wav"))
    }
    /// A record's JSON.
    pub fn record_json(&self, id: &str) -> PathBuf {
        self.records().join(format!("{id}.json"))
    }
    /// A failed task's document.
    pub fn failed_json(&self, id: &str) -> PathBuf {
        self.failed().join(format!("{id}.json"))
    }
    /// A task's run log.
    pub fn log_json(&self, id: &str) -> PathBuf {
        self.logs().join(format!("{id}.json"))
    }
    /// A task's scratch directory.
    pub fn work_dir(&self, id: &str) -> PathBuf {
        self.work().join(id)
    }
    /// A task's lock file.
    pub fn lock(&self, id: &str) -> PathBuf {
        self.work().join(format!("{id}.lock"))
    }
    /// `manifest.csv`.
    pub fn manifest(&self) -> PathBuf {
        self.root.join("manifest.csv")
    }
    /// `timings.csv`.
    pub fn timings(&self) -> PathBuf {
        self.root.join("timings.csv")
    }
    fn marker(&self) -> PathBuf {
        self.root.join(MARKER)
    }

    /// Checks that the directory can take `sweep`'s records: absent, empty
    /// of records, or holding this sweep. Writes nothing.
    pub fn check(&self, sweep: &Sweep) -> Result<(), SweepError> {
        let refuse = |rule: String| SweepError::Occupied {
            path: self.root.clone(),
            rule,
        };
        if !self.root.exists() {
            return Ok(());
        }
        if !self.root.is_dir() {
            return Err(SweepError::Directory {
                path: self.root.clone(),
                rule: "is not a directory".into(),
            });
        }
        match self.read_marker()? {
            Some(marker) if marker.fingerprint == sweep.fingerprint => Ok(()),
            Some(marker) => Err(refuse(format!(
                "holds the records of sweep `{}` (fingerprint {}), not of `{}` ({}): a \
                 changed sweep file is another sweep",
                marker.sweep.id,
                &marker.fingerprint[..marker.fingerprint.len().min(12)],
                sweep.file.id,
                &sweep.fingerprint[..12]
            ))),
            None if has_entries(&self.records()) => Err(refuse(format!(
                "has a records/ directory but no {MARKER}: not an axlebox sweep's output"
            ))),
            None => Ok(()),
        }
    }

    /// Creates the directories and, once, the marker (after [`Self::check`]).
    pub fn prepare(&self, sweep: &Sweep) -> Result<(), SweepError> {
        for dir in [self.records(), self.failed(), self.work(), self.logs()] {
            std::fs::create_dir_all(&dir).map_err(SweepError::io(&dir, "create directory"))?;
        }
        if !self.marker().exists() {
            let marker = Marker {
                format: MARKER_FORMAT.into(),
                fingerprint: sweep.fingerprint.clone(),
                tasks: sweep.tasks.len(),
                sweep: sweep.file.clone(),
            };
            write_json(&self.marker(), &marker)?;
        }
        Ok(())
    }

    /// The layout under `root` and the sweep its marker holds.
    pub fn open(root: &Path) -> Result<(Self, Sweep), SweepError> {
        let layout = Self::new(root);
        let marker = layout.read_marker()?.ok_or_else(|| SweepError::NotASweep {
            path: root.to_path_buf(),
            marker: MARKER,
        })?;
        let path = layout.marker();
        let sweep = Sweep::new(marker.sweep, &path, None)?;
        if sweep.fingerprint != marker.fingerprint {
            return Err(SweepError::Directory {
                path,
                rule: "its sweep does not match its fingerprint: the file was edited, or \
                       written by another axlebox version"
                    .into(),
            });
        }
        Ok((layout, sweep))
    }

    fn read_marker(&self) -> Result<Option<Marker>, SweepError> {
        let path = self.marker();
        let text = match std::fs::read_to_string(&path) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(SweepError::io(&path, "read")(e)),
        };
        let marker: Marker = serde_json::from_str(&text).map_err(|e| SweepError::Directory {
            path: path.clone(),
            rule: format!("is not a sweep marker: {e}"),
        })?;
        if marker.format != MARKER_FORMAT {
            return Err(SweepError::Directory {
                path,
                rule: format!(
                    "has format `{}`; this axlebox reads `{MARKER_FORMAT}`",
                    marker.format
                ),
            });
        }
        Ok(Some(marker))
    }
}

fn has_entries(dir: &Path) -> bool {
    std::fs::read_dir(dir).is_ok_and(|mut entries| entries.next().is_some())
}
