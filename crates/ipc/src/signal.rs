//! SIGINT and SIGTERM as a flag: a node checks [`stop_requested`] between waits (every wait has a
//! timeout, and a signal also ends a wait early), then stops in order.

use std::sync::atomic::{AtomicBool, AtomicI32, AtomicU64, Ordering};

static STOP: AtomicBool = AtomicBool::new(false);
/// The first signal that arrived (0: none).
static SIGNAL: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(sig: libc::c_int) {
    let _ = SIGNAL.compare_exchange(0, sig, Ordering::SeqCst, Ordering::SeqCst);
    STOP.store(true, Ordering::SeqCst);
}

/// Installs the handler for SIGINT and SIGTERM (once per process; later calls do nothing new).
pub fn install() {
    // SAFETY: the handler only stores to an atomic, which is async-signal-safe.
    unsafe {
        libc::signal(libc::SIGINT, on_signal as *const () as libc::sighandler_t);
        libc::signal(libc::SIGTERM, on_signal as *const () as libc::sighandler_t);
    }
}

/// True once SIGINT or SIGTERM has arrived (or [`request_stop`] was called).
pub fn stop_requested() -> bool {
    STOP.load(Ordering::Relaxed)
}

/// The first SIGINT or SIGTERM that arrived, if one did (not set by [`request_stop`]).
pub fn signal_received() -> Option<i32> {
    match SIGNAL.load(Ordering::Relaxed) {
        0 => None,
        s => Some(s),
    }
}

/// Sets the flag, as a signal would (for tests and in-process callers).
pub fn request_stop() {
    STOP.store(true, Ordering::SeqCst);
}

/// Set once a SIGBUS in a run's shared-memory file was recovered ([`contain_memory_faults`]
/// with `recover`).
static MEMORY_FAULT: AtomicBool = AtomicBool::new(false);
/// [`contain_memory_faults`] recovers SIGBUS in the run's files.
static RECOVER: AtomicBool = AtomicBool::new(false);

/// True once a SIGBUS in a mapped file of the run was recovered: that file was truncated under
/// this process, its pages read as zeros from then on, and the process's view of the run is
/// lost (its topics read as never written).
pub fn memory_fault() -> bool {
    MEMORY_FAULT.load(Ordering::Relaxed)
}

/// The tag of [`contain_memory_faults`]'s message (a `&'static str`, as pointer and length).
static TAG_PTR: core::sync::atomic::AtomicPtr<u8> =
    core::sync::atomic::AtomicPtr::new(core::ptr::null_mut());
static TAG_LEN: core::sync::atomic::AtomicUsize = core::sync::atomic::AtomicUsize::new(0);

/// The process's tag (its module's name) given to [`contain_memory_faults`], or "gaitmix".
pub fn tag() -> &'static str {
    let (p, n) = (
        TAG_PTR.load(Ordering::Relaxed),
        TAG_LEN.load(Ordering::Relaxed),
    );
    if p.is_null() {
        return "gaitmix";
    }
    // SAFETY: pointer and length of a `&'static str` stored by `contain_memory_faults`.
    unsafe { core::str::from_utf8_unchecked(core::slice::from_raw_parts(p, n)) }
}

