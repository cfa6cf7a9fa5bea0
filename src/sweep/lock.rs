//! One process at a time per task: an exclusive advisory lock (`flock`) on
//! the task's lock file, held while the task runs.
//!
//! The kernel drops the lock when its holder dies, however it dies, so a
//! killed run never leaves a task locked. The file is removed, still
//! locked, when the task ends; a process that opened it just before
//! removal then holds a lock on a file no longer at that path, which
//! [`acquire`] detects (the path's inode differs) and retries.

use std::fs::{File, OpenOptions, TryLockError};
use std::path::{Path, PathBuf};

/// Attempts at taking a lock whose file is replaced under us: each needs a
/// rival to remove and recreate it in between, so a few suffice.
const ATTEMPTS: usize = 8;

/// A held task lock.
#[derive(Debug)]
pub struct TaskLock {
    file: File,
    path: PathBuf,
}

/// The outcome of [`acquire`].
#[derive(Debug)]
pub enum Acquired {
    /// The lock is ours.
    Held(TaskLock),
    /// Another process holds it.
    Busy,
}

/// Takes the lock at `path` without waiting.
pub fn acquire(path: &Path) -> std::io::Result<Acquired> {
    for _ in 0..ATTEMPTS {
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => return Ok(Acquired::Busy),
            Err(TryLockError::Error(e)) => return Err(e),
        }
        if same_file(&file, path) {
            return Ok(Acquired::Held(TaskLock {
                file,
                path: path.to_path_buf(),
            }));
        }
    }
    Ok(Acquired::Busy)
}

impl TaskLock {
    /// Removes the lock file and releases the lock.
    pub fn release(self) {
        let _ = std::fs::remove_file(&self.path);
        drop(self.file);
    }
}

#[cfg(unix)]
fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_file: &File, path: &Path) -> bool {
    path.exists()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lock at `path`, which the test expects to be free.
    fn held(path: &Path) -> TaskLock {
        match acquire(path).unwrap() {
            Acquired::Held(lock) => lock,
            Acquired::Busy => panic!("{} is busy", path.display()),
        }
    }

    #[test]
    fn a_held_lock_is_busy_to_others_and_free_after_release() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.lock");
        let lock = held(&path);
        assert!(matches!(acquire(&path).unwrap(), Acquired::Busy));
        lock.release();
        assert!(!path.exists());
        held(&path).release();
    }

    #[test]
    fn a_dropped_lock_frees_the_task() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.lock");
        // As when the holder dies: the file stays, the lock goes.
        drop(held(&path));
        assert!(path.exists());
        assert!(matches!(acquire(&path).unwrap(), Acquired::Held(_)));
    }
}
