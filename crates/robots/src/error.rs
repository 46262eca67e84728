//! The crate's one error type, [`Error`]: a robot that does not load, a library file that cannot
//! be read, a URDF [`crate::init`] cannot propose a `robot.toml` for. Each variant carries its
//! cause; a file's variant names the file.

use std::path::PathBuf;

use gaitmix_core::load::LoadError;

use crate::init::InitError;

/// A result whose error is the crate's [`Error`] unless another is named.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// Why a built-in or on-disk robot, or its pattern library, is not available.
#[derive(Debug)]
#[non_exhaustive]
pub enum Error {
    /// The robot (URDF + `robot.toml`) does not load.
    Load(LoadError),
    /// A pattern library file (or the folder of its pace families) cannot be read.
    Read {
        /// The file or folder.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// No `robot.toml` can be proposed for the URDF.
    Init(InitError),
}

impl Error {
    /// The OS error of a file that cannot be read, if this is one.
    pub fn io(&self) -> Option<&std::io::Error> {
        match self {
            Error::Read { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl core::fmt::Display for Error {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Error::Load(e) => core::fmt::Display::fmt(e, f),
            Error::Read { path, source } => write!(f, "{}: {source}", path.display()),
            Error::Init(e) => core::fmt::Display::fmt(e, f),
        }
    }
}

impl core::error::Error for Error {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match self {
            // Transparent: the cause's message is this error's, so its source is this one's.
            Error::Load(e) => core::error::Error::source(e),
            Error::Init(e) => core::error::Error::source(e),
            Error::Read { source, .. } => Some(source),
        }
    }
}

impl From<LoadError> for Error {
    fn from(e: LoadError) -> Self {
        Error::Load(e)
    }
}

impl From<InitError> for Error {
    fn from(e: InitError) -> Self {
        Error::Init(e)
    }
}
