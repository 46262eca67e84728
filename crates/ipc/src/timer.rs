//! [`TimerFd`]: a periodic Linux timerfd, the robot node's 1 ms clock in real-time mode.
//!
//! Why not `WaitSet::attach_interval`: iceoryx2 0.10 rounds its epoll timeout up to whole
//! milliseconds, so a 1 ms interval ticks at ~1.1 ms and ~10 % of the ticks are lost (measured on
//! a prototype of the process split). A timerfd has nanosecond resolution and counts its expirations, so a
//! late wake-up is at least counted.

use core::time::Duration;

use crate::error::IpcError;

/// A periodic CLOCK_MONOTONIC timer as a file descriptor.
#[derive(Debug)]
pub struct TimerFd {
    fd: i32,
}

impl TimerFd {
    /// A timer whose first expiry is one `period` from now.
    pub fn new(period: Duration) -> Result<Self, IpcError> {
        // SAFETY: plain system calls; the fd is closed on drop.
        unsafe {
            let fd = libc::timerfd_create(
                libc::CLOCK_MONOTONIC,
                libc::TFD_NONBLOCK | libc::TFD_CLOEXEC,
            );
            if fd < 0 {
                return Err(IpcError::io("timerfd_create"));
            }
            let timer = TimerFd { fd };
            let ts = libc::timespec {
                tv_sec: period.as_secs() as _,
                tv_nsec: period.subsec_nanos() as _,
            };
            let spec = libc::itimerspec {
                it_interval: ts,
                it_value: ts,
            };
            if libc::timerfd_settime(fd, 0, &spec, core::ptr::null_mut()) < 0 {
                return Err(IpcError::io("timerfd_settime"));
            }
            Ok(timer)
        }
    }

    /// Reads and resets the expiration counter: periods elapsed since the last call (0 if none).
    /// Call it after every wake-up, or the fd stays readable.
    pub fn consume(&self) -> u64 {
        let mut n: u64 = 0;
        // SAFETY: reading 8 bytes into a u64 from our own non-blocking timerfd.
        let r = unsafe { libc::read(self.fd, (&mut n as *mut u64).cast(), size_of::<u64>()) };
        if r == size_of::<u64>() as isize { n } else { 0 }
    }

    /// The file descriptor (for [`crate::Poller::add`]).
    pub fn fd(&self) -> i32 {
        self.fd
    }
}

impl Drop for TimerFd {
    fn drop(&mut self) {
        // SAFETY: our own fd, closed once.
        unsafe { libc::close(self.fd) };
    }
}
