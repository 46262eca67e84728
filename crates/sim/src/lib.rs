//! # gaitmix-sim
//!
//! A rigid-body simulation of a gaitmix robot (rapier3d) with the motor servo, the sole force
//! sensors and the MCAP log of Figure 8's closed loop.
//!
//! - [`log`]: the MCAP log with Foxglove schemas.

pub mod closed_loop;
pub mod log;
pub mod world;
