//! Which runs share a simulation, and the order and pairing in which the
//! workers take them.

use std::sync::{Condvar, Mutex, MutexGuard};

use crate::case::{AnalysedChannel, Case, Refit, SpeedSource};
use crate::simulation::SimulationSpec;

/// One run of a case: the case and the simulation it analyses (one of
/// [`Case::runs`]).
pub(super) struct Task<'a> {
    pub case: &'a Case,
    pub spec: SimulationSpec,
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

/// What decides a run's record: the simulation, with the seed left out
/// when there is no noise (it draws nothing else, `SimulationSpec::seed`),
/// and the analysed channel.
fn record_key(task: &Task) -> (SimulationSpec, AnalysedChannel) {
    let mut spec = task.spec.clone();
    if spec.noise.is_none() {
        spec.seed = 0;
    }
    (spec, task.case.analysis.channel)
}

/// Share of a run's cost that is its analysis and charts rather than the
/// simulation (perf on 7.5 s runs at 512 kHz: the integrator is ~80 %):
/// what a run adds to a job whose record another run already pays for.
const ANALYSIS_SHARE: f64 = 0.2;

/// Records at least this long, s, are [`Job::heavy`] when their speed is
/// estimated: the 60 s cases. The 7.5 s Eq. 25 records track beside any
/// other job (with them, `replicate all` peaks at 221 MB max RSS).
const HEAVY_TRACK_S: f64 = 30.0;

/// Runs analysing one record, simulated once.
pub(super) struct Job {
    /// Indices into the task list, in task order.
    pub tasks: Vec<usize>,
    /// Whether a run tracks the speed of a long record: the tracker's
    /// time-frequency maps grow with the record's duration and peak at
    /// ~130 MB above the record itself for 60 s at 51.2 kHz (heaptrack),
    /// so two such at once would double `replicate all`'s peak memory.
    /// Shorter records ([`HEAVY_TRACK_S`]) track alongside anything.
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
        let heavy = task.case.analysis.speed.contains(SpeedSource::Estimated)
            && task.spec.duration_s >= HEAVY_TRACK_S;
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicBool, Ordering};

    /// A case of `duration_s` at `fs_hz`, its speed `estimated` or true,
    /// with `noise` (and the seed that draws it) or none.
    fn case(id: &str, duration_s: f64, estimated: bool, noise: bool, seed: u64) -> Case {
        let noise = if noise {
            "noise = { snr_db = 0.0, envelope = \"constant\" }"
        } else {
            ""
        };
        let speed = if estimated { "estimated" } else { "true" };
        toml::from_str(&format!(
            r#"
id = "{id}"
title = "t"
paper = "p"
[simulation]
bearing = "crh-axlebox"
fault = "outer"
speed = {{ profile = "constant", speed_rpm = 1800.0 }}
duration_s = {duration_s}
fs_hz = 51200.0
seed = {seed}
{noise}
[analysis]
speed = "{speed}"
"#
        ))
        .expect("test case")
    }

    fn task(case: &Case) -> Task<'_> {
        Task {
            case,
            spec: case.simulation.clone(),
        }
    }

    #[test]
    fn runs_of_one_record_share_a_job_and_others_do_not() {
        // Without noise the seed draws nothing: same record.
        let (a, b) = (
            case("a", 1.0, false, false, 1),
            case("b", 1.0, false, false, 2),
        );
        // With noise it draws the noise: another record.
        let (c, d) = (
            case("c", 1.0, false, true, 1),
            case("d", 1.0, false, true, 2),
        );
        let longer = case("e", 2.0, false, false, 1);
        let tasks = [task(&a), task(&b), task(&c), task(&d), task(&longer)];
        let jobs = jobs(&tasks);
        let groups: Vec<&[usize]> = jobs.iter().map(|j| j.tasks.as_slice()).collect();
        assert_eq!(groups, [&[0, 1][..], &[2], &[3], &[4]]);
        // A shared job costs its simulation once plus each run's analysis.
        let one = tasks[0].cost();
        assert!((jobs[0].cost - (1.0 + ANALYSIS_SHARE) * one).abs() < 1e-12);
    }

    #[test]
    fn the_queue_runs_longest_first_and_never_two_heavy_jobs_at_once() {
        let cases = [
            case("short", 1.0, false, false, 0),
            case("long-heavy", 80.0, true, false, 0),
            case("heavy", 60.0, true, false, 0),
            case("middle", 40.0, false, false, 0),
        ];
        let tasks: Vec<Task> = cases.iter().map(task).collect();
        let jobs = jobs(&tasks);
        let heavy: Vec<bool> = jobs.iter().map(|j| j.heavy).collect();
        assert_eq!(heavy, [false, true, true, false]);
        // A short record's tracker (Eq. 25's 7.5 s) runs beside anything.
        let short_tracked = case("short-tracked", 7.5, true, false, 0);
        assert!(!super::jobs(&[task(&short_tracked)])[0].heavy);
        let queue = Queue::new(&jobs);
        // Longest first; with one heavy job out, the next heavy waits and
        // the next light one goes first.
        let first = queue.take().expect("a job");
        assert_eq!(first.job, 1);
        let second = queue.take().expect("a job");
        assert_eq!(second.job, 3, "the light middle job jumps the heavy one");
        let third = queue.take().expect("a job");
        assert_eq!(third.job, 0);
        // Only the heavy job is left: a worker asking for it waits until
        // the running heavy job is done.
        let released = AtomicBool::new(false);
        std::thread::scope(|s| {
            let waiter = s.spawn(|| {
                let taken = queue.take().map(|t| t.job);
                (taken, released.load(Ordering::SeqCst))
            });
            // Give the waiter time to ask first (it must then wait).
            std::thread::sleep(std::time::Duration::from_millis(50));
            released.store(true, Ordering::SeqCst);
            drop(first);
            let (taken, after_release) = waiter.join().expect("waiter");
            assert_eq!(taken, Some(2));
            assert!(after_release, "a second heavy job started beside the first");
        });
        assert!(queue.take().is_none(), "the queue is empty");
        drop((second, third));
    }
}
