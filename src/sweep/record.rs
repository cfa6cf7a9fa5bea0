//! The documents a task leaves: a record's JSON beside its WAV, or a
//! failure; and the check that tells a whole record from anything else.

use crate::bearing::Family;
use crate::model::Side;
use crate::simulation::SimulationSpec;

use super::digest::sha256_file;
use super::outcome::AnalysisOutcome;
use super::{Layout, Sweep, Task, TaskParams};

/// `format` of a record's JSON.
pub const RECORD_FORMAT: &str = "axlebox-sweep-record-v1";
/// `format` of a failure document.
pub const FAILURE_FORMAT: &str = "axlebox-sweep-failure-v1";

/// Which sweep a document belongs to.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepStamp {
    /// The sweep's id.
    pub id: String,
    /// The sweep's fingerprint.
    pub fingerprint: String,
}

/// What a record is, for training and scoring: the ground-truth labels.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Labels {
    /// Fault family, or `"none"`.
    #[serde(with = "crate::bearing::or_none")]
    pub fault: Option<Family>,
    /// Fault width, mm (0 when healthy).
    pub fault_size_mm: f64,
    /// Faulty bearing (`None` when healthy).
    pub fault_bearing: Option<Side>,
    /// The order of the fault's line in this variant (`None` when healthy).
    pub expected_fault_order: Option<f64>,
    /// The verdict a perfect analysis gives: the fault's family, or
    /// `"none"`.
    #[serde(with = "crate::bearing::or_none")]
    pub verdict: Option<Family>,
}

/// The record's WAV.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordFile {
    /// File name, beside this JSON.
    pub file: String,
    /// SHA-256 of the file, as `sha256sum` prints it.
    pub sha256: String,
    /// Size, bytes.
    pub bytes: u64,
    /// Sampling rate, Hz.
    pub fs_hz: f64,
    /// Samples per channel.
    pub samples: usize,
    /// Length, s.
    pub duration_s: f64,
}

/// `records/<id>.json`: the sweep's stamp, the task, its labels, the WAV's
/// checksum, the analysis, and what `axlebox simulate` writes beside a
/// record (channels, simulation, model, truth, solver, noise) under the
/// same names, so that `analyze records/<id>.wav --channel NAME` works.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordDoc {
    /// [`RECORD_FORMAT`].
    pub format: String,
    /// The sweep.
    pub sweep: SweepStamp,
    /// The task's position in plan order.
    pub task_index: usize,
    /// The task's id.
    pub task_id: String,
    /// The task's parameters.
    pub parameters: TaskParams,
    /// Ground-truth labels.
    pub labels: Labels,
    /// The WAV and its checksum.
    pub record: RecordFile,
    /// The analysis, when the sweep asks for one.
    pub analysis: Option<AnalysisOutcome>,
    /// Channels in file order.
    pub channels: serde_json::Value,
    /// The simulation, as the sweep states it.
    pub simulation: SimulationSpec,
    /// The model run: variant, rules and SI parameters.
    pub model: serde_json::Value,
    /// Ground truth (theory orders, speed table, fault passages).
    pub truth: serde_json::Value,
    /// Integrator statistics.
    pub solver: serde_json::Value,
    /// Noise standard deviation at full speed per acceleration channel, m/s².
    pub noise_rms_at_max_speed_m_s2: Vec<f64>,
}

/// `failed/<id>.json`: a task that did not produce its record.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FailureDoc {
    /// [`FAILURE_FORMAT`].
    pub format: String,
    /// The sweep.
    pub sweep: SweepStamp,
    /// The task's position in plan order.
    pub task_index: usize,
    /// The task's id.
    pub task_id: String,
    /// The task's parameters.
    pub parameters: TaskParams,
    /// Where it failed: `simulation` (refused or diverged), `record`
    /// (writing or reading the files) or `analysis`.
    pub stage: String,
    /// The error, one line.
    pub error: String,
}

/// How far [`inspect`] checks a record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Depth {
    /// The JSON, and the WAV's presence and size.
    Size,
    /// Also the WAV's SHA-256 against the JSON (reads every byte).
    Checksum,
}

/// What `records/` holds for a task.
#[derive(Debug, Clone, PartialEq)]
pub enum RecordState {
    /// A whole record of this task.
    Valid(Box<RecordDoc>),
    /// Nothing.
    Absent,
    /// Something that is not a whole record of this task, and why.
    Invalid(String),
}

/// Inspects the record of `task` in `layout`.
pub fn inspect(layout: &Layout, sweep: &Sweep, task: &Task, depth: Depth) -> RecordState {
    let (json, wav) = (layout.record_json(&task.id), layout.record_wav(&task.id));
    let text = match std::fs::read_to_string(&json) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return if wav.exists() {
                RecordState::Invalid("a WAV without its JSON".into())
            } else {
                RecordState::Absent
            };
        }
        Err(e) => return RecordState::Invalid(format!("its JSON cannot be read: {e}")),
    };
    let doc: RecordDoc = match serde_json::from_str(&text) {
        Ok(doc) => doc,
        Err(e) => return RecordState::Invalid(format!("its JSON is not a record: {e}")),
    };
    if doc.format != RECORD_FORMAT {
        return RecordState::Invalid(format!("its JSON has format `{}`", doc.format));
    }
    if doc.sweep.fingerprint != sweep.fingerprint {
        return RecordState::Invalid(format!("it belongs to sweep `{}`", doc.sweep.id));
    }
    if doc.task_id != task.id || doc.task_index != task.index || doc.parameters != task.params {
        return RecordState::Invalid("its JSON describes another task".into());
    }
    let bytes = match std::fs::metadata(&wav) {
        Ok(m) => m.len(),
        Err(_) => return RecordState::Invalid("its WAV is missing".into()),
    };
    if bytes != doc.record.bytes {
        return RecordState::Invalid(format!(
            "its WAV is {bytes} bytes, its JSON says {}",
            doc.record.bytes
        ));
    }
    if depth == Depth::Checksum {
        match sha256_file(&wav) {
            Ok((digest, _)) if digest == doc.record.sha256 => {}
            Ok(_) => return RecordState::Invalid("its WAV's SHA-256 differs from its JSON".into()),
            Err(e) => return RecordState::Invalid(format!("its WAV cannot be read: {e}")),
        }
    }
    RecordState::Valid(Box::new(doc))
}

/// The failure document of `task`, when there is a readable one.
pub fn read_failure(layout: &Layout, sweep: &Sweep, task: &Task) -> Option<FailureDoc> {
    let text = std::fs::read_to_string(layout.failed_json(&task.id)).ok()?;
    let doc: FailureDoc = serde_json::from_str(&text).ok()?;
    (doc.sweep.fingerprint == sweep.fingerprint && doc.task_id == task.id).then_some(doc)
}