/// Ends the process `grace` after SIGINT or SIGTERM if it has not ended by then, with a line
/// saying so: a node stuck inside the transport (iceoryx2 waiting on a corrupted file) would
/// otherwise outlive its run, `gaitmix launch` included (the nodes' SIGTERM when launch dies).
pub fn exit_if_stuck_after_stop(grace: std::time::Duration) {
    std::thread::spawn(move || {
        while !stop_requested() {
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        std::thread::sleep(grace);
        crate::say!(
            "[{}] did not end within {:.0} s of its stop signal (stuck in the transport): exiting",
            tag(),
            grace.as_secs_f64()
        );
        // SAFETY: _exit ends the process at once; nothing of it is used after.
        unsafe { libc::_exit(3) };
    });
}

/// Counts the passes of the process's loops ([`progress`]); [`exit_if_stuck`] watches it.
static PROGRESS: AtomicU64 = AtomicU64::new(0);

/// The exit status of a process that [`exit_if_stuck`] ended.
pub const STUCK_EXIT: i32 = 4;

/// Marks a pass of one of the process's loops (a tick, a wait's round): one relaxed atomic
/// add, no allocation, no lock.
#[inline]
pub fn progress() {
    PROGRESS.fetch_add(1, Ordering::Relaxed);
}

/// Ends the process with [`STUCK_EXIT`] and a line saying so when its loops make no
/// [`progress`] for `limit`: every wait of a node has a timeout and marks progress on each
/// round, so only a call that never returns stops it (a transport spinning on a corrupted
/// file of the run). `gaitmix launch` then ends the run naming the node, as for a crash. The
/// watchdog counts its own rounds of 100 ms, not wall time, so a process stopped by SIGSTOP
/// and resumed (its watchdog stopped with it) is not taken for stuck.
pub fn exit_if_stuck(limit: std::time::Duration) {
    const ROUND: std::time::Duration = std::time::Duration::from_millis(100);
    let rounds = (limit.as_secs_f64() / ROUND.as_secs_f64()).ceil().max(1.0) as u64;
    std::thread::spawn(move || {
        let (mut last, mut still) = (PROGRESS.load(Ordering::Relaxed), 0u64);
        loop {
            std::thread::sleep(ROUND);
            let now = PROGRESS.load(Ordering::Relaxed);
            if now != last {
                (last, still) = (now, 0);
                continue;
            }
            still += 1;
            if still >= rounds {
                crate::say!(
                    "[{}] made no progress for {:.0} s (stuck inside a call that does not return: the transport on a corrupted run file?): exiting",
                    tag(),
                    limit.as_secs_f64()
                );
                // SAFETY: _exit ends the process at once; nothing of it is used after.
                unsafe { libc::_exit(STUCK_EXIT) };
            }
        }
    });
}

/// A line of at most `N` bytes built without allocation (in a signal handler).
struct Line<const N: usize> {
    buf: [u8; N],
    len: usize,
}

impl<const N: usize> Line<N> {
    const fn new() -> Self {
        Line {
            buf: [0; N],
            len: 0,
        }
    }
    fn push(&mut self, s: &[u8]) {
        for &b in s {
            if self.len < N {
                self.buf[self.len] = b;
                self.len += 1;
            }
        }
    }
    fn hex(&mut self, v: usize) {
        let digits = b"0123456789abcdef";
        let mut started = false;
        for shift in (0..usize::BITS / 4).rev() {
            let d = (v >> (shift * 4)) & 0xf;
            if d != 0 || started || shift == 0 {
                started = true;
                self.push(&[digits[d]]);
            }
        }
    }
    fn bytes(&self) -> &[u8] {
        &self.buf[..self.len]
    }
}

/// Parses a `/proc/self/maps` line's address range (`start-end ...`) and its path (the sixth
/// field, if any).
fn maps_line(line: &[u8]) -> Option<(usize, usize, &[u8])> {
    let mut fields = line.split(|&b| b == b' ').filter(|f| !f.is_empty());
    let range = fields.next()?;
    let dash = range.iter().position(|&b| b == b'-')?;
    let parse = |s: &[u8]| -> Option<usize> {
        let mut v: usize = 0;
        for &b in s {
            let d = (b as char).to_digit(16)? as usize;
            v = v.checked_mul(16)?.checked_add(d)?;
        }
        Some(v)
    };
    let (start, end) = (parse(&range[..dash])?, parse(&range[dash + 1..])?);
    let path = fields.nth(4).unwrap_or(&[]);
    Some((start, end, path))
}

/// The file mapped at `addr` in this process, read from `/proc/self/maps` with raw system calls
/// (async-signal-safe: open, read, close), into `out`.
fn mapped_file(addr: usize, out: &mut Line<256>) -> bool {
    // SAFETY: open/read/close on a NUL-terminated path and a stack buffer.
    let fd = unsafe {
        libc::open(
            c"/proc/self/maps".as_ptr(),
            libc::O_RDONLY | libc::O_CLOEXEC,
        )
    };
    if fd < 0 {
        return false;
    }
    let mut line = Line::<512>::new();
    let mut chunk = [0u8; 256];
    let mut found = false;
    'read: loop {
        // SAFETY: reads at most chunk.len() bytes into chunk.
        let n = unsafe { libc::read(fd, chunk.as_mut_ptr().cast(), chunk.len()) };
        if n <= 0 {
            break;
        }
        for &b in &chunk[..n as usize] {
            if b != b'\n' {
                line.push(&[b]);
                continue;
            }
            if let Some((start, end, path)) = maps_line(line.bytes())
                && (start..end).contains(&addr)
            {
                out.push(path);
                found = !path.is_empty();
                break 'read;
            }
            line.len = 0;
        }
    }
    // SAFETY: closes the descriptor opened above.
    unsafe { libc::close(fd) };
    found
}

