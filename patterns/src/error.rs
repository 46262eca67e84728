//! The crate's one error type, [`Error`]: every module's error as a variant of its own (each
//! transparent over its cause), so a tool that builds, fits, compacts, measures and verifies a
//! library holds one type and still matches on the cause. Each module keeps its own error for its
//! own functions.

use crate::build::BuildError;
use crate::figures::FiguresError;
use crate::fit::FitError;
use crate::library::CompactError;
use crate::verify::VerifyError;
use crate::wholebody::EvalError;

/// A result whose error is the crate's [`Error`] unless another is named.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// Why building, fitting, compacting, measuring or verifying a pattern library failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A pattern could not be built.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// No grid of corners builds and meets the quality bounds.
    #[error(transparent)]
    Fit(#[from] FitError),
    /// A motion cannot be evaluated on the whole-body model.
    #[error(transparent)]
    Eval(#[from] EvalError),
    /// A library cannot be made compact.
    #[error(transparent)]
    Compact(#[from] CompactError),
    /// A library's figures cannot be measured.
    #[error(transparent)]
    Figures(#[from] FiguresError),
    /// The paper's checks could not run.
    #[error(transparent)]
    Verify(#[from] VerifyError),
}
