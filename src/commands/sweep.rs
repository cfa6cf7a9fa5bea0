//! `axlebox sweep`: plan, run, status, merge and report of a sweep file.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;
use std::process::ExitCode;

use serde_json::json;

use axlebox::sweep::{
    choose_axes, load_sweep, merge, run_sweep, scan, write_report, Depth, Layout, Progress,
    RunOptions, RunSummary, Selection, Status, Sweep, TaskState,
};

use crate::cli::{
    SweepArgs, SweepCommand, SweepMergeArgs, SweepPlanArgs, SweepReportArgs, SweepRunArgs,
    SweepStatusArgs,
};

pub fn run(args: &SweepArgs) -> Result<ExitCode, axlebox::Error> {
    match &args.command {
        SweepCommand::Plan(a) => plan(a),
        SweepCommand::Run(a) => run_share(a),
        SweepCommand::Status(a) => status(a),
        SweepCommand::Merge(a) => merge_dir(a),
        SweepCommand::Report(a) => report(a),
    }
}

/// Writes `text` to stdout. A reader that stops early (`| head`) is not
/// an error: the rest is dropped.
fn emit(text: &str) -> Result<(), axlebox::Error> {
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(axlebox::Error::Usage(
            format!("cannot write to standard output: {e}"),
        )),
        _ => Ok(()),
    }
}

/// `1 task`, `3 tasks`.
fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

fn megabytes(bytes: f64) -> String {
    format!("{:.1} MB", bytes / 1e6)
}

/// `2.0 s` under two minutes, else minutes or hours.
fn duration(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.1} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

/// `fault 4 × snr_db 4 × replicate 3`, from the tasks themselves.
fn shape(sweep: &Sweep) -> String {
    let axes = sweep.file.axes.varied();
    if axes.is_empty() {
        return "one parameter set".into();
    }
    axes.iter()
        .map(|a| {
            let mut values: Vec<String> = sweep.tasks.iter().map(|t| a.label(&t.params)).collect();
            values.sort();
            values.dedup();
            format!("{} {}", a.name(), values.len())
        })
        .collect::<Vec<_>>()
        .join(" × ")
}

fn plan(args: &SweepPlanArgs) -> Result<ExitCode, axlebox::Error> {
    let sweep = load_sweep(&args.file)?;
    let p = axlebox::sweep::plan(&sweep, args.shards);
    if args.json {
        return emit(&(serde_json::to_string_pretty(&p).expect("plain data") + "\n"))
            .map(|()| ExitCode::SUCCESS);
    }
    let spec = &sweep.file.simulation;
    let e = &p.estimate;
    let mut out = String::new();
    let _ = writeln!(out, "sweep {}: {}", sweep.file.id, sweep.file.title);
    let _ = writeln!(
        out,
        "{} ({}), {} s records at {} Hz",
        count(p.tasks, "task"),
        shape(&sweep),
        spec.duration_s,
        spec.fs_hz
    );
    let _ = writeln!(
        out,
        "estimated CPU {} (simulation {}, checksums {}, analysis {}); disk {}",
        duration(e.cpu_s),
        duration(e.simulation_cpu_s),
        duration(e.checksum_cpu_s),
        duration(e.analysis_cpu_s),
        megabytes(e.bytes)
    );
    if let Some(s) = &p.shards {
        let _ = writeln!(
            out,
            "{} shards: at most {} and {} of CPU each (shard {})",
            s.count,
            count(s.tasks_max, "task"),
            duration(s.cpu_s_max),
            s.slowest
        );
    }
    if p.refused > 0 {
        let _ = writeln!(
            out,
            "{} the simulator refuses (they will land in failed/):",
            count(p.refused, "task")
        );
    }
    let axes = sweep.file.axes.varied();
    let mut header = format!("{:>6}  {:<16}", "index", "id");
    for a in &axes {
        header.push_str(&format!("  {:>12}", a.name()));
    }
    let _ = writeln!(out, "{header}  {:>8}  {:>8}", "cpu_s", "MB");
    for t in &p.task_list {
        let mut line = format!("{:>6}  {:<16}", t.index, t.id);
        for a in &axes {
            line.push_str(&format!("  {:>12}", a.label(&t.parameters)));
        }
        match (&t.estimate, &t.refused) {
            (Some(c), _) => line.push_str(&format!(
                "  {:>8.2}  {:>8.2}",
                c.cpu_s,
                c.bytes as f64 / 1e6
            )),
            (None, Some(m)) => line.push_str(&format!("  refused: {m}")),
            (None, None) => {}
        }
        let _ = writeln!(out, "{line}");
    }
    emit(&out)?;
    Ok(ExitCode::SUCCESS)
}

