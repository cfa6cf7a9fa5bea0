//! Where, when and at what cost a task ran: `logs/<id>.json`, one per task
//! (its latest run), gathered into `timings.csv` by `sweep merge`. Kept out
//! of the records, which must not depend on any of it.

/// `format` of a run log.
pub const LOG_FORMAT: &str = "axlebox-sweep-log-v1";

/// One task's latest run.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunLog {
    /// [`LOG_FORMAT`].
    pub format: String,
    /// The task's position in plan order.
    pub task_index: usize,
    /// The task's id.
    pub task_id: String,
    /// `written` or `failed`.
    pub outcome: String,
    /// Host name.
    pub host: String,
    /// Process id.
    pub pid: u32,
    /// The run's share: `all`, `K/N` or `task I`.
    pub shard: String,
    /// `$SLURM_ARRAY_JOB_ID_$SLURM_ARRAY_TASK_ID` or `$SLURM_JOB_ID`, when
    /// run under Slurm.
    pub slurm_job: Option<String>,
    /// Start, s since the Unix epoch.
    pub started_unix_s: f64,
    /// Wall time of the task, s.
    pub wall_s: f64,
    /// CPU time of the task's thread, s: all of it…
    pub cpu_s: f64,
    /// …of which simulating and writing the WAV…
    pub simulation_cpu_s: f64,
    /// …hashing it…
    pub checksum_cpu_s: f64,
    /// …and analysing it.
    pub analysis_cpu_s: f64,
    /// Bytes of the record (WAV and JSON); 0 when failed.
    pub bytes: u64,
    /// Integrator steps accepted and rejected, right-hand-side evaluations
    /// and output samples: the cost model's inputs (0 when failed).
    pub solver_steps: u64,
    /// See `solver_steps`.
    pub solver_rejected: u64,
    /// See `solver_steps`.
    pub rhs_evals: u64,
    /// See `solver_steps`.
    pub samples: u64,
}

/// CPU time of the calling thread, s (wall-clock-free: other processes
/// on the machine do not inflate it).
pub fn thread_cpu_s() -> f64 {
    cpu_clock_s(CpuClock::Thread)
}

/// CPU time of the whole process, all threads, s.
pub fn process_cpu_s() -> f64 {
    cpu_clock_s(CpuClock::Process)
}

enum CpuClock {
    Thread,
    Process,
}

#[cfg(target_os = "linux")]
fn cpu_clock_s(clock: CpuClock) -> f64 {
    let id = match clock {
        CpuClock::Thread => libc::CLOCK_THREAD_CPUTIME_ID,
        CpuClock::Process => libc::CLOCK_PROCESS_CPUTIME_ID,
    };
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec for the call's duration.
    let rc = unsafe { libc::clock_gettime(id, &mut ts) };
    if rc != 0 {
        return f64::NAN;
    }
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

/// Elsewhere no CPU clock is read: the figures are not available.
#[cfg(not(target_os = "linux"))]
fn cpu_clock_s(_clock: CpuClock) -> f64 {
    f64::NAN
}

/// This machine's host name (`unknown` when it cannot be read).
pub fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "unknown".into())
}

/// The Slurm job this process runs in, if any.
pub fn slurm_job() -> Option<String> {
    let var = |name| std::env::var(name).ok().filter(|v: &String| !v.is_empty());
    match (var("SLURM_ARRAY_JOB_ID"), var("SLURM_ARRAY_TASK_ID")) {
        (Some(job), Some(task)) => Some(format!("{job}_{task}")),
        _ => var("SLURM_JOB_ID"),
    }
}

/// Now, s since the Unix epoch.
pub fn unix_time_s() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[cfg(target_os = "linux")]
    fn the_thread_clock_counts_work_not_sleep() {
        let c0 = thread_cpu_s();
        std::thread::sleep(std::time::Duration::from_millis(30));
        let slept = thread_cpu_s() - c0;
        let mut x = 0u64;
        let c1 = thread_cpu_s();
        for i in 0..20_000_000u64 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(i);
        }
        std::hint::black_box(x);
        let worked = thread_cpu_s() - c1;
        assert!(slept < 0.01, "sleeping cost {slept} s of CPU");
        assert!(worked > 0.0, "{worked}");
        assert!(process_cpu_s() >= worked);
    }
}
