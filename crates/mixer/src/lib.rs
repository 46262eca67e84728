//! # gaitmix-mixer
//!
//! Online mixture and connection of typical stepping patterns (Section 5 of Nishiwaki et al.):
//! the walking pattern generator, the step planner and the sequence manager of Figure 8.
//! `#![no_std]`, no `alloc`: everything runs on an embedded controller.
//!
//! - [`mix`]: the library indexed by corner; the mixture weights of Eqs. (9) and (11), their
//!   generalisation over the whole grid, and the turning mixtures;
//! - [`step`]: a mixed step; sampling mixes the channels, takes x from the x-z mixture and y from
//!   the y-z mixture (the perpendicular mixture of Section 5.2), mirrors right-foot steps, places
//!   the step on the stance sole;
//! - [`generator`]: the walking pattern generator, a state machine from footprints to steps that
//!   keeps a stopping step ready;
//! - [`planner`]: the step planner, from an input vector to a footprint;
//! - [`sequence`]: the sequence manager and [`Walker`], the 1 ms path.
//!
//! Connection needs no blending: every pattern satisfies Eqs. (3)–(6), weights sum to one, so
//! two steps whose feet meet also meet in torso position and velocity.
#![no_std]
#![warn(missing_docs)]
#![forbid(unsafe_code)]
// `!(x > 0.0)` is deliberate: it is true for NaN, which must be rejected too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod footprint;
pub mod generator;
pub mod mix;
pub mod planner;
pub mod sequence;
pub mod step;

pub use footprint::{Footprint, Pose2, StepError};
pub use generator::{Generator, Mode};
pub use mix::Patterns;
pub use planner::{Input, plan_step};
pub use sequence::{Tick, Walker};
pub use step::{Step, StepKind, StepSample};
