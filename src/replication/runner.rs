//! Running the simulations and analyses of a set of cases.

use std::time::Instant;

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::sync::Mutex;

use super::charts::RunCharts;
use super::outcome::{
    run_label, RunOutcome, RunRole, SourcedAnalysis, SpeedComparison, Unanalysed,
};
use super::schedule::{jobs, Queue, Task};
use super::speed::estimate_speed;
use super::ReplicationError;
use crate::analysis::{analyze, Analysis, AnalysisOptions};
use crate::case::{AnalysedChannel, Case, Refit, SpeedSource};
use crate::model::SampledBearings;
use crate::signal::BandSelection;
use crate::simulation::{channel_index, NoisePlan, PowerTally, Simulation, SimulationSpec};
use crate::speed::{BelowZero, SpeedProfile, SpeedSpec};

/// Whether to draw progress bars.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// Bars on stderr when it is a terminal.
    Bars,
    /// Nothing.
    Hidden,
}

/// How to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Worker threads (each runs one simulation at a time).
    pub jobs: usize,
    /// Progress display.
    pub progress: Progress,
}

/// Runs every run of every case, in parallel, and returns them grouped by
/// case in input order.
pub fn run_all(
    cases: &[Case],
    opts: &RunOptions,
) -> Result<Vec<Vec<RunOutcome>>, ReplicationError> {
    let tasks: Vec<Task> = cases
        .iter()
        .flat_map(|case| case.runs().into_iter().map(move |spec| Task { case, spec }))
        .collect();
    let multi = match opts.progress {
        Progress::Bars => MultiProgress::with_draw_target(ProgressDrawTarget::stderr()),
        Progress::Hidden => MultiProgress::with_draw_target(ProgressDrawTarget::hidden()),
    };
    let overall = multi.add(ProgressBar::new(tasks.len() as u64));
    overall.set_style(
        ProgressStyle::with_template("{prefix:>24} {bar:30} {pos}/{len} runs, {elapsed}")
            .expect("static template"),
    );
    overall.set_prefix("replicate");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.max(1))
        .build()
        .map_err(|e| {
            ReplicationError::Usage(format!("cannot start {} worker threads: {e}", opts.jobs))
        })?;
    let jobs = jobs(&tasks);
    let queue = Queue::new(&jobs);
    let controls: Vec<&str> = cases
        .iter()
        .filter_map(|c| c.analysis.healthy_control.as_ref())
        .map(|hc| hc.case.as_str())
        .collect();
    let slots: Vec<Mutex<Option<Result<RunOutcome, ReplicationError>>>> =
        tasks.iter().map(|_| Mutex::new(None)).collect();
    pool.install(|| {
        rayon::broadcast(|_| {
            while let Some(taken) = queue.take() {
                let job = &jobs[taken.job];
                let first = &tasks[job.tasks[0]];
                let bar = multi.insert_before(&overall, ProgressBar::new(0));
                bar.set_style(
                    ProgressStyle::with_template("{prefix:>24} {bar:30} {percent:>3}%")
                        .expect("static template"),
                );
                bar.set_prefix(format!(
                    "{} {} {} mm",
                    first.case.id,
                    first.spec.variant.name(),
                    first.spec.fault_size_mm
                ));
                let job_tasks: Vec<&Task> = job.tasks.iter().map(|&i| &tasks[i]).collect();
                let outs = run_job(&job_tasks, &controls, &bar);
                bar.finish_and_clear();
                multi.remove(&bar);
                overall.inc(job.tasks.len() as u64);
                for (&i, out) in job.tasks.iter().zip(outs) {
                    *slots[i].lock().unwrap_or_else(|e| e.into_inner()) = Some(out);
                }
            }
        })
    });
    let results = slots.into_iter().map(|slot| {
        slot.into_inner()
            .unwrap_or_else(|e| e.into_inner())
            .expect("every task ran")
    });
    overall.finish_and_clear();
    let mut grouped: Vec<Vec<RunOutcome>> = cases.iter().map(|_| Vec::new()).collect();
    for (task, result) in tasks.iter().zip(results) {
        let index = cases
            .iter()
            .position(|c| std::ptr::eq(c, task.case))
            .expect("task belongs to a case");
        grouped[index].push(result?);
    }
    Ok(grouped)
}

