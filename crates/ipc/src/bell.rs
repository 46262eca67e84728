//! [`Bell`]: a wake-up through a futex word in shared memory, for the 1 ms round trip
//! (robot → balancer → robot).
//!
//! Why beside the topics' iceoryx2 events: an iceoryx2 0.10 event on Linux is a Unix datagram
//! that the listener sleeps on in epoll and drains after; a round trip pays two of those
//! wake-ups. `benches/ipc_latency.rs` measures both floors on this machine (two processes waking
//! each other on a 1 ms timer, no work): datagram + epoll p50 35.9 / p99 95.1 µs, a futex word
//! 18.0 / 44.2 µs. iceoryx2's own semaphore event would do too, but its timed wait is an adaptive
//! wait (10 000 `sched_yield`s first, i.e. spinning) and a node with a deadline needs a timed
//! wait; `FUTEX_WAIT` with a timeout blocks in the kernel until woken or timed out.
//!
//! A bell is one page in `/dev/shm` named after the namespace (`gx_<ns>_bell_<name>`, so
//! [`crate::Namespace::purge_files`] removes it with the iceoryx2 files): a ring counter and a
//! count of sleepers. Any process may ring it; the process it belongs to waits on it. Ringing
//! costs one atomic add, and a `FUTEX_WAKE` only while someone sleeps. A bell carries no data:
//! the waiter reads its topics after waking, and a ring that comes between that read and the
//! next wait is not lost ([`Bell::arm`] before reading, [`Bell::wait`] with the armed value).
//! No allocation after [`Bell::open`].

use core::sync::atomic::{AtomicU32, Ordering};
use core::time::Duration;

use crate::error::IpcError;
use crate::ns::Namespace;

/// The bell's words, at the start of its page.
#[repr(C)]
struct Words {
    rings: AtomicU32,
    sleepers: AtomicU32,
}

const PAGE: usize = 4096;

/// A futex bell in shared memory (see the module docs).
#[derive(Debug)]
pub struct Bell {
    words: *const Words,
}

// SAFETY: the words are atomics in a shared mapping that lives as long as the bell.
unsafe impl Send for Bell {}

impl Bell {
    /// Opens the bell `name` of namespace `ns`, creating it if it is not there (a bell left by a
    /// killed run is taken as it is: its counter only has to change).
    pub fn open(ns: &Namespace, name: &str) -> Result<Self, IpcError> {
        use std::os::fd::AsRawFd;
        let ok = !name.is_empty() && name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'-');
        if !ok {
            return Err(IpcError::op(
                crate::Op::Name,
                format!("bell {name:?}: letters, digits and '-' only"),
            ));
        }
        let path = format!("/dev/shm/{}bell_{name}", ns.file_prefix());
        let file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| IpcError::op_from(crate::Op::OpenService, path.to_string(), e))?;
        // Every opener sets the same length (idempotent; a new file reads as zeros).
        file.set_len(PAGE as u64)
            .map_err(|e| IpcError::op_from(crate::Op::OpenService, path.to_string(), e))?;
        // SAFETY: a shared read-write mapping of a file of PAGE bytes; unmapped on drop. The
        // mapping outlives the file descriptor (closed at the end of this function).
        let p = unsafe {
            libc::mmap(
                core::ptr::null_mut(),
                PAGE,
                libc::PROT_READ | libc::PROT_WRITE,
                libc::MAP_SHARED,
                file.as_raw_fd(),
                0,
            )
        };
        if p == libc::MAP_FAILED {
            return Err(IpcError::io("mmap (bell)"));
        }
        Ok(Bell {
            words: p as *const Words,
        })
    }

    fn words(&self) -> &Words {
        // SAFETY: the mapping is PAGE bytes, page-aligned, and lives as long as `self`.
        unsafe { &*self.words }
    }

    /// Wakes the bell's waiter (now, or at its next wait if it is not asleep).
    pub fn ring(&self) {
        let w = self.words();
        w.rings.fetch_add(1, Ordering::SeqCst);
        if w.sleepers.load(Ordering::SeqCst) > 0 {
            // SAFETY: FUTEX_WAKE on an aligned u32 in a shared mapping.
            unsafe {
                libc::syscall(
                    libc::SYS_futex,
                    w.rings.as_ptr(),
                    libc::FUTEX_WAKE,
                    i32::MAX,
                    core::ptr::null::<libc::timespec>(),
                );
            }
        }
    }

    /// The ring count now: take it before reading the topics, then [`wait`](Self::wait) with it.
    pub fn arm(&self) -> u32 {
        self.words().rings.load(Ordering::SeqCst)
    }

    /// Sleeps until the bell has rung since `armed` ([`arm`](Self::arm)) or `timeout` has
    /// passed; true when it rang. Returns at once when it already has.
    pub fn wait(&self, armed: u32, timeout: Duration) -> bool {
        let w = self.words();
        // Stored, not counted: a bell has one waiter (its node), and a count changed under it
        // (another process zeroing the page while it slept) would stay off by one for good,
        // every ring then missing it until its timeout.
        w.sleepers.store(1, Ordering::SeqCst);
        if w.rings.load(Ordering::SeqCst) == armed {
            let ts = libc::timespec {
                tv_sec: timeout.as_secs() as _,
                tv_nsec: timeout.subsec_nanos() as _,
            };
            // SAFETY: FUTEX_WAIT (not private: the word is shared between processes) on an
            // aligned u32; it sleeps only while the word still holds `armed`, and at most
            // `timeout` (relative, CLOCK_MONOTONIC). A signal or a spurious wake-up returns early.
            unsafe {
                libc::syscall(
                    libc::SYS_futex,
                    w.rings.as_ptr(),
                    libc::FUTEX_WAIT,
                    armed,
                    &ts as *const libc::timespec,
                );
            }
        }
        w.sleepers.store(0, Ordering::SeqCst);
        w.rings.load(Ordering::SeqCst) != armed
    }
}

impl Drop for Bell {
    fn drop(&mut self) {
        // SAFETY: the mapping made in `open`, unmapped once.
        unsafe {
            libc::munmap(self.words as *mut libc::c_void, PAGE);
        }
    }
}
