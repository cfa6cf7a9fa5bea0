//! Which tasks one `sweep run` takes: all, shard K of N, or one task.
//!
//! Shards are numbered from 1, like the task ids of a Slurm array submitted
//! with `--array=1-N` (`$SLURM_ARRAY_TASK_ID` of `$SLURM_ARRAY_TASK_COUNT`).
//! Task i (0-based, in plan order) belongs to shard (i mod N) + 1: a
//! round-robin that depends on nothing but i and N, so every machine agrees,
//! and that spreads neighbouring tasks (same physics, other noise) over the
//! shards, which evens out their cost.

use super::task::looks_like_id;
use super::{SweepError, Task};

/// The share of a sweep one run takes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Selection {
    /// Every task.
    All,
    /// Shard `k` of `n` (1 ≤ k ≤ n).
    Shard { k: usize, n: usize },
    /// One task, by index or id.
    Task(TaskRef),
}

/// A task named on the command line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum TaskRef {
    /// 0-based index in plan order.
    Index(usize),
    /// Task id.
    Id(String),
}

impl Selection {
    /// Parses `--shard K/N`.
    pub fn parse_shard(text: &str) -> Result<Self, SweepError> {
        let bad = |rule: String| SweepError::Selection {
            field: "shard",
            value: text.to_string(),
            rule,
        };
        let Some((k, n)) = text.split_once('/') else {
            return Err(bad("expected K/N, shard K of N (e.g. 3/8)".into()));
        };
        let number = |s: &str, what: &str| {
            s.trim()
                .parse::<usize>()
                .map_err(|_| bad(format!("{what} `{s}` is not a whole number")))
        };
        let (k, n) = (number(k, "K")?, number(n, "N")?);
        if n == 0 {
            return Err(bad("N must be at least 1".into()));
        }
        if k == 0 {
            return Err(bad(format!(
                "shards are numbered 1..={n}, as the task ids of a Slurm array \
                 submitted with --array=1-{n}"
            )));
        }
        if k > n {
            return Err(bad(format!(
                "K = {k} exceeds N = {n}; shards are numbered 1..={n}"
            )));
        }
        Ok(Selection::Shard { k, n })
    }

    /// Parses `--task I|ID`: a task id (16 hex digits, even when they are
    /// all decimal), else a 0-based index.
    pub fn parse_task(text: &str) -> Self {
        let text = text.trim();
        if looks_like_id(text) {
            return Selection::Task(TaskRef::Id(text.to_string()));
        }
        match text.parse::<usize>() {
            Ok(i) => Selection::Task(TaskRef::Index(i)),
            Err(_) => Selection::Task(TaskRef::Id(text.to_string())),
        }
    }

    /// The tasks of `tasks` this selection takes, in plan order; a task
    /// that does not exist is an error naming the range or the option.
    pub fn pick<'a>(&self, tasks: &'a [Task]) -> Result<Vec<&'a Task>, SweepError> {
        match self {
            Selection::All => Ok(tasks.iter().collect()),
            Selection::Shard { k, n } => Ok(tasks
                .iter()
                .filter(|t| shard_of(t.index, *n) == *k)
                .collect()),
            Selection::Task(r) => {
                let found = match r {
                    TaskRef::Index(i) => tasks.get(*i),
                    TaskRef::Id(id) => tasks.iter().find(|t| t.id == *id),
                };
                let value = match r {
                    TaskRef::Index(i) => i.to_string(),
                    TaskRef::Id(id) => id.clone(),
                };
                found.map(|t| vec![t]).ok_or_else(|| SweepError::Selection {
                    field: "task",
                    value,
                    rule: format!(
                        "no such task: give an index 0..={} or an id from `sweep plan`",
                        tasks.len().saturating_sub(1)
                    ),
                })
            }
        }
    }

    /// How the selection is written in logs: `all`, `3/8`, `task 5`.
    pub fn label(&self) -> String {
        match self {
            Selection::All => "all".into(),
            Selection::Shard { k, n } => format!("{k}/{n}"),
            Selection::Task(TaskRef::Index(i)) => format!("task {i}"),
            Selection::Task(TaskRef::Id(id)) => format!("task {id}"),
        }
    }
}

/// The 1-based shard of `n` that task `index` belongs to.
pub fn shard_of(index: usize, n: usize) -> usize {
    index % n.max(1) + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_refuse_what_slurm_would_not_number() {
        assert_eq!(
            Selection::parse_shard("3/8").unwrap(),
            Selection::Shard { k: 3, n: 8 }
        );
        for (bad, says) in [
            ("3/2", "K = 3 exceeds N = 2"),
            ("0/4", "numbered 1..=4"),
            ("1/0", "N must be at least 1"),
            ("2", "expected K/N"),
            ("a/3", "K `a` is not a whole number"),
            ("-1/3", "K `-1` is not a whole number"),
        ] {
            let err = Selection::parse_shard(bad).unwrap_err().to_string();
            assert!(err.starts_with(&format!("shard {bad}: ")), "{err}");
            assert!(err.contains(says), "{bad}: {err}");
        }
    }

    #[test]
    fn every_index_has_exactly_one_shard_and_shards_are_balanced() {
        for n in 1..=9 {
            let mut sizes = vec![0usize; n];
            for i in 0..50 {
                let k = shard_of(i, n);
                assert!((1..=n).contains(&k));
                sizes[k - 1] += 1;
            }
            let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
            assert!(hi - lo <= 1, "{n}: {sizes:?}");
        }
        assert_eq!(shard_of(0, 8), 1);
        assert_eq!(shard_of(7, 8), 8);
        assert_eq!(shard_of(8, 8), 1);
    }

    #[test]
    fn a_task_is_an_index_or_an_id() {
        assert_eq!(
            Selection::parse_task("12"),
            Selection::Task(TaskRef::Index(12))
        );
        assert_eq!(
            Selection::parse_task("a3f09c1d2b4e5f60"),
            Selection::Task(TaskRef::Id("a3f09c1d2b4e5f60".into()))
        );
        // An id whose 16 hex digits happen to be decimal is still an id.
        assert_eq!(
            Selection::parse_task("1234567890123456"),
            Selection::Task(TaskRef::Id("1234567890123456".into()))
        );
    }
}
