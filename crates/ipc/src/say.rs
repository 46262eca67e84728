//! Status lines on standard error that stay whole when several processes share it.
//!
//! `gaitmix launch` hands its terminal's standard error to every node, and each writes its own
//! status lines there. The standard library's `eprintln!` writes a line in pieces (one `write(2)`
//! per literal and per argument: standard error is unbuffered), so two nodes writing at once
//! interleave mid-line. [`say!`](crate::say!) formats the whole line on the stack first and
//! writes it with one `write(2)`: a pipe takes a write of up to `PIPE_BUF` (4 096 bytes on
//! Linux) whole, and a terminal does in practice. No allocation: the fault paths of the 1 ms
//! loop use it too.

use core::fmt::{self, Write as _};

/// The longest line written in one `write(2)`, newline included; a longer one goes out in
/// pieces of this size (it may then interleave).
pub const LINE: usize = 2048;

/// A line being formatted, flushed to a file descriptor when it fills.
struct Buf {
    fd: i32,
    buf: [u8; LINE],
    len: usize,
}

impl Buf {
    fn flush(&mut self) {
        let mut done = 0;
        while done < self.len {
            // SAFETY: writes initialised bytes of our own buffer to a file descriptor; a bad
            // descriptor only makes write(2) fail.
            let n = unsafe {
                libc::write(
                    self.fd,
                    self.buf[done..self.len].as_ptr().cast(),
                    self.len - done,
                )
            };
            if n > 0 {
                done += n as usize;
            } else if n < 0
                && std::io::Error::last_os_error().kind() == std::io::ErrorKind::Interrupted
            {
                continue;
            } else {
                // A closed or full standard error: the line is lost, as eprintln!'s would be
                // (without its panic).
                break;
            }
        }
        self.len = 0;
    }
}

impl fmt::Write for Buf {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let mut s = s.as_bytes();
        while !s.is_empty() {
            if self.len == LINE {
                self.flush();
            }
            let n = s.len().min(LINE - self.len);
            self.buf[self.len..self.len + n].copy_from_slice(&s[..n]);
            self.len += n;
            s = &s[n..];
        }
        Ok(())
    }
}

/// Writes `args` and a newline to file descriptor `fd` in one `write(2)` when it fits in
/// [`LINE`] bytes.
pub fn line_to(fd: i32, args: fmt::Arguments<'_>) {
    let mut b = Buf {
        fd,
        buf: [0; LINE],
        len: 0,
    };
    let _ = b.write_fmt(args);
    let _ = b.write_str("\n");
    b.flush();
}

/// Writes `args` and a newline to standard error in one `write(2)` ([`line_to`]).
pub fn line(args: fmt::Arguments<'_>) {
    line_to(libc::STDERR_FILENO, args);
}

/// `eprintln!` that writes its line whole ([`fn@line`]): for status lines of processes that share
/// a standard error.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::say::line(::core::format_args!($($arg)*))
    };
}