extern "C" fn on_memory_fault(sig: libc::c_int, info: *mut libc::siginfo_t, _: *mut libc::c_void) {
    // SAFETY: the kernel passes a valid siginfo for SA_SIGINFO handlers of SIGBUS and SIGSEGV.
    let addr = unsafe { (*info).si_addr() } as usize;
    let mut msg = Line::<768>::new();
    // tag() reads two atomics: async-signal-safe.
    msg.push(b"[");
    msg.push(tag().as_bytes());
    msg.push(b"] ");
    msg.push(if sig == libc::SIGBUS {
        b"SIGBUS"
    } else {
        b"SIGSEGV"
    });
    msg.push(b" at 0x");
    msg.hex(addr);
    let mut path = Line::<256>::new();
    let mapped = mapped_file(addr, &mut path);
    let run_file = mapped && path.bytes().starts_with(b"/dev/shm/gx_");
    if sig == libc::SIGBUS && run_file && RECOVER.load(Ordering::Relaxed) {
        // A page past the end of a truncated file of the run: a private page of zeros in its
        // place, and the access goes on. What the process reads there is an unwritten topic.
        let page = addr & !4095;
        // SAFETY: replaces one page of a shared mapping of a run file (where the fault was) with
        // an anonymous one; mmap is a plain system call on Linux.
        let p = unsafe {
            libc::mmap(
                page as *mut libc::c_void,
                4096,
                libc::PROT_READ | libc::PROT_WRITE,
                libc::MAP_PRIVATE | libc::MAP_ANONYMOUS | libc::MAP_FIXED,
                -1,
                0,
            )
        };
        if p != libc::MAP_FAILED {
            if !MEMORY_FAULT.swap(true, Ordering::SeqCst) {
                msg.push(b" in ");
                msg.push(path.bytes());
                msg.push(b": the file was truncated under this process; its pages read as zeros from here and the run ends\n");
                // SAFETY: write(2) of a stack buffer to stderr, async-signal-safe.
                unsafe { libc::write(2, msg.buf.as_ptr().cast(), msg.len) };
            }
            return;
        }
    }
    // This fault ends the process: the default action, by the same signal, once the faulting
    // access runs again.
    // SAFETY: sigaction with SIG_DFL, async-signal-safe.
    unsafe {
        let mut sa: libc::sigaction = core::mem::zeroed();
        sa.sa_sigaction = libc::SIG_DFL;
        libc::sigaction(sig, &sa, core::ptr::null_mut());
    }
    if mapped {
        msg.push(b" in ");
        msg.push(path.bytes());
        msg.push(b": the run's shared memory was truncated or overwritten under this process");
    } else {
        msg.push(b", in no mapped file: a corrupted shared-memory structure (an offset or a size) led this process astray");
    }
    msg.push(b"; it ends here\n");
    // SAFETY: write(2) of a stack buffer to stderr, async-signal-safe.
    unsafe { libc::write(2, msg.buf.as_ptr().cast(), msg.len) };
}

/// Makes a SIGBUS or SIGSEGV (a mapped shared-memory file truncated or overwritten by another
/// process, an iceoryx2 structure with garbage offsets) end the process with a line on stderr
/// that names the signal, the address and the mapped file, before the default action kills it
/// by that signal: the parent (`gaitmix launch`) then ends the run naming the node.
///
/// With `recover`, a SIGBUS in one of the run's files (`/dev/shm/gx_*`, truncated under the
/// process) is survived instead: the page reads as zeros from then on and [`memory_fault`] is
/// set, for a process that must end its run in order (the robot: its report, standing). Every
/// other fault ends the process as above.
pub fn contain_memory_faults(tag: &'static str, recover: bool) {
    TAG_PTR.store(tag.as_ptr().cast_mut(), Ordering::Relaxed);
    TAG_LEN.store(tag.len(), Ordering::Relaxed);
    RECOVER.store(recover, Ordering::Relaxed);
    // SAFETY: a zeroed sigaction with an SA_SIGINFO handler, an empty mask and the alternate
    // stack Rust's runtime sets up for its threads (SA_ONSTACK).
    unsafe {
        let mut sa: libc::sigaction = core::mem::zeroed();
        sa.sa_sigaction = on_memory_fault as *const () as libc::sighandler_t;
        sa.sa_flags = libc::SA_SIGINFO | libc::SA_ONSTACK;
        libc::sigemptyset(&mut sa.sa_mask);
        libc::sigaction(libc::SIGBUS, &sa, core::ptr::null_mut());
        libc::sigaction(libc::SIGSEGV, &sa, core::ptr::null_mut());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_maps_line_gives_its_range_and_path() {
        let l = b"7f12a0000000-7f12a0001000 rw-s 00000000 00:1a 4242                       /dev/shm/gx_H6_bell_robot";
        assert_eq!(
            maps_line(l),
            Some((
                0x7f12a0000000,
                0x7f12a0001000,
                &b"/dev/shm/gx_H6_bell_robot"[..]
            ))
        );
        let anon = b"7ffd1000-7ffd2000 rw-p 00000000 00:00 0 ";
        assert_eq!(maps_line(anon), Some((0x7ffd1000, 0x7ffd2000, &b""[..])));
        assert_eq!(maps_line(b"zz-1 r"), None);
    }

    #[test]
    fn this_process_maps_a_file_it_mapped() {
        let f = std::fs::File::open("/proc/self/exe").unwrap();
        // SAFETY: a private read-only mapping of one page of this executable, unmapped below.
        let p = unsafe {
            libc::mmap(
                core::ptr::null_mut(),
                4096,
                libc::PROT_READ,
                libc::MAP_PRIVATE,
                std::os::fd::AsRawFd::as_raw_fd(&f),
                0,
            )
        };
        assert_ne!(p, libc::MAP_FAILED);
        let mut out = Line::<256>::new();
        assert!(mapped_file(p as usize + 10, &mut out));
        let exe = std::fs::read_link("/proc/self/exe").unwrap();
        assert_eq!(out.bytes(), exe.as_os_str().as_encoded_bytes());
        // SAFETY: the mapping made above.
        unsafe { libc::munmap(p, 4096) };
        let mut line = Line::<8>::new();
        line.hex(0x1f);
        assert_eq!(line.bytes(), b"1f");
    }
}
