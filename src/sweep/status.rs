//! `sweep status`: which tasks of a sweep have their record, which failed
//! and which are still to run, read from the output directory alone.

use std::collections::HashSet;

use super::record::{inspect, read_failure, Depth, FailureDoc, RecordDoc, RecordState};
use super::{Layout, Sweep, SweepError};

/// Where a task stands.
#[derive(Debug, Clone, PartialEq)]
pub enum TaskState {
    /// Its record is whole.
    Done(Box<RecordDoc>),
    /// Its last run failed.
    Failed(Box<FailureDoc>),
    /// Not run yet, or interrupted.
    Missing,
    /// Something is in `records/` that is not its whole record (it is
    /// computed again by the next run), and why.
    Damaged(String),
}

/// The state of every task of a sweep, in plan order, and what else the
/// directory holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Status {
    /// One entry per task.
    pub states: Vec<TaskState>,
    /// Files in `records/` that belong to no task.
    pub stray: Vec<String>,
    /// Tasks with files in `work/`: running now, or interrupted.
    pub in_work: usize,
}

impl Status {
    /// Tasks with a whole record.
    pub fn done(&self) -> usize {
        self.count(|s| matches!(s, TaskState::Done(_)))
    }
    /// Tasks whose last run failed.
    pub fn failed(&self) -> usize {
        self.count(|s| matches!(s, TaskState::Failed(_)))
    }
    /// Tasks still without a record (damaged ones included).
    pub fn missing(&self) -> usize {
        self.count(|s| matches!(s, TaskState::Missing | TaskState::Damaged(_)))
    }
    /// Whether every task has its record.
    pub fn complete(&self) -> bool {
        self.done() == self.states.len()
    }

    fn count(&self, f: impl Fn(&TaskState) -> bool) -> usize {
        self.states.iter().filter(|s| f(s)).count()
    }
}

/// Reads where every task of `sweep` stands in `layout`. `depth` says
/// whether every WAV is hashed (`Checksum`) or only its size checked.
pub fn scan(layout: &Layout, sweep: &Sweep, depth: Depth) -> Result<Status, SweepError> {
    let states = sweep
        .tasks
        .iter()
        .map(|task| match inspect(layout, sweep, task, depth) {
            RecordState::Valid(doc) => TaskState::Done(doc),
            RecordState::Absent => match read_failure(layout, sweep, task) {
                Some(f) => TaskState::Failed(Box::new(f)),
                None => TaskState::Missing,
            },
            RecordState::Invalid(why) => match read_failure(layout, sweep, task) {
                Some(f) => TaskState::Failed(Box::new(f)),
                None => TaskState::Damaged(why),
            },
        })
        .collect();
    let ids: HashSet<&str> = sweep.tasks.iter().map(|t| t.id.as_str()).collect();
    let mut stray = Vec::new();
    for name in entries(layout, &layout.records())? {
        let ours = name
            .strip_suffix(".wav")
            .or_else(|| name.strip_suffix(".json"))
            .is_some_and(|stem| ids.contains(stem));
        if !ours {
            stray.push(name);
        }
    }
    let in_work: HashSet<String> = entries(layout, &layout.work())?
        .into_iter()
        .map(|n| n.trim_end_matches(".lock").to_string())
        .collect();
    Ok(Status {
        states,
        stray,
        in_work: in_work.len(),
    })
}

/// File names in `dir`, sorted; none when it does not exist.
fn entries(_layout: &Layout, dir: &std::path::Path) -> Result<Vec<String>, SweepError> {
    let read = match std::fs::read_dir(dir) {
        Ok(r) => r,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(SweepError::io(dir, "list")(e)),
    };
    let mut names: Vec<String> = read
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    Ok(names)
}
