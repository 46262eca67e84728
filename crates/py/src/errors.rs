//! The Python exceptions of the module: `StepError`, `LibraryError`, `RobotError`, `IkError`,
//! `ScenarioError` (all `ValueError`) and `SimError` (`RuntimeError`); and [`Error`], the typed
//! cause of each, which picks the exception by its variant and gives the cause's message.

use std::fmt;
use std::path::PathBuf;

use gaitmix_core::library::LibraryError as RsLibraryError;
use gaitmix_core::load::LoadError;
use gaitmix_core::posture::LegsError;
use gaitmix_core::urdf_export::ExportError;
use gaitmix_mixer::footprint::StepError as RsStepError;
use gaitmix_mixer::planner::InputError;
use gaitmix_mixer::push_bound::BoundError;
use gaitmix_mixer::scenario::ScenarioError as RsScenarioError;
use gaitmix_mixer::walker::WalkerError;
use gaitmix_sim::closed_loop::LoopError;
use pyo3::PyErr;
use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};

create_exception!(
    gaitmix,
    StepError,
    PyValueError,
    "The walking pattern generator refused a footprint; the walker is unchanged."
);
create_exception!(
    gaitmix,
    LibraryError,
    PyValueError,
    "A pattern library is unreadable, corrupted, or built for another robot."
);
create_exception!(
    gaitmix,
    RobotError,
    PyValueError,
    "A robot (URDF + robot.toml) does not load."
);
create_exception!(
    gaitmix,
    SimError,
    PyRuntimeError,
    "A simulation could not be built or its log not written."
);
create_exception!(
    gaitmix,
    IkError,
    PyValueError,
    "A leg cannot reach the pose asked for."
);

create_exception!(
    gaitmix,
    ScenarioError,
    PyValueError,
    "A scenario file is unreadable or invalid."
);

/// Why a call of the module failed, each cause typed. `From<Error> for PyErr` raises the
/// exception of its kind with the cause's message.
#[derive(Debug)]
pub(crate) enum Error {
    /// The generator refused a footprint: `StepError`.
    Step(RsStepError),
    /// A walker cannot be made for the library: `LibraryError`.
    Walker(WalkerError),
    /// A library file cannot be read: `LibraryError`.
    ReadLibrary {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A library file is not a library: `LibraryError`.
    Library {
        /// The file.
        path: PathBuf,
        /// Why.
        source: RsLibraryError,
    },
    /// The library cache's lock was poisoned by a panic: `LibraryError`.
    CachePoisoned,
    /// The pace families beside a library cannot be read: `LibraryError`.
    Paces(gaitmix_robots::Error),
    /// The robot does not load: `RobotError`.
    Load(LoadError),
    /// A robot's push bound cannot be set up: `RobotError`.
    Bound(BoundError),
    /// A URDF cannot be exported: `OSError` for a file that cannot be read or written,
    /// `RobotError` for the rest.
    Export(ExportError),
    /// An exported path is not UTF-8: `RobotError`.
    NotUtf8(PathBuf),
    /// A leg cannot reach the pose: `IkError`.
    Legs(LegsError),
    /// An input vector's component is not a number in [-1, 1]: `ValueError`.
    Input {
        /// Which input: `plan`, `inputs[3]`.
        at: String,
        /// Which component, and its value.
        source: InputError,
    },
    /// A scenario is unreadable or invalid: `ScenarioError`.
    Scenario(RsScenarioError),
    /// A closed-loop run could not happen: `LibraryError` for a library that does not fit the
    /// robot or the mixer, `SimError` for the rest.
    Loop(LoopError),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Step(e) => e.fmt(f),
            Error::Walker(e) => e.fmt(f),
            Error::ReadLibrary { path, source } => {
                write!(f, "cannot read {}: {source}", path.display())
            }
            Error::Library { path, source } => write!(f, "{}: {source}", path.display()),
            Error::CachePoisoned => f.write_str("library cache poisoned"),
            Error::Paces(e) => e.fmt(f),
            Error::Load(e) => e.fmt(f),
            Error::Bound(e) => e.fmt(f),
            Error::Export(e) => e.fmt(f),
            Error::NotUtf8(path) => write!(f, "{}: not UTF-8", path.display()),
            Error::Legs(e) => e.fmt(f),
            Error::Input { at, source } => write!(f, "{at}: {source}"),
            Error::Scenario(e) => e.fmt(f),
            Error::Loop(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::ReadLibrary { source, .. } => Some(source),
            Error::Library { source, .. } => Some(source),
            Error::Input { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl From<Error> for PyErr {
    fn from(e: Error) -> PyErr {
        let message = e.to_string();
        match e {
            Error::Step(_) => StepError::new_err(message),
            Error::Walker(_)
            | Error::ReadLibrary { .. }
            | Error::Library { .. }
            | Error::CachePoisoned
            | Error::Paces(_)
            | Error::Loop(LoopError::Library(_)) => LibraryError::new_err(message),
            Error::Load(_) | Error::Bound(_) | Error::NotUtf8(_) => RobotError::new_err(message),
            Error::Export(ExportError::Read { .. } | ExportError::Write { .. }) => {
                PyOSError::new_err(message)
            }
            Error::Export(_) => RobotError::new_err(message),
            Error::Legs(_) => IkError::new_err(message),
            Error::Input { .. } => PyValueError::new_err(message),
            Error::Scenario(_) => ScenarioError::new_err(message),
            Error::Loop(_) => SimError::new_err(message),
        }
    }
}

macro_rules! from_cause {
    ($($variant:ident($ty:ty)),* $(,)?) => {
        $(impl From<$ty> for Error {
            fn from(e: $ty) -> Self {
                Error::$variant(e)
            }
        })*
    };
}

from_cause!(
    Step(RsStepError),
    Walker(WalkerError),
    Paces(gaitmix_robots::Error),
    Load(LoadError),
    Bound(BoundError),
    Export(ExportError),
    Legs(LegsError),
    Scenario(RsScenarioError),
    Loop(LoopError),
);
