//! What a sweep will cost before it runs: a model of a task's CPU time
//! and disk built on measured constants.
//!
//! A task's CPU time is its simulation, its checksum and its analysis:
//!
//! - simulation: [`STEP_EVAL_S`] per right-hand-side evaluation of a step
//!   attempt (Dormand–Prince makes 6, RK4 4), [`SAMPLE_S`] per output
//!   sample (its own evaluation, the channels, the WAV frame), and
//!   [`NOISY_SAMPLE_S`] more per sample of a noisy record (the second pass
//!   that adds the noise). Dormand–Prince's attempts are the steps its cap
//!   forces (20 µs, or 0.9 of the shortest fault passage when that is
//!   shorter) times a factor that grows with the mean speed (contacts
//!   change faster), plus, in the paper variant, a number per fault
//!   passage (the impact's transient shortens the steps around it; in the
//!   consistent variant the fault adds none measurably).
//! - checksum: [`HASH_BYTE_S`] per byte of WAV;
//! - analysis: reading the channel back ([`READ_SAMPLE_S`] per sample),
//!   the order analysis ([`ORDERS_SAMPLE_LOG_S`] per sample and binary
//!   digit of the sample count: its FFTs), the tracker
//!   ([`TRACKER_SAMPLE_S`] per sample and [`TRACKER_RECORD_S_PER_S`] per
//!   second of record: it decimates high rates).
//!
//! The constants were fitted to the run logs of 82 measured tasks on the
//! 2-core build machine (2 s at 51.2 kHz and 7.5 s at 512 kHz, every fault,
//! both variants, three speed profiles, clean and noisy): the attempt
//! model is within 10 % of every run (5 % RMS), the simulation CPU within
//! 10 % (4 % RMS); `docs/sweeps.md` gives the runs and the fit. `sweep run`
//! measures every task's real cost into `logs/` and `timings.csv`, so a
//! user can check the model on their own machine.

use std::collections::HashMap;

use crate::bearing::Family;
use crate::model::Variant;
use crate::simulation::{Simulation, CHANNEL_COUNT};
use crate::solver::{steps_forced_by_pieces, Method};

use super::analysis::OrdersRun;
use super::{Sweep, Task};

/// CPU per right-hand-side evaluation of a step attempt, s.
pub const STEP_EVAL_S: f64 = 3.11e-7;
/// CPU per output sample, s.
pub const SAMPLE_S: f64 = 2.49e-7;
/// Extra CPU per output sample of a noisy record, s.
pub const NOISY_SAMPLE_S: f64 = 3.43e-7;
/// Dormand–Prince attempts per capped step on a healthy bearing, paper
/// variant: `a + b · mean speed in 1000 rpm`.
pub const PAPER_ATTEMPTS_PER_CAPPED_STEP: (f64, f64) = (0.979, 0.1332);
/// The same, consistent variant (its reciprocal coupling and load path
/// make stiffer contacts).
pub const CONSISTENT_ATTEMPTS_PER_CAPPED_STEP: (f64, f64) = (1.319, 0.2385);
/// Extra attempts per fault passage, paper variant: outer, inner, roller.
pub const PAPER_ATTEMPTS_PER_PASSAGE: [f64; 3] = [61.5, 55.4, 96.8];
/// CPU per byte hashed, s (1.2 GB/s: the CPU's SHA extensions).
pub const HASH_BYTE_S: f64 = 0.85e-9;
/// CPU per sample read back from the WAV for the analysis, s.
pub const READ_SAMPLE_S: f64 = 1.35e-7;
/// CPU of the order analysis per sample and per log2 of the sample count, s.
pub const ORDERS_SAMPLE_LOG_S: f64 = 8.7e-9;
/// CPU of the tracker per sample, s…
pub const TRACKER_SAMPLE_S: f64 = 4.3e-8;
/// …and per second of record, s/s.
pub const TRACKER_RECORD_S_PER_S: f64 = 9.5e-3;
/// Bytes of a record's JSON besides its tables.
pub const JSON_BASE_BYTES: f64 = 6000.0;
/// Bytes of JSON per second of record (the 100 Hz speed table).
pub const JSON_BYTES_PER_S: f64 = 5200.0;
/// Bytes of JSON per fault passage (its time).
pub const JSON_BYTES_PER_PASSAGE: f64 = 26.0;

/// Header bytes of the float32 WAV (`io::WavSink`).
const WAV_HEADER_BYTES: u64 = 58;

/// The estimate for one task.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TaskEstimate {
    /// CPU time, s: the three below.
    pub cpu_s: f64,
    /// Simulating and writing, s.
    pub simulation_cpu_s: f64,
    /// Hashing, s.
    pub checksum_cpu_s: f64,
    /// Analysing, s.
    pub analysis_cpu_s: f64,
    /// Integrator step attempts.
    pub step_attempts: f64,
    /// Bytes on disk (WAV and JSON).
    pub bytes: u64,
}

