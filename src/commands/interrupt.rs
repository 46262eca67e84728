//! Runs that SIGINT or SIGTERM end: the closed loop's stop flag raised by the signals, and the
//! error such a run ends with (exit code 128 + the signal).

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::Context;
use gaitmix::sim::closed_loop::StopFlag;
use gaitmix::sim::report::Report;

/// A run stopped by SIGINT or SIGTERM: its log was finished; the process exits with
/// 128 + the signal number, as a shell reports a process the signal ended.
#[derive(Debug, thiserror::Error)]
#[error("interrupted by {name}{at}{log}")]
pub struct Interrupted {
    /// `SIGINT` or `SIGTERM`.
    name: &'static str,
    /// The signal number.
    signal: i32,
    /// Where the run was (the simulated time reached), as text.
    at: String,
    /// What became of the log, as text (empty without a log).
    log: String,
}

impl Interrupted {
    /// A run of processes (`gaitmix launch`) that `signal` stopped; `log` as in the message.
    pub(crate) fn of_processes(signal: i32, log: String) -> Self {
        Interrupted {
            name: signal_name(signal),
            signal,
            at: ": the nodes were stopped in order".to_string(),
            log,
        }
    }

    /// The exit code: 128 + the signal number (130 for SIGINT, 143 for SIGTERM).
    pub fn exit_code(&self) -> u8 {
        u8::try_from(128 + self.signal).unwrap_or(1)
    }
}

/// The stop flag of the closed loop, raised by SIGINT (Ctrl-C) and SIGTERM, and which of them
/// came. A second signal while the run finishes its log ends the process at once (exit 130).
pub(crate) fn stop_on_signals() -> anyhow::Result<(StopFlag, Arc<AtomicUsize>)> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let stop = StopFlag::new();
    let which = Arc::new(AtomicUsize::new(0));
    for sig in [SIGINT, SIGTERM] {
        // Registered first, so that only a signal arriving after the flag is raised exits.
        signal_hook::flag::register_conditional_shutdown(sig, 130, Arc::clone(stop.as_atomic()))
            .context("installing the signal handlers")?;
        signal_hook::flag::register_usize(sig, Arc::clone(&which), sig as usize)
            .context("installing the signal handlers")?;
        signal_hook::flag::register(sig, Arc::clone(stop.as_atomic()))
            .context("installing the signal handlers")?;
    }
    Ok((stop, which))
}

/// `SIGTERM` or `SIGINT`.
fn signal_name(signal: i32) -> &'static str {
    if signal == signal_hook::consts::SIGTERM {
        "SIGTERM"
    } else {
        "SIGINT"
    }
}

/// The error of a run that `which` (a signal number) interrupted.
pub(crate) fn interrupted(which: &AtomicUsize, r: &Report, log: Option<&Path>) -> Interrupted {
    let signal = which.load(Ordering::Relaxed) as i32;
    Interrupted {
        name: signal_name(signal),
        signal,
        at: format!(" at t = {:.3} s simulated", r.sim_s),
        log: log.map_or(String::new(), |l| {
            format!(
                "; the log {} is complete ({} messages)",
                l.display(),
                r.log_messages
            )
        }),
    }
}
