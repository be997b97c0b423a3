//! The process's memory allocator, tuned for a learner that allocates and frees tensors
//! of megabytes on every training step.
//!
//! glibc's allocator serves large blocks with fresh `mmap`s and returns freed memory at
//! the top of its heap to the operating system. For a learner that means every step
//! faults in, page by page, memory it freed a moment before: at the paper's width
//! (latent 512) that was a fifth of a step. GC therefore asks glibc, once, to serve
//! blocks up to 32 MiB from its heap and to keep up to 1 GiB of freed memory for reuse.
//! The memory a run holds then stays near its peak instead of shrinking between steps.
//! Other C libraries are left as they are.

use std::sync::Once;

/// The largest block served from the heap, glibc's own maximum for the setting.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const MMAP_THRESHOLD: i32 = 32 << 20;

/// The freed memory kept at the top of the heap before any is returned.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const TRIM_THRESHOLD: i32 = 1 << 30;

/// Applies the settings above, once per process.
pub fn keep_freed_memory() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        #[cfg(all(target_os = "linux", target_env = "gnu"))]
        // SAFETY: mallopt only changes glibc's allocation thresholds; it is safe to
        // call at any time, from any thread.
        unsafe {
            libc::mallopt(libc::M_MMAP_THRESHOLD, MMAP_THRESHOLD);
            libc::mallopt(libc::M_TRIM_THRESHOLD, TRIM_THRESHOLD);
        }
    });
}
