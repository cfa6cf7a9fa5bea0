//! Which runs share a simulation, and the order and pairing in which the
//! workers take them.

use std::sync::{Condvar, Mutex, MutexGuard};

use crate::case::{AnalysedChannel, Case, Refit, SpeedSource};
use crate::model::Variant;
use crate::simulation::SimulationSpec;

/// One run of a case.
pub(super) struct Task<'a> {
    pub case: &'a Case,
    pub variant: Variant,
    pub fault_size_mm: f64,
}

impl Task<'_> {
    /// The simulation this run analyses.
    pub fn spec(&self) -> SimulationSpec {
        let mut spec = self.case.simulation.clone();
        spec.variant = self.variant;
        spec.fault_size_mm = self.fault_size_mm;
        spec
    }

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

/// What decides a run's record: the simulation, with the seed left out
/// when there is no noise (it draws nothing else, `SimulationSpec::seed`),
/// and the analysed channel.
fn record_key(task: &Task) -> (SimulationSpec, AnalysedChannel) {
    let mut spec = task.spec();
    if spec.noise.is_none() {
        spec.seed = 0;
    }
    (spec, task.case.analysis.channel)
}

/// Share of a run's cost that is its analysis and charts rather than the
/// simulation (perf on 7.5 s runs at 512 kHz: the integrator is ~80 %):
/// what a run adds to a job whose record another run already pays for.
const ANALYSIS_SHARE: f64 = 0.2;

/// Runs analysing one record, simulated once.
pub(super) struct Job {
    /// Indices into the task list, in task order.
    pub tasks: Vec<usize>,
    /// Whether a run estimates its speed: the tracker's whole-record spectra
    /// and time-frequency maps peak at ~130 MB above the record itself
    /// (heaptrack, 60 s at 51.2 kHz), so two at once would pass the memory
    /// budget of `replicate all`.
    pub heavy: bool,
    cost: f64,
}

/// Groups `tasks` by record (bit-identical simulations run once: the
/// fault-size sweeps' 1 mm runs are the Eq. 25 cases' records).
pub(super) fn jobs(tasks: &[Task]) -> Vec<Job> {
    let keys: Vec<_> = tasks.iter().map(record_key).collect();
    let mut jobs: Vec<Job> = Vec::new();
    let mut key_of_job: Vec<usize> = Vec::new();
    for (i, task) in tasks.iter().enumerate() {
        let heavy = task.case.analysis.speed == SpeedSource::Estimated;
        match key_of_job.iter().position(|&k| keys[k] == keys[i]) {
            Some(j) => {
                let job = &mut jobs[j];
                job.tasks.push(i);
                job.heavy |= heavy;
                job.cost += ANALYSIS_SHARE * task.cost();
            }
            None => {
                key_of_job.push(i);
                jobs.push(Job {
                    tasks: vec![i],
                    heavy,
                    cost: task.cost(),
                });
            }
        }
    }
    jobs
}

/// The shared queue: longest first (LPT scheduling: the 60 s runs start at
/// once instead of being left for last, so the workers finish together),
/// except that a heavy job waits while another runs and the next light job
/// goes first. The heavy jobs are a small part of the total, so the other
/// worker always has light ones to take meanwhile.
pub(super) struct Queue<'a> {
    jobs: &'a [Job],
    state: Mutex<QueueState>,
    wake: Condvar,
}

struct QueueState {
    pending: Vec<usize>,
    heavy_running: bool,
}

/// A job taken from the queue; dropping it (also on a panic) returns its
/// heavy slot.
pub(super) struct Taken<'q, 'a> {
    queue: &'q Queue<'a>,
    /// Index into the job list.
    pub job: usize,
}

impl Drop for Taken<'_, '_> {
    fn drop(&mut self) {
        if self.queue.jobs[self.job].heavy {
            self.queue.lock().heavy_running = false;
            self.queue.wake.notify_all();
        }
    }
}

impl<'a> Queue<'a> {
    /// All of `jobs`, longest first.
    pub fn new(jobs: &'a [Job]) -> Self {
        let mut pending: Vec<usize> = (0..jobs.len()).collect();
        pending.sort_by(|&a, &b| jobs[b].cost.total_cmp(&jobs[a].cost));
        Self {
            jobs,
            state: Mutex::new(QueueState {
                pending,
                heavy_running: false,
            }),
            wake: Condvar::new(),
        }
    }

    fn lock(&self) -> MutexGuard<'_, QueueState> {
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The next job this worker may run, waiting while only a heavy one is
    /// left and another heavy one runs; `None` when the queue is empty.
    pub fn take(&self) -> Option<Taken<'_, 'a>> {
        let mut state = self.lock();
        loop {
            if state.pending.is_empty() {
                return None;
            }
            let free = !state.heavy_running;
            if let Some(k) = state
                .pending
                .iter()
                .position(|&j| free || !self.jobs[j].heavy)
            {
                let job = state.pending.remove(k);
                if self.jobs[job].heavy {
                    state.heavy_running = true;
                }
                return Some(Taken { queue: self, job });
            }
            state = self.wake.wait(state).unwrap_or_else(|e| e.into_inner());
        }
    }
}
