//! [`StopFlag`]: a shared flag that ends a closed-loop run early. A signal handler (the CLI
//! registers one for SIGINT and SIGTERM), a watchdog or another thread raises it; the loop reads
//! it once per tick (one relaxed atomic load) and ends the run cleanly: the log gets its summary,
//! index and footer, and the report says it was interrupted.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// A shared stop flag; clones share it. Two flags are equal when they are the same flag.
#[derive(Clone, Debug, Default)]
pub struct StopFlag(Arc<AtomicBool>);

impl StopFlag {
    /// A lowered flag.
    pub fn new() -> Self {
        Self::default()
    }

    /// The flag as the atomic a signal handler sets (e.g. `signal_hook::flag::register`).
    pub fn as_atomic(&self) -> &Arc<AtomicBool> {
        &self.0
    }

    /// Raises the flag.
    pub fn raise(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// True once raised.
    pub fn is_raised(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

impl PartialEq for StopFlag {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}
