//! # gaitmix-patterns
//!
//! Offline construction of the typical stepping patterns that gaitmix mixes online (Sections 4.1,
//! 4.2 and 6.2 of Nishiwaki et al.), for any robot with a `robot.toml`.
//!
//! - [`cart`]: fast ZMP-following generation on the cart-table model, extended to position and
//!   velocity boundary conditions at both ends (equations in its docs);
//! - [`design`]: footprints, timing, feet and designed ZMP of each pattern;
//! - [`wholebody`]: the whole-body evaluation of any motion (the ZMP of Eq. (2) through the legs'
//!   IK), the one copy the builder, `gaitmix run`, `gaitmix verify` and the tests use;
//! - [`catalogue`]: Table 1 and the turning segments as pattern specifications;
//! - [`constants`]: the constants of Eqs. (3)–(6) and the boundary states they give;
//! - [`build`]: the cart-table solution and the whole-body correction loop;
//! - [`fit`]: the grid fitted to the robot: corners shrink until their patterns build and meet
//!   the quality bounds;
//! - [`library`]: the library writer, the compact form and the manifest;
//! - [`figures`]: a library's quality figures measured from its own bytes (a compact one's too);
//! - [`verify`]: the paper's mixture checks and the sweeps of the footprint domain;
//! - [`error`]: the crate's one error type, every module's error as its cause.

// `!(x > 0.0)` is deliberate: it is true for NaN, which must be rejected too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod build;
pub mod cart;
pub mod catalogue;
pub mod constants;
pub mod design;
pub mod error;
pub mod figures;
pub mod fit;
pub mod library;
pub mod verify;
pub mod wholebody;

pub use error::{Error, Result};
