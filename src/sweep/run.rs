//! `sweep run`: a share of the tasks, each to a whole record or a failure.
//!
//! A task runs under its lock, in `work/<id>/`: the WAV is simulated there
//! (through the atomic writers, so even the scratch files are whole or
//! absent), hashed, analysed, its JSON written beside it, and only then are
//! both renamed into `records/`, the JSON last. A run killed at any point
//! leaves `records/` with whole records only; the next run of the task
//! clears its `work/<id>/` and starts again. A task whose record already
//! exists and verifies (SHA-256 against its JSON) is skipped, so a rerun
//! resumes where a killed or preempted one stopped.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::io::write_json;

use super::lock::{acquire, Acquired};
use super::produce::{produce, stamp, Costs};
use super::record::{inspect, Depth, FailureDoc, RecordState, FAILURE_FORMAT};
use super::runlog::{
    host_name, process_cpu_s, slurm_job, thread_cpu_s, unix_time_s, RunLog, LOG_FORMAT,
};
use super::{Layout, Selection, Sweep, SweepError, Task};

/// Whether to draw a progress bar.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// A bar on stderr when it is a terminal (nothing when piped).
    Bar,
    /// Nothing.
    Hidden,
}

/// How to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Which tasks.
    pub selection: Selection,
    /// Worker threads, each running one task at a time.
    pub jobs: usize,
    /// Progress display.
    pub progress: Progress,
}

/// A task that did not produce its record.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskFailure {
    /// The task's index.
    pub index: usize,
    /// The task's id.
    pub id: String,
    /// Where it failed.
    pub stage: &'static str,
    /// The error, one line.
    pub error: String,
}

/// What a run did.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunSummary {
    /// Tasks in the run's share.
    pub selected: usize,
    /// Records written.
    pub written: usize,
    /// Records found whole and skipped.
    pub verified: usize,
    /// Records found damaged or partial and computed again.
    pub replaced: usize,
    /// Tasks another process was running (left to it).
    pub busy: usize,
    /// Tasks that failed.
    pub failures: Vec<TaskFailure>,
    /// Wall time of the run, s.
    pub wall_s: f64,
    /// CPU time of the process over the run, s.
    pub cpu_s: f64,
    /// Bytes of the records written.
    pub bytes_written: u64,
}

impl RunSummary {
    /// Whether every task of the share has its record.
    pub fn complete(&self) -> bool {
        self.written + self.verified == self.selected
    }

    /// Records written per hour of CPU (`None` when none was written).
    pub fn records_per_cpu_hour(&self) -> Option<f64> {
        (self.written > 0 && self.cpu_s > 0.0).then(|| self.written as f64 / (self.cpu_s / 3600.0))
    }
}

enum Outcome {
    Written { bytes: u64, replaced: bool },
    Verified,
    Busy,
    Failed(TaskFailure),
}

/// What every task of a run shares.
struct Context<'a> {
    sweep: &'a Sweep,
    layout: &'a Layout,
    shard: String,
    host: String,
    slurm_job: Option<String>,
}

/// Runs the share of `sweep` that `opts` selects into `layout`. Bad input
/// (a selection the sweep does not have, a directory holding another
/// sweep) is refused before anything is written.
pub fn run_sweep(
    sweep: &Sweep,
    layout: &Layout,
    opts: &RunOptions,
) -> Result<RunSummary, SweepError> {
    let selected = opts.selection.pick(&sweep.tasks)?;
    layout.check(sweep)?;
    layout.prepare(sweep)?;
    let started = Instant::now();
    let cpu0 = process_cpu_s();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.max(1))
        .build()
        .map_err(|e| SweepError::Selection {
            field: "jobs",
            value: opts.jobs.to_string(),
            rule: format!("cannot start that many worker threads: {e}"),
        })?;
    let bar = match opts.progress {
        Progress::Bar => {
            ProgressBar::with_draw_target(Some(selected.len() as u64), ProgressDrawTarget::stderr())
        }
        Progress::Hidden => ProgressBar::hidden(),
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} {bar:40} {pos}/{len} records {elapsed_precise} eta {eta}",
        )
        .expect("static template"),
    );
    bar.set_prefix(format!("{} {}", sweep.file.id, opts.selection.label()));
    let ctx = Context {
        sweep,
        layout,
        shard: opts.selection.label(),
        host: host_name(),
        slurm_job: slurm_job(),
    };
    let next = AtomicUsize::new(0);
    let outcomes: Vec<Mutex<Option<Outcome>>> = selected.iter().map(|_| Mutex::new(None)).collect();
    pool.install(|| {
        rayon::broadcast(|_| loop {
            let slot = next.fetch_add(1, Ordering::Relaxed);
            let Some(&task) = selected.get(slot) else {
                break;
            };
            let outcome = run_task(&ctx, task);
            if let Outcome::Failed(f) = &outcome {
                bar.suspend(|| {
                    eprintln!(
                        "axlebox sweep: task {} ({}) failed: {}",
                        f.index, f.id, f.error
                    )
                });
            }
            *outcomes[slot].lock().unwrap_or_else(|e| e.into_inner()) = Some(outcome);
            bar.inc(1);
        })
    });
    bar.finish_and_clear();
    let mut summary = RunSummary {
        selected: selected.len(),
        ..RunSummary::default()
    };
    for slot in outcomes {
        match slot.into_inner().unwrap_or_else(|e| e.into_inner()) {
            Some(Outcome::Written { bytes, replaced }) => {
                summary.written += 1;
                summary.bytes_written += bytes;
                summary.replaced += usize::from(replaced);
            }
            Some(Outcome::Verified) => summary.verified += 1,
            Some(Outcome::Busy) => summary.busy += 1,
            Some(Outcome::Failed(f)) => summary.failures.push(f),
            None => {}
        }
    }
    summary.failures.sort_by_key(|f| f.index);
    summary.wall_s = started.elapsed().as_secs_f64();
    summary.cpu_s = process_cpu_s() - cpu0;
    Ok(summary)
}