/// A task's estimate, or why the simulator refuses it.
#[derive(Debug, Clone, PartialEq)]
pub enum Estimate {
    /// It will run.
    Runs(TaskEstimate),
    /// It will fail: the simulator's message.
    Refused(String),
}

/// The estimate of every task of `sweep`, in plan order. Each distinct
/// simulation (noise and seed aside) is built once: its model, its
/// equilibrium and its fault passages.
pub fn estimate_sweep(sweep: &Sweep) -> Vec<Estimate> {
    let mut built: HashMap<String, Result<Physics, String>> = HashMap::new();
    sweep
        .tasks
        .iter()
        .map(|task| {
            let mut spec = sweep.runnable_spec(task);
            let noisy = spec.noise.is_some();
            spec.noise = None;
            spec.seed = 0;
            let key = serde_json::to_string(&spec).expect("plain data serialises");
            let physics = built
                .entry(key)
                .or_insert_with(|| {
                    Simulation::new(&spec)
                        .map(|sim| Physics::of(&sim))
                        .map_err(|e| e.to_string())
                })
                .clone();
            match physics {
                Ok(p) => Estimate::Runs(p.estimate(sweep, task, noisy)),
                Err(e) => Estimate::Refused(e),
            }
        })
        .collect()
}

/// What the cost of a simulation depends on.
#[derive(Debug, Clone, Copy)]
struct Physics {
    samples: f64,
    duration_s: f64,
    step_attempts: f64,
    evals_per_attempt: f64,
    passages: f64,
}

impl Physics {
    fn of(sim: &Simulation) -> Self {
        let spec = sim.spec();
        let duration_s = spec.duration_s;
        let model = sim.model();
        let passages = if spec.fault.is_none() {
            0.0
        } else {
            model.fault_passages(0.0, duration_s).len() as f64
        };
        let (step_attempts, evals_per_attempt) = match &spec.integrator {
            Method::Rk4 { step_s, .. } => (duration_s / step_s, 4.0),
            Method::DormandPrince { max_step_s, .. } => {
                let top = model.top_speed_rad_s(0.0, duration_s);
                let capped = duration_s / max_step_s;
                let forced = model
                    .shortest_fault_passage_s(top)
                    .map_or(0.0, |p| steps_forced_by_pieces(duration_s, p));
                let mean_krpm = 60.0 * sim.speed().revolutions(duration_s) / duration_s / 1000.0;
                let ((a, b), per_passage) = match spec.variant {
                    Variant::Paper => {
                        let k = match spec.fault {
                            Some(Family::Outer) => PAPER_ATTEMPTS_PER_PASSAGE[0],
                            Some(Family::Inner) => PAPER_ATTEMPTS_PER_PASSAGE[1],
                            Some(Family::Roller) => PAPER_ATTEMPTS_PER_PASSAGE[2],
                            None => 0.0,
                        };
                        (PAPER_ATTEMPTS_PER_CAPPED_STEP, k)
                    }
                    Variant::Consistent => (CONSISTENT_ATTEMPTS_PER_CAPPED_STEP, 0.0),
                };
                (
                    capped.max(forced) * (a + b * mean_krpm) + per_passage * passages,
                    6.0,
                )
            }
        };
        Self {
            samples: sim.n_samples() as f64,
            duration_s,
            step_attempts,
            evals_per_attempt,
            passages,
        }
    }

    fn estimate(&self, sweep: &Sweep, task: &Task, noisy: bool) -> TaskEstimate {
        let n = self.samples;
        let per_sample = SAMPLE_S + if noisy { NOISY_SAMPLE_S } else { 0.0 };
        let simulation_cpu_s =
            STEP_EVAL_S * self.evals_per_attempt * self.step_attempts + per_sample * n;
        let wav_bytes = WAV_HEADER_BYTES + (n as u64) * (CHANNEL_COUNT as u64) * 4;
        let checksum_cpu_s = HASH_BYTE_S * wav_bytes as f64;
        let analysis_cpu_s = sweep.file.analysis.as_ref().map_or(0.0, |a| {
            let orders = if a.orders == OrdersRun::Off {
                0.0
            } else {
                ORDERS_SAMPLE_LOG_S * n * n.max(2.0).log2()
            };
            let tracker = if a.tracks() {
                TRACKER_SAMPLE_S * n + TRACKER_RECORD_S_PER_S * self.duration_s
            } else {
                0.0
            };
            READ_SAMPLE_S * n + orders + tracker
        });
        let json_bytes = JSON_BASE_BYTES
            + JSON_BYTES_PER_S * task.spec.duration_s
            + JSON_BYTES_PER_PASSAGE * self.passages;
        TaskEstimate {
            cpu_s: simulation_cpu_s + checksum_cpu_s + analysis_cpu_s,
            simulation_cpu_s,
            checksum_cpu_s,
            analysis_cpu_s,
            step_attempts: self.step_attempts,
            bytes: wav_bytes + json_bytes.round() as u64,
        }
    }
}
