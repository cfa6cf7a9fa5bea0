//! Allocator tuning for the binary: record-length buffers go straight to
//! the operating system.
//!
//! A record here is 25–31 MB per channel (3.07 M samples for 60 s at
//! 51.2 kHz, 3.84 M for 7.5 s at 512 kHz), just below glibc's 32 MiB
//! ceiling for its dynamic mmap threshold. After the first such buffer is
//! freed, glibc raises the threshold to its size and serves later ones from
//! the worker threads' arenas, keeping up to twice that size free and
//! resident per arena: `replicate all` peaked at 293 MB RSS for a 199 MB
//! heap peak. A fixed threshold (which also turns the dynamic one off)
//! returns every large buffer on free: 188 MB RSS, results unchanged.

/// Allocations from this size on are mapped and unmapped one by one:
/// 1 MiB is far above the many small allocations (FFT blocks, chart rows)
/// and far below the record-length ones.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const MMAP_THRESHOLD_BYTES: i32 = 1 << 20;

/// Applies the tuning; call before any worker thread starts.
pub fn tune() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        /// glibc's `M_MMAP_THRESHOLD` parameter of `mallopt` (malloc.h).
        const M_MMAP_THRESHOLD: i32 = -3;
        extern "C" {
            fn mallopt(param: i32, value: i32) -> i32;
        }
        // SAFETY: mallopt only changes allocator parameters; it is called
        // once, before other threads exist. A failure (0) leaves glibc's
        // defaults, which are correct, only larger.
        unsafe {
            mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES);
        }
    }
}