fn run_task(ctx: &Context<'_>, task: &Task) -> Outcome {
    let lock = match acquire(&ctx.layout.lock(&task.id)) {
        Ok(Acquired::Held(lock)) => lock,
        Ok(Acquired::Busy) => return Outcome::Busy,
        Err(e) => return failure(ctx, task, "record", format!("cannot lock the task: {e}")),
    };
    let outcome = match inspect(ctx.layout, ctx.sweep, task, Depth::Checksum) {
        RecordState::Valid(_) => Outcome::Verified,
        state => {
            let replaced = matches!(state, RecordState::Invalid(_));
            if replaced {
                // Neither half of a damaged record may outlive its rerun.
                let _ = std::fs::remove_file(ctx.layout.record_json(&task.id));
                let _ = std::fs::remove_file(ctx.layout.record_wav(&task.id));
            }
            let mut costs = Costs {
                started_unix_s: unix_time_s(),
                ..Costs::default()
            };
            let (t0, c0) = (Instant::now(), thread_cpu_s());
            let produced = produce(ctx.sweep, ctx.layout, task, &mut costs);
            costs.wall_s = t0.elapsed().as_secs_f64();
            costs.cpu_s = thread_cpu_s() - c0;
            match produced {
                Ok(()) => {
                    write_log(ctx, task, "written", costs);
                    Outcome::Written {
                        bytes: costs.bytes,
                        replaced,
                    }
                }
                Err((stage, error)) => {
                    write_log(ctx, task, "failed", costs);
                    failure(ctx, task, stage, error.replace('\n', " "))
                }
            }
        }
    };
    let _ = std::fs::remove_dir_all(ctx.layout.work_dir(&task.id));
    lock.release();
    outcome
}

fn failure(ctx: &Context<'_>, task: &Task, stage: &'static str, error: String) -> Outcome {
    let doc = FailureDoc {
        format: FAILURE_FORMAT.into(),
        sweep: stamp(ctx.sweep),
        task_index: task.index,
        task_id: task.id.clone(),
        parameters: task.params.clone(),
        stage: stage.into(),
        error: error.clone(),
    };
    let error = match write_json(&ctx.layout.failed_json(&task.id), &doc) {
        Ok(()) => error,
        Err(e) => format!("{error} (and its failure could not be recorded: {e})"),
    };
    Outcome::Failed(TaskFailure {
        index: task.index,
        id: task.id.clone(),
        stage,
        error,
    })
}

fn write_log(ctx: &Context<'_>, task: &Task, outcome: &str, c: Costs) {
    let log = RunLog {
        format: LOG_FORMAT.into(),
        task_index: task.index,
        task_id: task.id.clone(),
        outcome: outcome.into(),
        host: ctx.host.clone(),
        pid: std::process::id(),
        shard: ctx.shard.clone(),
        slurm_job: ctx.slurm_job.clone(),
        started_unix_s: c.started_unix_s,
        wall_s: c.wall_s,
        cpu_s: c.cpu_s,
        simulation_cpu_s: c.simulation_cpu_s,
        checksum_cpu_s: c.checksum_cpu_s,
        analysis_cpu_s: c.analysis_cpu_s,
        bytes: c.bytes,
        solver_steps: c.steps,
        solver_rejected: c.rejected,
        rhs_evals: c.rhs_evals,
        samples: c.samples,
    };
    // A log is a convenience: a record without one is still whole.
    let _ = write_json(&ctx.layout.log_json(&task.id), &log);
}
