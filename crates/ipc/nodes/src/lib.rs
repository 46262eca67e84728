//! # gaitmix-nodes
//!
//! The modules of Figure 8 as processes: each node is one value around the module's own type and
//! step function, talking over [`gaitmix_ipc`] topics. `gaitmix node <module>` runs one,
//! `gaitmix launch` all of them.
//!
//! | node | module's value | waits for | answers with |
//! |---|---|---|---|
//! | [`main_planner`] | `Script` ([`gaitmix_mixer::main_planner`]) | a command query | an input vector or a footprint |
//! | [`generator`] | `Generator` + `plan_step` | a step request | a mixed step (after querying the main planner) |
//! | [`sequence`] | `SequenceManager` | the robot's tick (its clock) | the next tick's body reference; step requests |
//! | [`balancer`] | `Controller` | sensors and the tick's reference | joint targets |
//! | [`robot`] | `Plant` ([`gaitmix_sim::plant`]): servo, rapier, sensors | joint targets (lockstep) or its 1 ms timerfd (real time) | sensors, step events, log frames |
//! | [`logger`] | `McapLog` | step events, frames | the MCAP file |
//!
//! **Lockstep** (the default): the robot waits for the targets of tick `k` before it steps, the
//! sequence manager for the answer to its request before its next tick, the generator for the
//! main planner's command: every hop that is a function call in one process is a request and an
//! answer within the tick, so the run computes what `gaitmix sim` computes, in the same order.
//! **Real time**: the robot steps on a timerfd; a target that is not there by the deadline is
//! counted and the robot's own controller drives the legs for that tick; nothing else waits for
//! a peer.
//!
//! **Faults.** A node that waits for a peer checks the peer's liveness every
//! [`NodeOptions::liveness`] (cleaning up dead nodes, [`gaitmix_ipc::Ipc::cleanup`]) and stops
//! waiting for a dead one: with no main planner the generator answers "no command", with no
//! generator the sequence manager plays the stopping step it holds, with no balancer the robot's
//! own controller drives the legs, with no logger the robot runs on. A restarted node finds the topics
//! and is waited for again.

#![warn(missing_docs)]

use std::time::{Duration, Instant};

use gaitmix_ipc::{Ipc, IpcError, Namespace, Poller, WireError};

pub mod balancer;
pub mod generator;
pub mod logger;
pub mod main_planner;
pub mod robot;
pub mod sequence;

/// How the robot's clock runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Timing {
    /// The robot waits for each tick's targets: deterministic.
    Lockstep,
    /// The robot ticks on a 1 ms timerfd; late targets are counted and the last ones held.
    RealTime,
}

/// What every node is given.
#[derive(Clone, Debug)]
pub struct NodeOptions {
    /// The run's namespace.
    pub ns: Namespace,
    /// Lockstep or real time.
    pub timing: Timing,
    /// How long a wait for a peer goes before the peer's liveness is checked.
    pub liveness: Duration,
    /// How long a lockstep wait for a live peer's answer goes before the peer is taken for
    /// hung (alive but not answering, or answering with messages that are refused).
    pub peer_timeout: Duration,
    /// Print a status line to stderr every this often (`None`: never).
    pub status_every: Option<Duration>,
}

impl NodeOptions {
    /// Lockstep in `ns`, a 20 ms liveness check, status lines every 2 s.
    pub fn new(ns: Namespace) -> Self {
        NodeOptions {
            ns,
            timing: Timing::Lockstep,
            liveness: Duration::from_millis(20),
            peer_timeout: GIVE_UP,
            status_every: Some(Duration::from_secs(2)),
        }
    }
}

