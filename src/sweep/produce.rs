//! One task's record: simulated, hashed and analysed in its `work/<id>/`,
//! then published into `records/`, WAV first and JSON last (the JSON is
//! what makes a record exist).

use std::path::Path;

use indicatif::ProgressBar;

use crate::io::write_json;
use crate::simulation::{
    write_record, RecordFormat, RecordSummary, Sidecar, Simulation, SimulationError,
};

use super::digest::sha256_file;
use super::outcome::{analyse_record, AnalysisOutcome};
use super::record::{Labels, RecordDoc, RecordFile, SweepStamp, RECORD_FORMAT};
use super::runlog::thread_cpu_s;
use super::{Layout, Sweep, Task};

/// Costs measured while a task runs.
#[derive(Default, Clone, Copy)]
pub(super) struct Costs {
    pub(super) started_unix_s: f64,
    pub(super) wall_s: f64,
    pub(super) cpu_s: f64,
    pub(super) simulation_cpu_s: f64,
    pub(super) checksum_cpu_s: f64,
    pub(super) analysis_cpu_s: f64,
    pub(super) bytes: u64,
    pub(super) steps: u64,
    pub(super) rejected: u64,
    pub(super) rhs_evals: u64,
    pub(super) samples: u64,
}

/// Where and why a task failed.
pub(super) type Failed = (&'static str, String);

/// Simulates, hashes, analyses and publishes the record of `task`,
/// noting its costs in `costs`.
pub(super) fn produce(
    sweep: &Sweep,
    layout: &Layout,
    task: &Task,
    costs: &mut Costs,
) -> Result<(), Failed> {
    let work = layout.work_dir(&task.id);
    let c0 = thread_cpu_s();
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(&work)
        .map_err(|e| ("record", format!("{}: cannot create: {e}", work.display())))?;
    let sim =
        Simulation::new(&sweep.runnable_spec(task)).map_err(|e| ("simulation", e.to_string()))?;
    let wav = work.join(format!("{}.wav", task.id));
    let summary =
        write_record(&sim, &wav, RecordFormat::Wav, &ProgressBar::hidden()).map_err(|e| {
            let stage = match e {
                SimulationError::Write(_) => "record",
                _ => "simulation",
            };
            (stage, e.to_string())
        })?;
    let c1 = thread_cpu_s();
    costs.simulation_cpu_s = c1 - c0;
    costs.steps = summary.stats.steps;
    costs.rejected = summary.stats.rejected;
    costs.rhs_evals = summary.stats.rhs_evals;
    costs.samples = sim.n_samples() as u64;
    let (sha256, wav_bytes) = sha256_file(&wav).map_err(|e| {
        (
            "record",
            format!("{}: cannot read back: {e}", wav.display()),
        )
    })?;
    let c2 = thread_cpu_s();
    costs.checksum_cpu_s = c2 - c1;
    let analysis = match &sweep.file.analysis {
        Some(spec) => Some(analyse_record(&wav, &sim, spec).map_err(|e| ("analysis", e))?),
        None => None,
    };
    costs.analysis_cpu_s = thread_cpu_s() - c2;
    let doc = record_doc(sweep, task, &sim, &summary, sha256, wav_bytes, analysis);
    let json = work.join(format!("{}.json", task.id));
    write_json(&json, &doc).map_err(|e| ("record", e.to_string()))?;
    // A record is published only if it will verify: a value JSON cannot
    // hold (a NaN written as null) would make it unreadable, and the task
    // would be redone on every run.
    std::fs::read_to_string(&json)
        .map_err(|e| e.to_string())
        .and_then(|text| serde_json::from_str::<RecordDoc>(&text).map_err(|e| e.to_string()))
        .map_err(|e| ("record", format!("its JSON does not read back: {e}")))?;
    let json_bytes = std::fs::metadata(&json).map_or(0, |m| m.len());
    publish(&wav, &layout.record_wav(&task.id))
        .and_then(|()| publish(&json, &layout.record_json(&task.id)))
        .map_err(|e| ("record", e))?;
    sync_dir(&layout.records());
    let _ = std::fs::remove_file(layout.failed_json(&task.id));
    costs.bytes = wav_bytes + json_bytes;
    Ok(())
}

fn record_doc(
    sweep: &Sweep,
    task: &Task,
    sim: &Simulation,
    summary: &RecordSummary,
    sha256: String,
    bytes: u64,
    analysis: Option<AnalysisOutcome>,
) -> RecordDoc {
    let sidecar = Sidecar::new(sim, summary);
    let healthy = task.spec.fault.is_none();
    RecordDoc {
        format: RECORD_FORMAT.into(),
        sweep: stamp(sweep),
        task_index: task.index,
        task_id: task.id.clone(),
        parameters: task.params.clone(),
        labels: Labels {
            fault: task.spec.fault,
            fault_size_mm: sidecar.truth.fault_size_mm,
            fault_bearing: (!healthy).then_some(task.spec.fault_bearing),
            expected_fault_order: sidecar.truth.expected_fault_order,
            verdict: task.spec.fault,
        },
        record: RecordFile {
            file: format!("{}.wav", task.id),
            sha256,
            bytes,
            fs_hz: sidecar.fs_hz,
            samples: sidecar.samples,
            duration_s: task.spec.duration_s,
        },
        analysis,
        channels: value(&sidecar.channels),
        simulation: task.spec.clone(),
        model: sidecar.model.clone(),
        truth: value(&sidecar.truth),
        solver: value(&sidecar.solver),
        noise_rms_at_max_speed_m_s2: sidecar.noise_rms_at_max_speed_m_s2.clone(),
    }
}

/// A part of the sidecar as JSON (plain data: cannot fail).
fn value<T: serde::Serialize>(part: &T) -> serde_json::Value {
    serde_json::to_value(part).expect("plain data serialises")
}

pub(super) fn stamp(sweep: &Sweep) -> SweepStamp {
    SweepStamp {
        id: sweep.file.id.clone(),
        fingerprint: sweep.fingerprint.clone(),
    }
}

/// Renames a finished file into `records/` (same file system: atomic).
fn publish(from: &Path, to: &Path) -> Result<(), String> {
    std::fs::rename(from, to).map_err(|e| format!("{}: cannot publish: {e}", to.display()))
}

/// Makes the renames into `dir` durable (best effort, as `AtomicFile`).
fn sync_dir(dir: &Path) {
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
}
