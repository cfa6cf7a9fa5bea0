//! `sweep plan`: what a sweep will cost before it runs, from a model of a
//! task's CPU time built on measured constants.
//!
//! A task's CPU time is the simulation, the checksum and the analysis:
//!
//! - simulation: `RHS_EVAL_S` per right-hand-side evaluation plus
//!   `SAMPLE_S` per output sample (interpolation, the channels, the WAV
//!   frame; `NOISY_SAMPLE_S` more when noise is added in a second pass).
//!   Dormand–Prince makes 6 evaluations per step attempt and one per output
//!   sample; its attempts are the steps its cap forces (the 20 µs cap, or
//!   the cap under the shortest fault passage, whichever is shorter) times
//!   `CAP_STEP_FACTOR`, plus `ATTEMPTS_PER_PASSAGE` for every fault passage
//!   (the impact's transient shortens the steps around it). RK4 makes 4
//!   evaluations per fixed step and one per sample.
//! - checksum: `HASH_BYTE_S` per byte of WAV;
//! - analysis: `ORDERS_SAMPLE_S` per sample for the order analysis, and
//!   `TRACKER_SAMPLE_S` per sample for the tracker.
//!
//! The constants were fitted to the run logs of measured sweeps on the
//! 2-core build machine (`docs/sweeps.md` gives the runs and the fit);
//! `sweep plan` prints the estimate, `sweep run` measures the real cost per
//! task into `logs/`, so a user can compare the two on their own machine.

use std::collections::HashMap;

use crate::model::FaultKind;
use crate::simulation::{Simulation, CHANNEL_COUNT};
use crate::solver::{steps_forced_by_pieces, Method};

use super::analysis::OrdersRun;
use super::{Sweep, Task};

/// CPU per right-hand-side evaluation, s.
pub const RHS_EVAL_S: f64 = 2.0e-7;
/// CPU per output sample, s.
pub const SAMPLE_S: f64 = 4.0e-7;
/// Extra CPU per output sample of a noisy record (second pass), s.
pub const NOISY_SAMPLE_S: f64 = 2.0e-7;
/// Step attempts per step the cap forces.
pub const CAP_STEP_FACTOR: f64 = 1.12;
/// Extra step attempts per fault passage.
pub const ATTEMPTS_PER_PASSAGE: f64 = 80.0;
/// Fixed CPU per task (model set-up, equilibrium, files), s.
pub const TASK_SETUP_S: f64 = 5e-3;
/// CPU per byte hashed, s.
pub const HASH_BYTE_S: f64 = 2.5e-9;
/// CPU per sample of the order analysis, s.
pub const ORDERS_SAMPLE_S: f64 = 2.0e-7;
/// CPU per sample of the tracker, s.
pub const TRACKER_SAMPLE_S: f64 = 6.0e-7;
/// Bytes of a record's JSON besides its tables.
pub const JSON_BASE_BYTES: f64 = 9000.0;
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
    step_attempts: f64,
    rhs_per_attempt: f64,
    passages: f64,
}

impl Physics {
    fn of(sim: &Simulation) -> Self {
        let spec = sim.spec();
        let duration_s = spec.duration_s;
        let model = sim.model();
        let passages = if spec.fault == FaultKind::None {
            0.0
        } else {
            model.fault_passages(0.0, duration_s).len() as f64
        };
        let (step_attempts, rhs_per_attempt) = match &spec.integrator {
            Method::Rk4 { step_s, .. } => (duration_s / step_s, 4.0),
            Method::DormandPrince { max_step_s, .. } => {
                let top = model.top_speed_rad_s(0.0, duration_s);
                let capped = duration_s / max_step_s;
                let forced = model
                    .shortest_fault_passage_s(top)
                    .map_or(0.0, |p| steps_forced_by_pieces(duration_s, p));
                (
                    CAP_STEP_FACTOR * capped.max(forced) + ATTEMPTS_PER_PASSAGE * passages,
                    6.0,
                )
            }
        };
        Self {
            samples: sim.n_samples() as f64,
            step_attempts,
            rhs_per_attempt,
            passages,
        }
    }

    fn estimate(&self, sweep: &Sweep, task: &Task, noisy: bool) -> TaskEstimate {
        let n = self.samples;
        let rhs = self.rhs_per_attempt * self.step_attempts + n;
        let per_sample = SAMPLE_S + if noisy { NOISY_SAMPLE_S } else { 0.0 };
        let simulation_cpu_s = TASK_SETUP_S + RHS_EVAL_S * rhs + per_sample * n;
        let wav_bytes = WAV_HEADER_BYTES + (n as u64) * (CHANNEL_COUNT as u64) * 4;
        let checksum_cpu_s = HASH_BYTE_S * wav_bytes as f64;
        let analysis_cpu_s = sweep.file.analysis.as_ref().map_or(0.0, |a| {
            let orders = if a.orders == OrdersRun::Off {
                0.0
            } else {
                ORDERS_SAMPLE_S * n
            };
            let tracker = if a.tracks() {
                TRACKER_SAMPLE_S * n
            } else {
                0.0
            };
            orders + tracker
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
