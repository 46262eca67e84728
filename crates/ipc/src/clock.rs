//! Clocks: CLOCK_MONOTONIC (one clock for every process of a machine, so a time stamp written by
//! one process can be compared in another).

/// CLOCK_MONOTONIC, ns.
#[inline]
pub fn mono_ns() -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid clock id and a valid out pointer.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

/// CPU time of the calling process (all threads), ns.
pub fn process_cpu_ns() -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: as above.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

/// A writer id: CLOCK_MONOTONIC ns at the writer's creation, made strictly increasing within a
/// process (two writers created in the same nanosecond still differ).
pub(crate) fn writer_id() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static LAST: AtomicU64 = AtomicU64::new(0);
    let now = mono_ns();
    let prev = LAST.fetch_max(now, Ordering::Relaxed);
    if now > prev {
        now
    } else {
        LAST.fetch_add(1, Ordering::Relaxed) + 1
    }
}