/// Simulates `spec` and returns the analysed channel (noise added when the
/// spec asks for it) and the simulation: the record a replication run
/// analyses.
pub fn simulate_channel(
    spec: &SimulationSpec,
    channel: AnalysedChannel,
    bar: &ProgressBar,
) -> Result<(Vec<f64>, Simulation), ReplicationError> {
    // Only the analysed channel is read (the noise of a channel depends on
    // that channel's power alone), so the samples skip the other bearing.
    let sampled = match channel {
        AnalysedChannel::RightOuterY
        | AnalysedChannel::RightOuterX
        | AnalysedChannel::RightResonator => SampledBearings::RightOnly,
        AnalysedChannel::LeftOuterY => SampledBearings::Both,
    };
    let sim = Simulation::new(spec)?.with_sampled_bearings(sampled);
    let ch = channel_index(channel.column()).expect("known channel");
    let mut x = Vec::with_capacity(sim.n_samples());
    let mut tally = PowerTally::default();
    sim.run(bar, |_, frame| {
        x.push(frame[ch]);
        tally.add(frame);
        Ok(())
    })?;
    if let Some(noise) = &spec.noise {
        let plan = NoisePlan::new(noise, spec.seed, &tally)?;
        let fs = spec.fs_hz;
        plan.add_to_channel(ch, &mut x, |i| sim.speed().speed_rpm(i as f64 / fs));
    }
    Ok((x, sim))
}

/// The analysis options a case's runs are analysed with (the verdict's
/// level gate is the fixed limit, if the case gives one; a healthy
/// control's is applied after every run, `level.rs`).
pub fn analysis_options(case: &Case) -> AnalysisOptions {
    let mut opts = AnalysisOptions::default();
    opts.signal.method = case.analysis.method;
    opts.diagnosis.min_band_rms = case.analysis.healthy_band_rms_m_s2;
    if let Some([lo_hz, hi_hz]) = case.analysis.band_hz {
        opts.signal.band = BandSelection::Fixed { lo_hz, hi_hz };
    }
    opts
}

/// Simulates the record the `tasks` share once and runs each one's
/// analysis on it, one after the other (one record in memory).
fn run_job(
    tasks: &[&Task],
    controls: &[&str],
    bar: &ProgressBar,
) -> Vec<Result<RunOutcome, ReplicationError>> {
    let started = Instant::now();
    let simulated = simulate_channel(&tasks[0].spec, tasks[0].case.analysis.channel, bar);
    // Each run's wall time counts the shared simulation: what the run
    // alone would have taken.
    let sim_s = started.elapsed().as_secs_f64();
    match simulated {
        Err(e) => {
            // The first run carries the error; `run_all` reports the first
            // error in task order, which is that run's (a job's runs are in
            // task order), so the others only point to it.
            let first = tasks[0];
            let shared = format!(
                "its simulation is that of {} {} {} mm, which failed",
                first.case.id,
                first.spec.variant.name(),
                first.spec.fault_size_mm
            );
            std::iter::once(Err(e))
                .chain(
                    tasks[1..]
                        .iter()
                        .map(|_| Err(ReplicationError::Usage(shared.clone()))),
                )
                .collect()
        }
        Ok((x, sim)) => {
            let record = Record { x, sim };
            let firsts: Vec<_> = tasks
                .iter()
                .map(|task| {
                    let t0 = Instant::now();
                    analyse(task, &record).map(|first| (first, t0.elapsed().as_secs_f64()))
                })
                .collect();
            let Record { x, sim } = record;
            let runs: Vec<_> = tasks
                .iter()
                .zip(firsts)
                .map(|(task, first)| {
                    first.map(|(first, analysis_s)| {
                        let role = if controls.contains(&task.case.id.as_str()) {
                            RunRole::Control
                        } else {
                            RunRole::Other
                        };
                        let mut run = RunOutcome::new(
                            task.spec.variant,
                            task.spec.fault_size_mm,
                            (&x, sim.spec().fs_hz),
                            first.analyses,
                            role,
                        );
                        run.charts = first.charts;
                        run.unanalysed = first.unanalysed;
                        run.wall_s = sim_s + analysis_s;
                        run
                    })
                })
                .collect();
            // The record is not needed by the re-simulations: free it first.
            drop(x);
            tasks
                .iter()
                .zip(runs)
                .map(|(task, run)| {
                    let mut run = run?;
                    let t0 = Instant::now();
                    for a in &mut run.analyses {
                        a.refit_analysis = refit(task, a.speed.as_ref(), &sim, bar)?;
                    }
                    run.wall_s += t0.elapsed().as_secs_f64();
                    Ok(run)
                })
                .collect()
        }
    }
}

