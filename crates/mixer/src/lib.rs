//! # gaitmix-mixer
//!
//! Online mixture and connection of typical stepping patterns (Section 5 of Nishiwaki et al.):
//! the main planner, the step planner, the walking pattern generator and the sequence manager of
//! Figure 8. `#![no_std]`, no `alloc`: everything runs on an embedded controller.
//!
//! | Figure 8 module | file | input → output |
//! |---|---|---|
//! | main planner | [`main_planner`] | a [`Script`] (footprints or a joystick timeline) → footprints or input vectors, on the sequence manager's request |
//! | step planner | [`planner`] | an [`Input`] vector + the generator's state → a [`Footprint`] inside the limits |
//! | walking pattern generator | [`generator`] | a [`Footprint`] → a mixed [`Step`] (or a [`StepError`], state unchanged) and the stopping steps after it |
//! | sequence manager | [`sequence`] | mixed steps → a [`Tick`] every 1 ms (the body reference, the request for the next footprint) |
//!
//! - [`mix`]: the library indexed by corner; the mixture weights of Eqs. (9) and (11), their
//!   generalisation over the whole grid, and the turning mixtures;
//! - [`step`]: a mixed step; sampling it mixes the channels as the superposition
//!   `x-z mix + y-z mix − in-place pattern` (the perpendicular mixture of Section 5.2, refined:
//!   see [`Step::base`]), mirrors right-foot steps and places the step on the stance sole;
//! - [`pace`]: a step time per step, the pace families mixed at equal phase (beyond the paper);
//! - [`turn`]: turning by any angle up to the library's largest, mixed from the turning segments
//!   and the straight patterns (beyond the paper's discrete turns);
//! - [`walker`]: [`Walker`], generator and sequence manager in one value, the 1 ms path of a
//!   one-process controller;
//! - [`error`]: the crate's one error type, [`Error`], every module's error as its cause;
//! - with feature `std`: [`scenario`] (scenario files) and [`play`] (a script played open loop).
//!
//! Connection needs no blending: every pattern satisfies Eqs. (3)–(6), weights sum to one, so
//! two steps whose feet meet also meet in torso position and velocity.
#![no_std]
#![warn(missing_docs)]
#![forbid(unsafe_code)]
// `!(x > 0.0)` is deliberate: it is true for NaN, which must be rejected too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[cfg(feature = "std")]
extern crate std;

pub mod capture;
pub mod error;
pub mod footprint;
pub mod generator;
pub mod main_planner;
pub mod mix;
pub mod pace;
pub mod planner;
pub mod push_bound;
pub mod sequence;
pub mod step;
pub mod turn;
pub mod walker;

#[cfg(feature = "std")]
pub mod play;
#[cfg(feature = "std")]
pub mod scenario;

pub use error::{Error, Result};
pub use footprint::{Footprint, Rejected, StepError};
pub use generator::{GenState, Generator, Mode, Stopping};
pub use main_planner::{Command, MainPlanner, PlannerEvent, Script, StepSink, TimedInput};
pub use mix::Patterns;
pub use planner::{Cadence, Input, plan_pace, plan_step};
pub use sequence::{NOTICE_S, SequenceManager, Tick};
pub use step::{Step, StepKind};
pub use walker::{Walker, WalkerError};
