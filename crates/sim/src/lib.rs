//! # gaitmix-sim
//!
//! A rigid-body simulation of a gaitmix robot (rapier3d) in the closed loop of Figure 8.
//!
//! | module | what |
//! |---|---|
//! | [`world`] | the robot as a rapier3d multibody on the ground: build from the URDF, step, link poses |
//! | [`servo`] | the motor servo: PD position control with rate feed-forward |
//! | [`sensors`] | sole forces at the sensor points, centre of pressure, torso IMU, joint angles |
//! | [`closed_loop`] | main planner → … → balancer → servo → robot → sensors, every 1 ms |
//! | [`config`] | the settings of a closed-loop run |
//! | [`error`] | why a run could not happen: the crate's [`Error`] |
//! | [`plant`] | the robot's side of one tick: servo, physics step, sensors, bookkeeping, figures |
//! | [`book`] | step bookkeeping: the achieved footprint of each step, the log's step events |
//! | [`evaluate`] | the figures of each tick (ZMP, tilt, support polygon) and the log frame |
//! | [`report`] | what a run measured |
//! | [`stop`] | the flag that ends a run early (a signal handler raises it) |
//! | [`log`] | the MCAP log with Foxglove schemas |

pub mod book;
pub mod closed_loop;
pub mod config;
mod convert;
pub mod error;
pub mod evaluate;
pub mod log;
pub mod plant;
pub mod report;
pub mod sensors;
pub mod servo;
pub mod stop;
pub mod world;

pub use error::{Error, Result};