fn run_share(args: &SweepRunArgs) -> Result<ExitCode, axlebox::Error> {
    let sweep = load_sweep(&args.file)?;
    let selection = match (&args.shard, &args.task) {
        (Some(s), _) => Selection::parse_shard(s)?,
        (None, Some(t)) => Selection::parse_task(t),
        (None, None) => Selection::All,
    };
    let jobs = args.jobs.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    let opts = RunOptions {
        selection,
        jobs,
        progress: if args.quiet {
            Progress::Hidden
        } else {
            Progress::Bar
        },
    };
    let summary = run_sweep(&sweep, &Layout::new(&args.out), &opts)?;
    eprintln!("{}", run_line(&sweep, &opts.selection, &summary));
    if !summary.failures.is_empty() {
        eprintln!(
            "axlebox sweep: {} of {} tasks failed (see {}/failed/)",
            summary.failures.len(),
            summary.selected,
            args.out.display()
        );
        return Ok(ExitCode::from(1));
    }
    if !summary.complete() {
        eprintln!(
            "axlebox sweep: {} running in another process; rerun to finish them",
            if summary.busy == 1 {
                "1 task was".to_string()
            } else {
                format!("{} tasks were", summary.busy)
            }
        );
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

fn run_line(sweep: &Sweep, selection: &Selection, s: &RunSummary) -> String {
    let rate = s.records_per_cpu_hour().map_or_else(
        || "no record written".into(),
        |r| format!("{r:.0} records per CPU-hour"),
    );
    let mut line = format!(
        "sweep {} {}: {}: {} written, {} verified and skipped, {} failed",
        sweep.file.id,
        selection.label(),
        count(s.selected, "task"),
        s.written,
        s.verified,
        s.failures.len()
    );
    if s.replaced > 0 {
        line.push_str(&format!(
            " ({} redone)",
            count(s.replaced, "damaged record")
        ));
    }
    if s.busy > 0 {
        line.push_str(&format!(", {} left to another process", s.busy));
    }
    line.push_str(&format!(
        "; {} wall, {} CPU: {rate}; {} written",
        duration(s.wall_s),
        duration(s.cpu_s),
        megabytes(s.bytes_written as f64)
    ));
    line
}

/// The output directory `dir`, its sweep and the state of every task;
/// `verify` hashes every WAV against its JSON.
fn open_scanned(dir: &Path, verify: bool) -> Result<(Layout, Sweep, Status), axlebox::Error> {
    let (layout, sweep) = Layout::open(dir)?;
    let depth = if verify { Depth::Checksum } else { Depth::Size };
    let st = scan(&layout, &sweep, depth)?;
    Ok((layout, sweep, st))
}

/// What `status` and `merge` exit with: 0 only when every task has its
/// record.
fn completeness(st: &Status) -> ExitCode {
    if st.complete() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

fn counts_line(sweep: &Sweep, st: &Status) -> String {
    let mut line = format!(
        "sweep {}: {}: {} done, {} missing, {} failed",
        sweep.file.id,
        count(st.states.len(), "task"),
        st.done(),
        st.missing(),
        st.failed()
    );
    if st.in_work > 0 {
        line.push_str(&format!("; {} running or interrupted (work/)", st.in_work));
    }
    if !st.stray.is_empty() {
        line.push_str(&format!("; {} stray files in records/", st.stray.len()));
    }
    line
}

fn status(args: &SweepStatusArgs) -> Result<ExitCode, axlebox::Error> {
    let (_, sweep, st) = open_scanned(&args.dir, args.verify)?;
    let mut out = String::new();
    if args.json {
        let tasks: Vec<_> = sweep
            .tasks
            .iter()
            .zip(&st.states)
            .map(|(t, s)| {
                let (state, detail) = match s {
                    TaskState::Done(_) => ("done", None),
                    TaskState::Missing => ("missing", None),
                    TaskState::Failed(f) => ("failed", Some(format!("{}: {}", f.stage, f.error))),
                    TaskState::Damaged(why) => ("missing", Some(why.clone())),
                };
                json!({ "index": t.index, "id": t.id, "state": state, "detail": detail })
            })
            .collect();
        let doc = json!({
            "sweep": sweep.file.id,
            "tasks": st.states.len(),
            "done": st.done(),
            "missing": st.missing(),
            "failed": st.failed(),
            "in_work": st.in_work,
            "stray": st.stray,
            "task_states": tasks,
        });
        emit(&(serde_json::to_string_pretty(&doc).expect("plain data") + "\n"))?;
    } else {
        let _ = writeln!(out, "{}", counts_line(&sweep, &st));
        for (t, s) in sweep.tasks.iter().zip(&st.states) {
            match s {
                TaskState::Failed(f) => {
                    let _ = writeln!(
                        out,
                        "failed  {:>6} {}: {}: {}",
                        t.index, t.id, f.stage, f.error
                    );
                }
                TaskState::Damaged(why) => {
                    let _ = writeln!(
                        out,
                        "damaged {:>6} {}: {why} (redone by the next run)",
                        t.index, t.id
                    );
                }
                _ => {}
            }
        }
        for name in &st.stray {
            let _ = writeln!(out, "stray   records/{name}");
        }
    }
    emit(&out)?;
    Ok(completeness(&st))
}

fn merge_dir(args: &SweepMergeArgs) -> Result<ExitCode, axlebox::Error> {
    let (layout, sweep, st) = open_scanned(&args.dir, args.verify)?;
    let (rows, timings) = merge(&layout, &sweep, &st)?;
    println!("{}", counts_line(&sweep, &st));
    println!(
        "wrote {} ({rows} records) and {} ({timings} run logs)",
        layout.manifest().display(),
        layout.timings().display()
    );
    Ok(completeness(&st))
}

fn report(args: &SweepReportArgs) -> Result<ExitCode, axlebox::Error> {
    let (layout, sweep) = Layout::open(&args.dir)?;
    let axes = choose_axes(&sweep, args.x.as_deref(), args.y.as_deref())?;
    let st = scan(&layout, &sweep, Depth::Size)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| layout.root().join("report.html"));
    write_report(&sweep, &st, axes, &out)?;
    println!(
        "{}; wrote {} ({} × {})",
        counts_line(&sweep, &st),
        out.display(),
        axes.y.name(),
        axes.x.name()
    );
    Ok(ExitCode::SUCCESS)
}
