//! [`Error`]: why a simulated run could not happen, the one error type of the crate (a fall is a
//! result, not an error: [`crate::report::Report::fell`]).

use gaitmix_core::posture::LegsError;
use gaitmix_mixer::walker::WalkerError;

/// Why a run could not happen.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The pattern library does not fit the robot or the mixer.
    #[error(transparent)]
    Library(#[from] WalkerError),
    /// The simulation could not be built.
    #[error(transparent)]
    Sim(#[from] crate::world::SimError),
    /// The log could not be read or written.
    #[error(transparent)]
    Log(#[from] crate::log::LogError),
    /// The initial posture has no IK solution.
    #[error("initial posture: {0}")]
    Posture(#[source] LegsError),
}

/// The crate's results.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// The name the closed loop's error had first.
pub type LoopError = Error;
