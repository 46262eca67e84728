//! The errors of the transport ([`IpcError`]) and of the wire format ([`WireError`]).

/// Which transport operation failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// Building a service or node name.
    Name,
    /// Creating the node.
    CreateNode,
    /// Opening or creating a service.
    OpenService,
    /// Creating a port (writer, reader, notifier, listener).
    CreatePort,
    /// Waking the readers.
    Notify,
    /// Waiting or consuming wake-ups.
    Wait,
    /// Listing or cleaning up nodes.
    Nodes,
    /// A system call (epoll, timerfd).
    System,
}

/// Why a transport operation failed.
#[derive(Debug, thiserror::Error)]
pub enum IpcError {
    /// A namespace that is not `[A-Za-z0-9._-]{1,48}`.
    #[error("invalid namespace {0:?}: use 1 to 48 of A-Z a-z 0-9 . _ -")]
    Namespace(String),
    /// An iceoryx2 or system operation failed.
    #[error("{op:?} failed: {detail}")]
    Op {
        /// The operation.
        op: Op,
        /// What iceoryx2 or the system said.
        detail: String,
    },
    /// Every lane of a topic is held (by live writers, or by writers killed in this run).
    #[error(
        "{0}: every lane is taken (another writer runs, or too many killed writers in this run)"
    )]
    NoFreeLane(String),
    /// A system call failed.
    #[error("{what}: {error}")]
    Io {
        /// The call.
        what: &'static str,
        /// The error.
        error: std::io::Error,
    },
}

impl IpcError {
    pub(crate) fn op(op: Op, detail: impl Into<String>) -> Self {
        IpcError::Op {
            op,
            detail: detail.into(),
        }
    }

    pub(crate) fn io(what: &'static str) -> Self {
        IpcError::Io {
            what,
            error: std::io::Error::last_os_error(),
        }
    }
}

/// Why a message was refused. Every field a peer writes is checked before it reaches a control
/// type: a refused message is counted by the node and changes nothing.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum WireError {
    /// A NaN or infinite number.
    #[error("{field} is not finite")]
    NotFinite {
        /// Which field.
        field: &'static str,
    },
    /// An enumeration code out of range.
    #[error("{field} has the invalid code {code}")]
    BadCode {
        /// Which field.
        field: &'static str,
        /// The code.
        code: u64,
    },
    /// A count beyond its array or the model.
    #[error("{field} = {got}, more than {max}")]
    TooMany {
        /// Which field.
        field: &'static str,
        /// Given.
        got: u64,
        /// Allowed.
        max: u64,
    },
    /// A count that does not match the robot model.
    #[error("{field} = {got}, the model has {expected}")]
    Mismatch {
        /// Which field.
        field: &'static str,
        /// Given.
        got: u64,
        /// The model's.
        expected: u64,
    },
    /// A step whose mixtures name patterns the library does not have, or whose sample count
    /// disagrees with them.
    #[error("step refers to patterns the library does not have ({0})")]
    BadStep(&'static str),
    /// A quaternion that is not of unit length.
    #[error("torso_rotation is not a unit quaternion (norm {0})")]
    NotUnit(f64),
    /// A sequence number other than the expected one.
    #[error("sequence {got}, expected {expected}")]
    Sequence {
        /// Given.
        got: u64,
        /// Expected.
        expected: u64,
    },
    /// A time stamp that does not match the sequence number.
    #[error("stamp {got_ns} ns, expected {expected_ns} ns")]
    Stamp {
        /// Given.
        got_ns: u64,
        /// Expected.
        expected_ns: u64,
    },
}
