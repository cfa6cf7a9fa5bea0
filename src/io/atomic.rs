//! All-or-nothing output files: write a temporary file next to the target,
//! then fsync and rename it into place.
//!
//! A 512 kHz simulation writes ~16 MB of WAV per simulated second, and an
//! fsync at the end of 123 MB (the 7.5 s Eq. 25 case) blocked for 0.29 s on
//! this project's VM, 15 % of the run's wall time, because the kernel had
//! held nearly all of it as dirty pages. So on Linux the file asks the
//! kernel to start writing back every [`WRITEBACK_CHUNK_BYTES`] as they are
//! written (`sync_file_range(SYNC_FILE_RANGE_WRITE)`, which only queues the
//! I/O and returns): the disk works while the simulation computes, and the
//! final fsync waits for the last chunk only. The durability is the same
//! (the fsync still covers everything); elsewhere the hint is skipped.

use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::WriteError;

/// Distinguishes temporary files created by one process.
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// An output file that appears at its path only when [`commit`](Self::commit)
/// succeeds.
///
/// Data goes to `.<name>.tmp-<pid>-<n>` in the target's directory (same file
/// system, so the final rename is atomic). `commit` flushes, fsyncs and
/// renames onto the target; dropping without `commit` deletes the temporary
/// file, so a crash or an error never leaves a half-written output under the
/// target name.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    temp: PathBuf,
    /// `None` once committed (or after the handle was taken for commit).
    out: Option<BufWriter<File>>,
    /// Bytes handed to the writer since the last write-back hint.
    unhinted_bytes: usize,
}

/// How many written bytes make one early write-back request: large enough
/// that the system call (~1 µs) is noise next to computing the data (8 MiB
/// is half a simulated second at 512 kHz, 8 channels), small enough that the
/// final fsync has little left to wait for.
pub const WRITEBACK_CHUNK_BYTES: usize = 8 << 20;

impl AtomicFile {
    /// Create the temporary file for `target`.
    pub fn create(target: &Path) -> Result<Self, WriteError> {
        let name = target
            .file_name()
            .ok_or_else(|| WriteError::InvalidPath {
                path: target.to_path_buf(),
                reason: "it has no file name",
            })?
            .to_string_lossy()
            .into_owned();
        // The rename at the end would fail on a directory; say so before
        // the caller spends a run filling the temporary file.
        if target.is_dir() {
            return Err(WriteError::InvalidPath {
                path: target.to_path_buf(),
                reason: "it is a directory",
            });
        }
        let dir = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
        let temp = dir.join(format!(".{name}.tmp-{}-{n}", std::process::id()));
        let file = OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temp)
            .map_err(|source| WriteError::Create {
                path: target.to_path_buf(),
                source,
            })?;
        Ok(Self {
            target: target.to_path_buf(),
            temp,
            out: Some(BufWriter::new(file)),
            unhinted_bytes: 0,
        })
    }

    /// The final path of the output.
    pub fn path(&self) -> &Path {
        &self.target
    }

    /// Flush, fsync and rename the temporary file onto the target.
    pub fn commit(mut self) -> Result<(), WriteError> {
        let io_err = |source| WriteError::Io {
            path: self.target.clone(),
            source,
        };
        let out = self.out.take().ok_or_else(|| io_err(closed()))?;
        let file = out.into_inner().map_err(|e| io_err(e.into_error()))?;
        file.sync_all().map_err(io_err)?;
        drop(file);
        if let Err(source) = std::fs::rename(&self.temp, &self.target) {
            let _ = std::fs::remove_file(&self.temp);
            return Err(WriteError::Commit {
                path: self.target.clone(),
                source,
            });
        }
        // Make the rename itself durable; some file systems do not support
        // syncing a directory, and the data is already safe, so a failure
        // here is not an error.
        if let Some(dir) = self.target.parent() {
            let dir = if dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                dir
            };
            if let Ok(d) = File::open(dir) {
                let _ = d.sync_all();
            }
        }
        Ok(())
    }

    /// Wrap an I/O error with the target path.
    pub(crate) fn io_error(&self, source: io::Error) -> WriteError {
        WriteError::Io {
            path: self.target.clone(),
            source,
        }
    }

    fn writer(&mut self) -> io::Result<&mut BufWriter<File>> {
        self.out.as_mut().ok_or_else(closed)
    }

    /// Counts `n` written bytes and, every [`WRITEBACK_CHUNK_BYTES`], asks
    /// the kernel to start writing back what it already holds.
    fn note_written(&mut self, n: usize) {
        self.unhinted_bytes += n;
        if self.unhinted_bytes < WRITEBACK_CHUNK_BYTES {
            return;
        }
        self.unhinted_bytes = 0;
        if let Some(out) = &self.out {
            start_writeback(out.get_ref());
        }
    }
}

/// Queues write-back of all of `file`'s dirty pages and returns without
/// waiting. A hint only: a failure here (a file system without support) is
/// ignored, since [`AtomicFile::commit`]'s fsync reports any real I/O error.
#[cfg(target_os = "linux")]
fn start_writeback(file: &File) {
    use std::os::fd::AsRawFd;
    // Offset 0 and length 0 mean the whole file. The WRITE flag alone
    // starts I/O on pages not already under write-back and does not wait.
    // SAFETY: the descriptor is open for as long as `file` is borrowed, and
    // the call touches no memory of ours.
    unsafe {
        libc::sync_file_range(file.as_raw_fd(), 0, 0, libc::SYNC_FILE_RANGE_WRITE);
    }
}

#[cfg(not(target_os = "linux"))]
fn start_writeback(_file: &File) {}

fn closed() -> io::Error {
    io::Error::other("output file already closed")
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.writer()?.write(buf)?;
        self.note_written(n);
        Ok(n)
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.writer()?.write_all(buf)?;
        self.note_written(buf.len());
        Ok(())
    }

    fn flush(&mut self) -> io::Result<()> {
        self.writer()?.flush()
    }
}

impl Seek for AtomicFile {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        self.writer()?.seek(pos)
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if let Some(out) = self.out.take() {
            // Discard the buffer rather than flushing it into a file that is
            // about to be deleted.
            let (file, _unflushed) = out.into_parts();
            drop(file);
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}
