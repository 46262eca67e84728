//! # gaitmix-core
//!
//! The allocation-free foundation of gaitmix, an implementation of Nishiwaki et al., "Online
//! Mixture and Connection of Basic Motions for Humanoid Walking Control by Footprint
//! Specification":
//!
//! - [`model`]: an immutable robot [`Model`] of fixed capacity (const generic), validated when it
//!   is built, with the walking parameters of its `robot.toml` ([`RobotParams`]).
//! - [`kinematics`]: forward kinematics of every link ([`forward_kinematics`]), or of the links
//!   that carry mass ([`forward_kinematics_of`], [`mass_carriers`]).
//! - [`ik`]: analytic inverse kinematics of a 6-DOF leg whose hip axes and ankle axes intersect,
//!   with a fixed-size numerical fallback for other legs ([`leg_ik`]).
//! - [`zmp`]: the whole-body ZMP of Eq. (2) from link poses over time, and the cart-table ZMP of a
//!   single mass.
//! - [`pose`]: the pose vocabulary ([`GroundPose`], [`LevelPose`], [`BodyReference`]).
//! - [`posture`]: the nominal walking posture and both legs by IK ([`posture::solve_legs`]).
//! - [`sole`]: what a foot's force sensors read and the centre of pressure they give.
//! - [`balancer`], [`compliance`] and [`controller`]: the online balancer (the paper's torso
//!   shift), the foot compliance (ankle compliance, landing hold), and the robot side of
//!   Figure 8 as one no-alloc call per 1 ms tick ([`controller::Controller::step`]).
//! - [`support`]: the support polygon of one or both soles and the margin of a point to its edge.
//! - `load` (feature `std`): the URDF + `robot.toml` loader.
//! - [`error`]: the crate's one error type, [`Error`], every module's error as its cause.
//!
//! Conventions: SI units and radians; REP-103 axes (x forward, y left, z up); the ground is the
//! plane z = 0 of the world frame; gravity is (0, 0, -[`GRAVITY`]).
//!
//! Invariants: nothing in this crate allocates or panics on input; every fallible operation
//! returns a small `Copy` error enum of its module ([`Error`] holds any of them). The crate is
//! `#![no_std]` without `alloc` and builds for `thumbv7em-none-eabihf`.
#![no_std]
#![warn(missing_docs)]
#![forbid(unsafe_code)]
// `!(x > 0.0)` is deliberate throughout: it is true for NaN, which must be rejected too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[cfg(feature = "std")]
extern crate std;

pub mod balancer;
pub mod compliance;
pub mod controller;
pub mod error;
pub mod hash;
pub mod ik;
pub mod kinematics;
pub mod leg;
pub mod library;
pub mod math;
pub mod mirror;
pub mod model;
pub mod params;
pub mod pose;
pub mod posture;
pub mod rng;
pub mod servo;
pub mod sole;
pub mod support;
pub mod zmp;

#[cfg(feature = "std")]
pub mod load;
#[cfg(feature = "std")]
pub mod mesh;
#[cfg(feature = "std")]
pub mod urdf_export;

pub use error::{Error, Result};
pub use ik::{IkError, IkMethod, leg_ik};
pub use kinematics::{
    FkError, LinkPoses, forward_kinematics, forward_kinematics_of, mass_carriers,
};
pub use model::{
    DEFAULT_CAPACITY, JointKind, Leg, LegAnalytic, Link, MAX_SENSORS, Model, ModelError, Name,
    RobotModel, RobotParams, Side, SoleRect,
};
pub use pose::{BodyReference, GroundPose, LevelPose};
pub use support::{SupportError, SupportPolygon};
pub use zmp::{ZmpError, ZmpSum, ZmpTrack, cart_table_zmp, whole_body_zmp};

/// Standard gravity used throughout gaitmix, m/s² (the ground is z = 0, gravity points along -z).
pub const GRAVITY: f64 = 9.81;
