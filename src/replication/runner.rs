//! Running the simulations and analyses of a set of cases.

use std::time::Instant;

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use super::charts::RunCharts;
use super::outcome::{RunOutcome, SpeedComparison};
use super::speed::{estimate_speed, fault_family};
use super::ReplicationError;
use crate::case::{AnalysedChannel, Case, Refit, SpeedSource};
use crate::model::Variant;
use crate::signal::{analyze, AnalysisOptions, BandSelection};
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

/// One unit of work: a case's run.
struct Task<'a> {
    case: &'a Case,
    variant: Variant,
    fault_size_mm: f64,
}

impl Task<'_> {
    /// Rough CPU cost, s, only to order the queue: per simulation
    /// 0.3 s per simulated second (integrator steps) plus 0.6 µs per output
    /// sample (the per-sample RHS, the analysis), fitted to this machine's
    /// runs (a 7.5 s run at 512 kHz ≈ 4.5 s, a 60 s run at 51.2 kHz with its
    /// re-simulation ≈ 35 s). A re-simulated case counts twice.
    fn cost(&self) -> f64 {
        let sim = &self.case.simulation;
        let sims = match self.case.analysis.refit {
            Refit::ResimulateWithFit => 2.0,
            _ => 1.0,
        };
        sims * (0.3 * sim.duration_s + 0.6e-6 * sim.duration_s * sim.fs_hz)
    }
}

/// Runs every run of every case, in parallel, and returns them grouped by
/// case in input order.
pub fn run_all(
    cases: &[Case],
    opts: &RunOptions,
) -> Result<Vec<Vec<RunOutcome>>, ReplicationError> {
    let tasks: Vec<Task> = cases
        .iter()
        .flat_map(|case| {
            case.runs()
                .into_iter()
                .map(move |(variant, fault_size_mm)| Task {
                    case,
                    variant,
                    fault_size_mm,
                })
        })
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
    // Longest first from one shared queue (LPT scheduling): the 60 s runs
    // start at once instead of being left for last behind a split of the
    // list, so the workers finish together.
    let mut order: Vec<usize> = (0..tasks.len()).collect();
    order.sort_by(|&a, &b| tasks[b].cost().total_cmp(&tasks[a].cost()));
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<Result<RunOutcome, ReplicationError>>>> =
        tasks.iter().map(|_| Mutex::new(None)).collect();
    pool.install(|| {
        rayon::broadcast(|_| {
            while let Some(&i) = order.get(next.fetch_add(1, Ordering::Relaxed)) {
                let task = &tasks[i];
                let bar = multi.insert_before(&overall, ProgressBar::new(0));
                bar.set_style(
                    ProgressStyle::with_template("{prefix:>24} {bar:30} {percent:>3}%")
                        .expect("static template"),
                );
                bar.set_prefix(format!(
                    "{} {:?} {} mm",
                    task.case.id, task.variant, task.fault_size_mm
                ));
                let out = run_one(task, &bar);
                bar.finish_and_clear();
                multi.remove(&bar);
                overall.inc(1);
                *slots[i].lock().unwrap_or_else(|e| e.into_inner()) = Some(out);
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

fn channel_name(c: AnalysedChannel) -> &'static str {
    match c {
        AnalysedChannel::RightOuterY => "right_outer_y_m_s2",
        AnalysedChannel::RightOuterX => "right_outer_x_m_s2",
        AnalysedChannel::RightResonator => "right_resonator_y_m_s2",
        AnalysedChannel::LeftOuterY => "left_outer_y_m_s2",
    }
}

/// Simulates `spec` and returns the analysed channel (noise added when the
/// spec asks for it) and the simulation.
fn simulate_channel(
    spec: &SimulationSpec,
    channel: AnalysedChannel,
    bar: &ProgressBar,
) -> Result<(Vec<f64>, Simulation), ReplicationError> {
    let sim = Simulation::new(spec)?;
    let ch = channel_index(channel_name(channel)).expect("known channel");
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

fn analysis_options(case: &Case) -> AnalysisOptions {
    let mut opts = AnalysisOptions {
        method: case.analysis.method,
        ..AnalysisOptions::default()
    };
    opts.diagnosis.min_band_rms = case.analysis.healthy_band_rms_m_s2;
    if let Some([lo_hz, hi_hz]) = case.analysis.band_hz {
        opts.band = BandSelection::Fixed { lo_hz, hi_hz };
    }
    opts
}

fn run_one(task: &Task, bar: &ProgressBar) -> Result<RunOutcome, ReplicationError> {
    let started = Instant::now();
    let case = task.case;
    let mut spec = case.simulation.clone();
    spec.variant = task.variant;
    spec.fault_size_mm = task.fault_size_mm;
    let (x, sim) = simulate_channel(&spec, case.analysis.channel, bar)?;
    let fs = spec.fs_hz;
    let orders = sim.orders();
    let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let rms = (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
    let opts = analysis_options(case);

    let (profile, speed): (SpeedProfile, Option<SpeedComparison>) = match case.analysis.speed {
        SpeedSource::True => (sim.speed().clone(), None),
        SpeedSource::Estimated => {
            let est = estimate_speed(
                &x,
                fs,
                &orders,
                sim.speed(),
                case.analysis.fit_degree,
                fault_family(spec.fault, spec.variant),
            )?;
            (est.profile, Some(est.comparison))
        }
    };
    let analysis = analyze(&x, fs, &profile, &orders, &opts)?;
    let label = format!("{:?}, L0 = {} mm", task.variant, task.fault_size_mm).to_lowercase();
    let charts = RunCharts {
        label: &label,
        samples: &x,
        fs_hz: fs,
        channel: channel_name(case.analysis.channel),
        truth: sim.speed(),
        speed: speed.as_ref(),
        analysis: &analysis,
        orders: &orders,
    }
    .render()
    .map_err(|e| ReplicationError::Report(e.to_string()))?;
    drop(x);

    let refit_analysis = match (case.analysis.refit, &speed) {
        (Refit::ResimulateWithFit, Some(cmp)) if !cmp.fit_coefficients_rpm.is_empty() => {
            let mut refit = spec.clone();
            // The fit may dip below zero at the run's slow ends: the shaft
            // is at rest there.
            refit.speed = SpeedSpec::Polynomial {
                coefficients_rpm: cmp.fit_coefficients_rpm.clone(),
                below_zero: BelowZero::HoldAtRest,
            };
            let (x2, sim2) = simulate_channel(&refit, case.analysis.channel, bar)?;
            Some(analyze(&x2, fs, sim2.speed(), &orders, &opts)?)
        }
        _ => None,
    };
    Ok(RunOutcome {
        variant: task.variant,
        fault_size_mm: task.fault_size_mm,
        wall_s: started.elapsed().as_secs_f64(),
        peak_accel_m_s2: peak,
        rms_accel_m_s2: rms,
        analysis,
        refit_analysis,
        speed,
        charts,
    })
}