/// A simulated record: the analysed channel and its simulation.
struct Record {
    x: Vec<f64>,
    sim: Simulation,
}

/// A run's analyses of the record, before any re-simulation.
struct FirstAnalysis {
    analyses: Vec<SourcedAnalysis>,
    unanalysed: Vec<Unanalysed>,
    charts: Vec<super::charts::Chart>,
}

/// The record analysed under each of the case's speed sources, and the
/// charts.
fn analyse(task: &Task, record: &Record) -> Result<FirstAnalysis, ReplicationError> {
    let case = task.case;
    let spec = record.sim.spec();
    let (x, sim) = (&record.x, &record.sim);
    let fs = spec.fs_hz;
    let orders = sim.orders();
    let opts = analysis_options(case);
    let mut analyses = Vec::new();
    let mut unanalysed = Vec::new();
    for (i, source) in case.analysis.speed.iter().enumerate() {
        let (profile, speed): (SpeedProfile, Option<SpeedComparison>) = match source {
            SpeedSource::True => (sim.speed().clone(), None),
            SpeedSource::Estimated => {
                let est = estimate_speed(
                    x,
                    fs,
                    &orders,
                    sim.speed(),
                    case.analysis.fit_degree,
                    spec.fault_line().map(Into::into),
                );
                match est {
                    Ok(est) => (est.profile, Some(est.comparison)),
                    // The run's own analysis cannot do without it.
                    Err(e) if i == 0 => return Err(e),
                    Err(e) => {
                        unanalysed.push(Unanalysed {
                            speed_source: source,
                            reason: e.to_string(),
                            speed: None,
                        });
                        continue;
                    }
                }
            }
        };
        match analyze(x, fs, &profile, &orders, &opts) {
            Ok(analysis) => analyses.push(SourcedAnalysis {
                speed_source: source,
                analysis,
                refit_analysis: None,
                speed,
                level_gate: None,
            }),
            Err(e) if i == 0 => return Err(e.into()),
            // A later source's speed the analysis refuses (a track that
            // never leaves standstill) fails that source's checks, which
            // say why; the run's other analyses stand.
            Err(e) => unanalysed.push(Unanalysed {
                speed_source: source,
                reason: e.to_string(),
                speed,
            }),
        }
    }
    let label = run_label(task.spec.variant, task.spec.fault_size_mm);
    let several = case.analysis.speed.is_several();
    let charts = RunCharts {
        label: &label,
        samples: x,
        fs_hz: fs,
        channel: case.analysis.channel.column(),
        truth: sim.speed(),
        speed: analyses
            .iter()
            .find_map(|a| a.speed.as_ref())
            .or_else(|| unanalysed.iter().find_map(|u| u.speed.as_ref())),
        spectra: analyses
            .iter()
            .map(|a| (several.then_some(a.speed_source), &a.analysis))
            .collect(),
        orders: &orders,
    }
    .render()
    .map_err(|e| ReplicationError::Report(e.to_string()))?;
    Ok(FirstAnalysis {
        analyses,
        unanalysed,
        charts,
    })
}

/// The paper's loop: the record re-simulated under the fitted speed and
/// analysed again, when the case asks for it.
fn refit(
    task: &Task,
    estimated: Option<&SpeedComparison>,
    sim: &Simulation,
    bar: &ProgressBar,
) -> Result<Option<Analysis>, ReplicationError> {
    let case = task.case;
    match (case.analysis.refit, estimated) {
        (Refit::ResimulateWithFit, Some(cmp)) if !cmp.fit_coefficients_rpm.is_empty() => {
            let mut refit = task.spec.clone();
            // The fit may dip below zero at the run's slow ends: the shaft
            // is at rest there.
            refit.speed = SpeedSpec::Polynomial {
                coefficients_rpm: cmp.fit_coefficients_rpm.clone(),
                below_zero: BelowZero::HoldAtRest,
            };
            let (x2, sim2) = simulate_channel(&refit, case.analysis.channel, bar)?;
            let opts = analysis_options(case);
            Ok(Some(analyze(
                &x2,
                refit.fs_hz,
                sim2.speed(),
                &sim.orders(),
                &opts,
            )?))
        }
        _ => Ok(None),
    }
}
