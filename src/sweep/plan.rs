//! `sweep plan`: the tasks with their estimates, totals, and how a Slurm
//! array of N shards would split them.

use super::cost::{estimate_sweep, Estimate, TaskEstimate};
use super::shard::shard_of;
use super::{Sweep, TaskParams};

/// A sweep's plan, as `sweep plan --json` prints it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Plan {
    /// The sweep's id, title and fingerprint.
    pub sweep: PlannedSweep,
    /// Tasks.
    pub tasks: usize,
    /// Tasks the simulator refuses (they will fail).
    pub refused: usize,
    /// Totals over the tasks that run.
    pub estimate: Totals,
    /// The split into shards, when asked for.
    pub shards: Option<ShardPlan>,
    /// Every task, in plan order.
    pub task_list: Vec<PlannedTask>,
}

/// Which sweep a plan is of.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlannedSweep {
    pub id: String,
    pub title: String,
    pub fingerprint: String,
}

/// Estimated totals.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Totals {
    /// CPU time, s.
    pub cpu_s: f64,
    /// Of which simulating, s.
    pub simulation_cpu_s: f64,
    /// Hashing, s.
    pub checksum_cpu_s: f64,
    /// Analysing, s.
    pub analysis_cpu_s: f64,
    /// Disk, bytes.
    pub bytes: f64,
}

/// A Slurm array of `count` shards (`--array=1-count`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ShardPlan {
    /// Shards.
    pub count: usize,
    /// Estimated CPU of each, s (shard k at index k - 1).
    pub cpu_s: Vec<f64>,
    /// The largest of them, s: the array's wall time on one core per shard.
    pub cpu_s_max: f64,
    /// The shard it is.
    pub slowest: usize,
    /// Most tasks a shard holds.
    pub tasks_max: usize,
}

/// One task of a plan.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlannedTask {
    pub index: usize,
    pub id: String,
    /// Its shard, when the plan is split.
    pub shard: Option<usize>,
    pub parameters: TaskParams,
    /// `None` when refused.
    pub estimate: Option<TaskEstimate>,
    /// The simulator's refusal.
    pub refused: Option<String>,
}

/// The plan of `sweep`, split into `shards` when given.
pub fn plan(sweep: &Sweep, shards: Option<usize>) -> Plan {
    let estimates = estimate_sweep(sweep);
    let mut totals = Totals::default();
    let mut task_list = Vec::with_capacity(sweep.tasks.len());
    let mut per_shard = shards.map(|n| vec![0.0; n.max(1)]);
    for (task, e) in sweep.tasks.iter().zip(estimates) {
        let shard = shards.map(|n| shard_of(task.index, n));
        let (estimate, refused) = match e {
            Estimate::Runs(t) => (Some(t), None),
            Estimate::Refused(m) => (None, Some(m)),
        };
        if let Some(t) = &estimate {
            totals.cpu_s += t.cpu_s;
            totals.simulation_cpu_s += t.simulation_cpu_s;
            totals.checksum_cpu_s += t.checksum_cpu_s;
            totals.analysis_cpu_s += t.analysis_cpu_s;
            totals.bytes += t.bytes as f64;
            if let (Some(per), Some(k)) = (per_shard.as_mut(), shard) {
                per[k - 1] += t.cpu_s;
            }
        }
        task_list.push(PlannedTask {
            index: task.index,
            id: task.id.clone(),
            shard,
            parameters: task.params.clone(),
            estimate,
            refused,
        });
    }
    let shards = per_shard.map(|cpu_s| {
        let (slowest, cpu_s_max) =
            cpu_s
                .iter()
                .enumerate()
                .fold((0, 0.0), |m, (i, &c)| if c > m.1 { (i, c) } else { m });
        ShardPlan {
            count: cpu_s.len(),
            tasks_max: sweep.tasks.len().div_ceil(cpu_s.len()),
            cpu_s,
            cpu_s_max,
            slowest: slowest + 1,
        }
    });
    Plan {
        sweep: PlannedSweep {
            id: sweep.file.id.clone(),
            title: sweep.file.title.clone(),
            fingerprint: sweep.fingerprint.clone(),
        },
        tasks: sweep.tasks.len(),
        refused: task_list.iter().filter(|t| t.refused.is_some()).count(),
        estimate: totals,
        shards,
        task_list,
    }
}
