//! The crate's one error type, [`Error`] (also named [`IpcError`]): why a transport operation
//! failed, each iceoryx2 or system error kept as its typed cause; and the wire format's refusals
//! ([`WireError`]), which a node counts rather than fails on, and which [`Error::Wire`] carries
//! where a caller wants one type.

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

/// The error of an iceoryx2 or system call behind an [`Error::Op`]: iceoryx2 has one error type
/// per operation, each kept as it is.
pub type Cause = Box<dyn std::error::Error + Send + Sync + 'static>;

/// A result whose error is the crate's [`Error`] unless another is named.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// The name the transport's error had first.
pub type IpcError = Error;

/// Why a transport operation failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A namespace that is not `[A-Za-z0-9._-]{1,48}`.
    #[error("invalid namespace {0:?}: use 1 to 48 of A-Z a-z 0-9 . _ -")]
    Namespace(String),
    /// An iceoryx2 or system operation failed.
    #[error("{op:?} failed: {}", OpDetail(what, source))]
    Op {
        /// The operation.
        op: Op,
        /// On what: the service, port or file.
        what: String,
        /// What iceoryx2 or the system said, if it said anything.
        #[source]
        source: Option<Cause>,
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
        #[source]
        error: std::io::Error,
    },
    /// A message refused by the wire format's checks.
    #[error(transparent)]
    Wire(#[from] WireError),
}

/// `what: cause`, either alone when the other is missing. An iceoryx2 cause is shown in its
/// `Debug` form (the variant's name, its most precise words), an OS error as it reads.
struct OpDetail<'a>(&'a String, &'a Option<Cause>);

impl std::fmt::Display for OpDetail<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.0)?;
        let Some(e) = self.1 else { return Ok(()) };
        if !self.0.is_empty() {
            f.write_str(": ")?;
        }
        match e.downcast_ref::<std::io::Error>() {
            Some(io) => write!(f, "{io}"),
            None => write!(f, "{e:?}"),
        }
    }
}

impl Error {
    /// A failed operation on `what`, with no cause to keep.
    pub(crate) fn op(op: Op, what: impl Into<String>) -> Self {
        Error::Op {
            op,
            what: what.into(),
            source: None,
        }
    }

    /// A failed operation on `what` and the iceoryx2 or system error behind it.
    pub(crate) fn op_from(
        op: Op,
        what: impl Into<String>,
        cause: impl std::error::Error + Send + Sync + 'static,
    ) -> Self {
        Error::Op {
            op,
            what: what.into(),
            source: Some(Box::new(cause)),
        }
    }

    pub(crate) fn io(what: &'static str) -> Self {
        Error::Io {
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
