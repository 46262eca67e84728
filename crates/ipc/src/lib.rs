//! # gaitmix-ipc
//!
//! The arrows of Figure 8 as iceoryx2 shared-memory topics, so each module of the paper can run
//! as its own process (`gaitmix node <module>`, `gaitmix launch`), as the paper's modules ran as
//! separate real-time modules on one PC.
//!
//! | module | what |
//! |---|---|
//! | [`msg`] | one fixed-size `#[repr(C)]` message per arrow, each with a sequence number and the robot's time stamp (layouts in `docs/ipc.md`) |
//! | [`wire`] | exact conversions to and from the control types, and the checks that refuse a bad message ([`WireError`]) |
//! | [`topic`] | latest-value topics and ordered streams on iceoryx2 blackboards with wake-up events: no heap allocation per message |
//! | [`ns`] | per-run namespaces ([`Namespace`]), the per-process context ([`Ipc`]), dead-node cleanup |
//! | [`poll`], [`timer`] | an allocation-free epoll over the readers' wake-ups, the 1 ms timerfd |
//! | [`bell`] | a futex wake-up in shared memory for the 1 ms round trip (robot → balancer → robot) |
//! | [`alloc_count`] | a counting allocator for the no-allocation tests |
//! | [`mod@say`], [`signal`] | status lines that stay whole on a shared standard error; signals, memory faults and the stuck-loop watchdog |
//!
//! Every iceoryx2 generic is instantiated in this crate, behind concrete types (`SensorsWriter`,
//! `ReferenceReader`, …): a crate that uses them compiles no iceoryx2 code of its own.
//!
//! ## Topics
//!
//! | topic ([`topics`]) | message | from → to | kind | rate |
//! |---|---|---|---|---|
//! | `sensors` | [`msg::SensorsMsg`] | robot → balancer | latest | 1 kHz |
//! | `tick` | [`msg::TickMsg`] | robot → sequence manager (its clock) | latest | 1 kHz |
//! | `targets` | [`msg::JointTargetsMsg`] | balancer → robot | latest | 1 kHz |
//! | `reference` | [`msg::ReferenceMsg`] | sequence manager → balancer, robot | stream (each reader needs every tick's, and the sequence manager runs one tick ahead) | 1 kHz |
//! | `step_request` | [`msg::StepRequestMsg`] | sequence manager → generator | latest | from 100 ms before a step's end, every tick until answered |
//! | `mixed_step` | [`msg::MixedStepMsg`] | generator → sequence manager | latest | one per request |
//! | `command_query` | [`msg::CommandQueryMsg`] | generator → main planner | latest | one per request (more when footprints are refused) |
//! | `input` | [`msg::InputMsg`] | main planner → step planner (generator) | latest | one per query (timeline scripts) |
//! | `footprint` | [`msg::FootprintMsg`] | main planner → generator | latest | one per query (footprint scripts) |
//! | `step_events` | [`msg::StepEventMsg`] | robot → logger, operator | stream | 2 per step |
//! | `planner_events` | [`msg::StepEventMsg`] | generator → operator | stream | per queued, refused or clamped footprint |
//! | `frames` | [`msg::FrameMsg`] | robot → logger | stream | 1 kHz / `log_every` (50 Hz) |
//! | `logger` | [`msg::LoggerStatusMsg`] | logger → robot, operator | latest | per frame written |
#![warn(missing_docs)]

pub mod alloc_count;
pub mod bell;
pub mod clock;
pub mod error;
pub mod msg;
pub mod ns;
pub mod poll;
pub mod say;
pub mod signal;
pub mod timer;
pub mod topic;
pub mod wire;

pub use bell::Bell;
pub use error::{Error, IpcError, Op, Result, WireError};
pub use ns::{Ipc, Namespace, Peers};
pub use poll::Poller;
pub use timer::TimerFd;

/// The iceoryx2 service flavour: inter-process, single-threaded ports (create them on the
/// thread that uses them).
pub(crate) type Svc = iceoryx2::prelude::ipc::Service;

/// The [`Bell`]s of a namespace, by the node that waits on each.
pub mod bells {
    /// The balancer's: rung by the robot (sensors) and the sequence manager (references).
    pub const BALANCER: &str = "balancer";
    /// The robot's, in real time: rung by the balancer (joint targets).
    pub const ROBOT: &str = "robot";
}

/// The topic names (the last part of `gaitmix/<ns>/<topic>`).
pub mod topics {
    /// Robot → balancer.
    pub const SENSORS: &str = "sensors";
    /// Robot → sequence manager (its clock).
    pub const TICK: &str = "tick";
    /// Balancer → robot.
    pub const TARGETS: &str = "targets";
    /// Sequence manager → balancer, robot.
    pub const REFERENCE: &str = "reference";
    /// Sequence manager → generator.
    pub const STEP_REQUEST: &str = "step_request";
    /// Generator → sequence manager.
    pub const MIXED_STEP: &str = "mixed_step";
    /// Generator → main planner.
    pub const COMMAND_QUERY: &str = "command_query";
    /// Main planner → generator (timeline scripts).
    pub const INPUT: &str = "input";
    /// Main planner → generator (footprint scripts).
    pub const FOOTPRINT: &str = "footprint";
    /// Robot → logger, operator.
    pub const STEP_EVENTS: &str = "step_events";
    /// Generator → operator.
    pub const PLANNER_EVENTS: &str = "planner_events";
    /// Robot → logger.
    pub const FRAMES: &str = "frames";
    /// Logger → robot, operator.
    pub const LOGGER: &str = "logger";
}
