//! [`Poller`]: waits on several readers' wake-up fds (and a [`crate::TimerFd`]) at once, without
//! allocating and with a nanosecond timeout.
//!
//! iceoryx2 0.10's `WaitSet` allocates two `Vec`s on every wake-up by a file descriptor and
//! rounds its timeout up to whole milliseconds (both measured on a prototype of the process split); an
//! epoll set with a fixed event array does neither. Level-triggered like the WaitSet: after a
//! wake-up the caller consumes what woke it (`drain_events`, `TimerFd::consume`), or the next
//! wait returns at once. The registered fds must stay open while the poller lives.

use core::time::Duration;

use crate::error::IpcError;

/// Most fds reported by one wait.
pub const MAX_EVENTS: usize = 16;

/// An epoll set.
pub struct Poller {
    epfd: i32,
    events: [libc::epoll_event; MAX_EVENTS],
}

impl Poller {
    /// An empty set.
    pub fn new() -> Result<Self, IpcError> {
        // SAFETY: plain system call; the fd is closed on drop.
        let epfd = unsafe { libc::epoll_create1(libc::EPOLL_CLOEXEC) };
        if epfd < 0 {
            return Err(IpcError::io("epoll_create1"));
        }
        Ok(Poller {
            epfd,
            events: [libc::epoll_event { events: 0, u64: 0 }; MAX_EVENTS],
        })
    }

    /// Adds `fd`; `token` is what [`Poller::wait`] reports for it.
    pub fn add(&self, fd: i32, token: u64) -> Result<(), IpcError> {
        let mut ev = libc::epoll_event {
            events: libc::EPOLLIN as u32,
            u64: token,
        };
        // SAFETY: both fds are valid for the duration of the call.
        if unsafe { libc::epoll_ctl(self.epfd, libc::EPOLL_CTL_ADD, fd, &mut ev) } < 0 {
            return Err(IpcError::io("epoll_ctl"));
        }
        Ok(())
    }

    /// Blocks until a registered fd is readable or `timeout` has passed (`None`: no limit).
    /// Returns the number of ready fds (0 on timeout or a signal); their tokens are
    /// [`Poller::token`]`(0 .. n)`.
    pub fn wait(&mut self, timeout: Option<Duration>) -> Result<usize, IpcError> {
        let ts;
        let ts_ptr = match timeout {
            Some(t) => {
                ts = libc::timespec {
                    tv_sec: t.as_secs() as _,
                    tv_nsec: t.subsec_nanos() as _,
                };
                &ts as *const libc::timespec
            }
            None => core::ptr::null(),
        };
        // SAFETY: the event array is ours and MAX_EVENTS long; a null sigmask keeps the mask.
        let n = unsafe {
            libc::epoll_pwait2(
                self.epfd,
                self.events.as_mut_ptr(),
                MAX_EVENTS as i32,
                ts_ptr,
                core::ptr::null(),
            )
        };
        if n < 0 {
            let e = std::io::Error::last_os_error();
            if e.kind() == std::io::ErrorKind::Interrupted {
                return Ok(0);
            }
            return Err(IpcError::Io {
                what: "epoll_pwait2",
                error: e,
            });
        }
        Ok(n as usize)
    }

    /// The token of the `i`-th ready fd of the last wait.
    pub fn token(&self, i: usize) -> u64 {
        self.events.get(i).map_or(u64::MAX, |e| e.u64)
    }
}

impl Drop for Poller {
    fn drop(&mut self) {
        // SAFETY: our own fd, closed once.
        unsafe { libc::close(self.epfd) };
    }
}
