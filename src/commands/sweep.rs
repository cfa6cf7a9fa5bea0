//! `axlebox sweep`: plan, run, status, merge and report of a sweep file.

use std::fmt::Write as _;
use std::io::Write as _;
use std::process::ExitCode;

use serde_json::json;

use axlebox::sweep::{
    estimate_sweep, load_sweep, merge, run_sweep, scan, shard_of, Depth, Estimate, Layout,
    Progress, RunOptions, RunSummary, Selection, Status, Sweep, TaskState,
};

use crate::cli::{
    SweepArgs, SweepCommand, SweepMergeArgs, SweepPlanArgs, SweepRunArgs, SweepStatusArgs,
};

pub fn run(args: &SweepArgs) -> Result<ExitCode, axlebox::Error> {
    match &args.command {
        SweepCommand::Plan(a) => plan(a),
        SweepCommand::Run(a) => run_share(a),
        SweepCommand::Status(a) => status(a),
        SweepCommand::Merge(a) => merge_dir(a),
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
    let estimates = estimate_sweep(&sweep);
    let runs = |e: &Estimate| match e {
        Estimate::Runs(t) => Some(*t),
        Estimate::Refused(_) => None,
    };
    let sum = |f: fn(&axlebox::sweep::TaskEstimate) -> f64| -> f64 {
        estimates.iter().filter_map(runs).map(|t| f(&t)).sum()
    };
    let cpu_s = sum(|t| t.cpu_s);
    let bytes = sum(|t| t.bytes as f64);
    let refused = estimates.iter().filter(|e| runs(e).is_none()).count();
    let shard_cpu: Option<Vec<f64>> = args.shards.map(|n| {
        let mut per = vec![0.0; n];
        for (task, e) in sweep.tasks.iter().zip(&estimates) {
            per[shard_of(task.index, n) - 1] += runs(e).map_or(0.0, |t| t.cpu_s);
        }
        per
    });
    let axes = sweep.file.axes.varied();
    let mut out = String::new();
    if args.json {
        let list: Vec<_> = sweep
            .tasks
            .iter()
            .zip(&estimates)
            .map(|(t, e)| {
                json!({
                    "index": t.index,
                    "id": t.id,
                    "shard": args.shards.map(|n| shard_of(t.index, n)),
                    "parameters": t.params,
                    "estimate": runs(e),
                    "refused": match e { Estimate::Refused(m) => Some(m), _ => None },
                })
            })
            .collect();
        let doc = json!({
            "sweep": { "id": sweep.file.id, "title": sweep.file.title, "fingerprint": sweep.fingerprint },
            "tasks": sweep.tasks.len(),
            "refused": refused,
            "estimate": {
                "cpu_s": cpu_s,
                "simulation_cpu_s": sum(|t| t.simulation_cpu_s),
                "checksum_cpu_s": sum(|t| t.checksum_cpu_s),
                "analysis_cpu_s": sum(|t| t.analysis_cpu_s),
                "bytes": bytes,
            },
            "shards": shard_cpu.as_ref().map(|per| json!({
                "count": per.len(),
                "cpu_s": per,
                "cpu_s_max": per.iter().copied().fold(0.0, f64::max),
            })),
            "task_list": list,
        });
        emit(&(serde_json::to_string_pretty(&doc).expect("plain data") + "\n"))?;
        return Ok(ExitCode::SUCCESS);
    }
    let spec = &sweep.file.simulation;
    let _ = writeln!(out, "sweep {}: {}", sweep.file.id, sweep.file.title);
    let _ = writeln!(
        out,
        "{} tasks ({}), {} s records at {} Hz",
        sweep.tasks.len(),
        shape(&sweep),
        spec.duration_s,
        spec.fs_hz
    );
    let _ = writeln!(
        out,
        "estimated CPU {} (simulation {}, checksums {}, analysis {}); disk {}",
        duration(cpu_s),
        duration(sum(|t| t.simulation_cpu_s)),
        duration(sum(|t| t.checksum_cpu_s)),
        duration(sum(|t| t.analysis_cpu_s)),
        megabytes(bytes)
    );
    if let Some(per) = &shard_cpu {
        let (k, max) = per
            .iter()
            .enumerate()
            .fold((0, 0.0), |m, (i, &c)| if c > m.1 { (i, c) } else { m });
        let _ = writeln!(
            out,
            "{} shards: at most {} tasks and {} of CPU each (shard {})",
            per.len(),
            sweep.tasks.len().div_ceil(per.len()),
            duration(max),
            k + 1
        );
    }
    if refused > 0 {
        let _ = writeln!(
            out,
            "{refused} tasks the simulator refuses (they will land in failed/):"
        );
    }
    let mut header = format!("{:>6}  {:<16}", "index", "id");
    for a in &axes {
        header.push_str(&format!("  {:>12}", a.name()));
    }
    let _ = writeln!(out, "{header}  {:>8}  {:>8}", "cpu_s", "MB");
    for (t, e) in sweep.tasks.iter().zip(&estimates) {
        let mut line = format!("{:>6}  {:<16}", t.index, t.id);
        for a in &axes {
            line.push_str(&format!("  {:>12}", a.label(&t.params)));
        }
        match e {
            Estimate::Runs(c) => line.push_str(&format!(
                "  {:>8.2}  {:>8.2}",
                c.cpu_s,
                c.bytes as f64 / 1e6
            )),
            Estimate::Refused(m) => line.push_str(&format!("  refused: {m}")),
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
            "axlebox sweep: {} tasks were running in another process; rerun to finish them",
            summary.busy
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
        "sweep {} {}: {} tasks: {} written, {} verified and skipped, {} failed",
        sweep.file.id,
        selection.label(),
        s.selected,
        s.written,
        s.verified,
        s.failures.len()
    );
    if s.replaced > 0 {
        line.push_str(&format!(" ({} damaged records redone)", s.replaced));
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

fn depth(verify: bool) -> Depth {
    if verify {
        Depth::Checksum
    } else {
        Depth::Size
    }
}

fn counts_line(sweep: &Sweep, st: &Status) -> String {
    let mut line = format!(
        "sweep {}: {} tasks: {} done, {} missing, {} failed",
        sweep.file.id,
        st.states.len(),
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
    let (layout, sweep) = Layout::open(&args.dir)?;
    let st = scan(&layout, &sweep, depth(args.verify))?;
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
    Ok(if st.complete() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn merge_dir(args: &SweepMergeArgs) -> Result<ExitCode, axlebox::Error> {
    let (layout, sweep) = Layout::open(&args.dir)?;
    let st = scan(&layout, &sweep, depth(args.verify))?;
    let (rows, timings) = merge(&layout, &sweep, &st)?;
    println!("{}", counts_line(&sweep, &st));
    println!(
        "wrote {} ({rows} records) and {} ({timings} run logs)",
        layout.manifest().display(),
        layout.timings().display()
    );
    Ok(if st.complete() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