/// Why a node stopped with an error.
#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    /// The transport.
    #[error(transparent)]
    Ipc(#[from] IpcError),
    /// The pattern library does not fit the robot or the mixer.
    #[error(transparent)]
    Library(#[from] gaitmix_mixer::walker::WalkerError),
    /// The robot has more joints or links than the messages carry.
    #[error("{joints} joints and {links} links; the messages carry {max_joints} and {max_links}")]
    TooLarge {
        /// The robot's joints.
        joints: usize,
        /// The robot's links.
        links: usize,
        /// The messages' joints.
        max_joints: usize,
        /// The messages' links.
        max_links: usize,
    },
    /// The robot's first posture has no IK solution.
    #[error("initial posture: {0}")]
    Posture(#[source] gaitmix_core::posture::LegsError),
    /// The simulation or the closed loop could not be set up.
    #[error(transparent)]
    Loop(#[from] gaitmix_sim::closed_loop::LoopError),
    /// The log could not be written.
    #[error(transparent)]
    Log(#[from] gaitmix_sim::log::LogError),
    /// A peer the node cannot run without is gone (the sequence manager, for the robot).
    #[error("{0} is gone")]
    PeerLost(&'static str),
    /// The first message of a peer was refused.
    #[error("{what}: {error}")]
    Refused {
        /// Which message.
        what: &'static str,
        /// Why.
        #[source]
        error: WireError,
    },
    /// A file could not be written.
    #[error("{0}: {1}")]
    Io(String, #[source] std::io::Error),
    /// A logger given neither a file nor a live view.
    #[error("the logger has nothing to write to: give it a log file, a live view or both")]
    NoOutput,
}

/// What a node counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    /// Messages handled.
    pub handled: u64,
    /// Messages refused (garbled, out of range, wrong sequence or stale).
    pub refused: u64,
    /// Waits for a peer that ended because the peer was gone.
    pub peer_lost: u64,
}

/// The outcome of waiting for a peer's message.
pub(crate) enum Wait<T> {
    Got(T),
    /// The peer has no live writer (dead, or never started).
    Gone,
    /// SIGINT or SIGTERM.
    Stopped,
}

/// A poller over a node's readers' wake-up fds.
pub(crate) struct Waiter {
    poller: Poller,
    /// A wait timed out with the awaited message already there: its wake-ups are lost (the
    /// event service's files changed under the run), so [`wait_for`] looks every millisecond
    /// instead of every liveness period (a lockstep tick took 20 ms that way).
    unwoken: bool,
}

impl Waiter {
    pub(crate) fn new(fds: &[i32]) -> Result<Self, IpcError> {
        let poller = Poller::new()?;
        for (i, fd) in fds.iter().enumerate() {
            poller.add(*fd, i as u64)?;
        }
        Ok(Waiter {
            poller,
            unwoken: false,
        })
    }

    /// Blocks until a registered fd is readable or `timeout` (at most a millisecond once its
    /// wake-ups were seen lost: [`Waiter::note`]); true when woken.
    pub(crate) fn wait(&mut self, timeout: Duration) -> Result<bool, IpcError> {
        gaitmix_ipc::signal::progress();
        let timeout = if self.unwoken {
            timeout.min(Duration::from_millis(1))
        } else {
            timeout
        };
        Ok(self.poller.wait(Some(timeout))? > 0)
    }

    /// After a wait: a message there although the wait was not `woken` means the wake-ups are
    /// lost; from then on the waits look every millisecond.
    pub(crate) fn note(&mut self, woken: bool, got: bool) {
        self.unwoken |= got && !woken;
    }
}

/// True when a topic's writer lives: `writers()` counts it, after a cleanup of dead nodes when
/// `clean` (a fault path: it lists the node directory).
pub(crate) fn alive(ipc: &Ipc, writers: &dyn Fn() -> usize, clean: bool) -> bool {
    if writers() == 0 {
        return false;
    }
    if clean {
        ipc.cleanup();
    }
    writers() > 0
}

/// A reader (or a group of them) that a node waits on for a peer's message.
pub(crate) trait Peer {
    /// Consumes the pending wake-ups.
    fn drain(&self);
    /// The peer's live writers (a killed one counts until a cleanup).
    fn writers(&self) -> usize;
}

macro_rules! peer {
    ($($t:ty),*) => {$(
        impl Peer for $t {
            fn drain(&self) {
                let _ = self.drain_events();
            }
            fn writers(&self) -> usize {
                <$t>::writers(self)
            }
        }
    )*};
}
peer!(
    gaitmix_ipc::topic::MixedStepReader,
    gaitmix_ipc::topic::JointTargetsReader,
    gaitmix_ipc::topic::ReferenceStreamReader,
    gaitmix_ipc::topic::LoggerStatusReader
);

/// Waits until `check` gives a value, the peer is gone, or a signal. Lockstep waits have no time
/// limit while the peer lives, except `give_up` (a live but hung peer).
pub(crate) fn wait_for<P: Peer, T>(
    ipc: &Ipc,
    waiter: &mut Waiter,
    liveness: Duration,
    give_up: Duration,
    peer: &mut P,
    check: &mut dyn FnMut(&mut P) -> Option<T>,
) -> Result<Wait<T>, IpcError> {
    let start = Instant::now();
    loop {
        gaitmix_ipc::signal::progress();
        if let Some(v) = check(peer) {
            return Ok(Wait::Got(v));
        }
        if gaitmix_ipc::signal::stop_requested() {
            return Ok(Wait::Stopped);
        }
        if peer.writers() == 0 {
            return Ok(Wait::Gone);
        }
        // Never past `give_up` by more than a tenth of a millisecond.
        let left = give_up.saturating_sub(start.elapsed());
        let woken = waiter.wait(liveness.min(left.max(Duration::from_micros(100))))?;
        peer.drain();
        if !woken || start.elapsed() > give_up {
            if let Some(v) = check(peer) {
                waiter.note(woken, true);
                return Ok(Wait::Got(v));
            }
            // A peer that wakes us but never sends what we wait for (its messages refused,
            // or a stream it no longer writes to) is as hung as a silent one.
            if start.elapsed() > give_up || !alive(ipc, &|| peer.writers(), true) {
                return Ok(Wait::Gone);
            }
        }
    }
}

/// A status line every `every`.
pub(crate) struct Status {
    every: Option<Duration>,
    last: Instant,
}

impl Status {
    pub(crate) fn new(every: Option<Duration>) -> Self {
        Status {
            every,
            last: Instant::now(),
        }
    }

    /// True when a status line is due (then the next one is `every` later).
    pub(crate) fn due(&mut self) -> bool {
        match self.every {
            Some(e) if self.last.elapsed() >= e => {
                self.last = Instant::now();
                true
            }
            _ => false,
        }
    }
}

/// Watches the robot's sensors for the end of the run this node takes part in.
pub(crate) struct RunWatch {
    pub(crate) run: Option<u64>,
}

impl RunWatch {
    pub(crate) fn new() -> Self {
        RunWatch { run: None }
    }

    /// Looks at a sensor message: true when it ends the run seen so far.
    pub(crate) fn ended(&mut self, m: &gaitmix_ipc::msg::SensorsMsg) -> bool {
        if m.end == 0 {
            self.run = Some(m.run);
            false
        } else {
            self.run == Some(m.run)
        }
    }
}

/// The period of the pattern library as integer ns (the robot's time stamps).
pub(crate) fn period_ns(dt: f64) -> u64 {
    (dt * 1e9).round() as u64
}

/// A lockstep wait for a live peer is given up after this long (a hung peer), unless
/// [`NodeOptions::peer_timeout`] says otherwise.
pub const GIVE_UP: Duration = Duration::from_secs(5);
