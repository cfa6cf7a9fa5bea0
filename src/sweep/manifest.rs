//! `sweep merge`: the manifest (one row per record, the same bytes for the
//! same records whatever the shard layout) and the timings (one row per
//! run log, which say where and how long: they differ from run to run).

use std::io::Write as _;

use crate::bearing::{fault_name, Family};
use crate::io::AtomicFile;

use super::axes::Axis;
use super::record::RecordDoc;
use super::runlog::RunLog;
use super::status::{Status, TaskState};
use super::task::serde_name;
use super::{Layout, Sweep, SweepError};

/// The manifest's columns, in order.
pub const MANIFEST_COLUMNS: [&str; 29] = [
    "index",
    "id",
    "bearing",
    "variant",
    "speed",
    "fault",
    "fault_size_mm",
    "fault_bearing",
    "snr_db",
    "replicate",
    "seed",
    "label",
    "expected_fault_order",
    "file",
    "sha256",
    "bytes",
    "duration_s",
    "fs_hz",
    "samples",
    "verdict",
    "correct",
    "confidence",
    "found_order_1x",
    "found_order_2x",
    "found_order_3x",
    "speed_analysed",
    "speed_confident_fraction",
    "speed_rel_rms",
    "tracker_error",
];

/// The timings' columns, in order.
pub const TIMING_COLUMNS: [&str; 16] = [
    "index",
    "id",
    "outcome",
    "host",
    "pid",
    "shard",
    "slurm_job",
    "started_unix_s",
    "wall_s",
    "cpu_s",
    "simulation_cpu_s",
    "checksum_cpu_s",
    "analysis_cpu_s",
    "bytes",
    "solver_steps",
    "samples",
];

fn num(v: Option<f64>) -> String {
    v.map_or_else(String::new, |v| v.to_string())
}

/// One manifest row of a whole record.
pub fn manifest_row(doc: &RecordDoc) -> Vec<String> {
    let p = &doc.parameters;
    let orders = doc.analysis.as_ref().and_then(|a| a.orders.as_ref());
    let tracker = doc.analysis.as_ref().and_then(|a| a.tracker.as_ref());
    let found = |k: usize| {
        orders
            .and_then(|o| {
                o.families
                    .iter()
                    .find(|f| Some(f.family) == doc.labels.verdict)
            })
            .and_then(|f| f.found_orders.get(k).copied().flatten())
    };
    vec![
        doc.task_index.to_string(),
        doc.task_id.clone(),
        Axis::Bearing.label(p),
        Axis::Variant.label(p),
        Axis::Speed.label(p),
        Axis::Fault.label(p),
        num(p.fault_size_mm),
        p.fault_bearing.map_or_else(String::new, |s| serde_name(&s)),
        num(p.snr_db),
        p.replicate.map_or_else(String::new, |r| r.to_string()),
        p.seed.to_string(),
        fault_name(doc.labels.verdict).to_string(),
        num(doc.labels.expected_fault_order),
        format!("records/{}", doc.record.file),
        doc.record.sha256.clone(),
        doc.record.bytes.to_string(),
        doc.record.duration_s.to_string(),
        doc.record.fs_hz.to_string(),
        doc.record.samples.to_string(),
        orders.map_or_else(String::new, |o| verdict_text(o.verdict)),
        orders.map_or_else(String::new, |o| o.correct.to_string()),
        num(orders.and_then(|o| o.confidence)),
        num(found(0)),
        num(found(1)),
        num(found(2)),
        orders.map_or_else(String::new, |o| o.speed.name().to_string()),
        num(tracker.map(|t| t.confident_fraction)),
        num(tracker.and_then(|t| t.speed_rel_rms)),
        tracker.and_then(|t| t.error.clone()).unwrap_or_default(),
    ]
}

/// A verdict as the manifest and report write it (`refused` when the
/// analysis gave none).
pub fn verdict_text(v: Option<Option<Family>>) -> String {
    v.map_or("refused", fault_name).into()
}

/// Writes `manifest.csv` (whole records, plan order) and `timings.csv`
/// (the run logs of this sweep's tasks, plan order); returns the rows of
/// each.
pub fn merge(
    layout: &Layout,
    sweep: &Sweep,
    status: &Status,
) -> Result<(usize, usize), SweepError> {
    let rows: Vec<Vec<String>> = status
        .states
        .iter()
        .filter_map(|s| match s {
            TaskState::Done(doc) => Some(manifest_row(doc)),
            _ => None,
        })
        .collect();
    write_csv(&layout.manifest(), &MANIFEST_COLUMNS, &rows)?;
    let mut logs: Vec<RunLog> = sweep
        .tasks
        .iter()
        .filter_map(|t| std::fs::read_to_string(layout.log_json(&t.id)).ok())
        .filter_map(|text| serde_json::from_str::<RunLog>(&text).ok())
        .collect();
    logs.sort_by_key(|l| l.task_index);
    let timing_rows: Vec<Vec<String>> = logs
        .iter()
        .map(|l| {
            let mut row = vec![
                l.task_index.to_string(),
                l.task_id.clone(),
                l.outcome.clone(),
                l.host.clone(),
                l.pid.to_string(),
                l.shard.clone(),
                l.slurm_job.clone().unwrap_or_default(),
                format!("{:.3}", l.started_unix_s),
            ];
            // The times and counts, each as Rust writes the number.
            let seconds = [
                l.wall_s,
                l.cpu_s,
                l.simulation_cpu_s,
                l.checksum_cpu_s,
                l.analysis_cpu_s,
            ];
            row.extend(seconds.iter().map(f64::to_string));
            row.extend(
                [l.bytes, l.solver_steps, l.samples]
                    .iter()
                    .map(u64::to_string),
            );
            row
        })
        .collect();
    write_csv(&layout.timings(), &TIMING_COLUMNS, &timing_rows)?;
    Ok((rows.len(), timing_rows.len()))
}

fn write_csv(
    path: &std::path::Path,
    header: &[&str],
    rows: &[Vec<String>],
) -> Result<(), SweepError> {
    let file = AtomicFile::create(path)?;
    let mut out = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(file);
    let csv_error = |e: csv::Error| SweepError::Io {
        path: path.to_path_buf(),
        action: "write",
        source: std::io::Error::other(e.to_string()),
    };
    out.write_record(header).map_err(csv_error)?;
    for row in rows {
        out.write_record(row).map_err(csv_error)?;
    }
    let mut file = out.into_inner().map_err(|e| SweepError::Io {
        path: path.to_path_buf(),
        action: "write",
        source: std::io::Error::other(e.to_string()),
    })?;
    file.flush().map_err(|e| file.io_error(e))?;
    file.commit()?;
    Ok(())
}
