//! Clocks: CLOCK_MONOTONIC (one clock for every process of a machine, so a time stamp written by
//! one process can be compared in another).

/// Clock `id`, ns.
#[inline]
fn clock_ns(id: libc::clockid_t) -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a clock id of libc's constants and a valid out pointer.
    unsafe { libc::clock_gettime(id, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

/// CLOCK_MONOTONIC, ns.
#[inline]
pub fn mono_ns() -> u64 {
    clock_ns(libc::CLOCK_MONOTONIC)
}

/// CPU time of the calling process (all threads), ns.
pub fn process_cpu_ns() -> u64 {
    clock_ns(libc::CLOCK_PROCESS_CPUTIME_ID)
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

/// Puts the calling process under SCHED_FIFO at `priority` (1..=99) and locks its memory
/// (`mlockall`), as a real-time module of a robot runs. Needs the privilege (root or
/// CAP_SYS_NICE); returns what failed.
pub fn realtime(priority: i32) -> Result<(), crate::IpcError> {
    // SAFETY: plain system calls on the calling process.
    unsafe {
        let param = libc::sched_param {
            sched_priority: priority,
        };
        if libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) != 0 {
            return Err(crate::IpcError::io("sched_setscheduler(SCHED_FIFO)"));
        }
        if libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) != 0 {
            return Err(crate::IpcError::io("mlockall"));
        }
    }
    Ok(())
}
