//! The crate's one error type, [`Error`]: every module's error as a variant of its own (each
//! transparent over its cause), so a caller that builds a walker, plans and commands steps holds
//! one type and still matches on the cause. Each module keeps its own small error for the
//! functions that can fail only one way.

use crate::footprint::StepError;
use crate::mix::IndexError;
use crate::pace::PaceError;
use crate::planner::InputError;
use crate::walker::WalkerError;

/// A result whose error is the crate's [`Error`] unless another is named.
pub type Result<T, E = Error> = core::result::Result<T, E>;

gaitmix_core::transparent_error! {
    /// Why an operation of gaitmix-mixer failed.
    #[derive(Debug)]
    #[non_exhaustive]
    pub enum Error {
        /// The walking pattern generator refused a footprint.
        Step(StepError),
        /// A walker cannot be made for the library.
        Walker(WalkerError),
        /// The library lacks what the mixer needs.
        Index(IndexError),
        /// A pace family does not fit the nominal library.
        Pace(PaceError),
        /// An input vector's component is not a number in [-1, 1].
        Input(InputError),
        /// A scenario file is unreadable or invalid.
        #[cfg(feature = "std")]
        Scenario(crate::scenario::ScenarioError),
        /// A robot's push bound cannot be set up.
        #[cfg(feature = "std")]
        Bound(crate::push_bound::BoundError),
    }
}
