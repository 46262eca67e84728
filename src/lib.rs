//! # gaitmix
//!
//! Online humanoid walking control by footprint specification, after Nishiwaki, Sugihara,
//! Kagami, Inaba and Inoue, "Online Mixture and Connection of Basic Motions for Humanoid Walking
//! Control by Footprint Specification".
//!
//! This crate is the facade and the `gaitmix` command-line tool. The parts live in their own
//! crates, re-exported here:
//!
//! - [`core`] (`gaitmix-core`, no_std): robot model, kinematics, whole-body ZMP, the library
//!   format, the online balancer;
//! - [`mixer`] (`gaitmix-mixer`, no_std): the main planner, step planner, walking pattern
//!   generator and sequence manager;
//! - [`patterns`] (`gaitmix-patterns`): building pattern libraries, whole-body evaluation,
//!   the paper's checks;
//! - [`sim`] (`gaitmix-sim`): the closed loop on a rapier3d simulation, MCAP logs;
//! - [`robots`] (`gaitmix-robots`): the built-in H6;
//! - `live` (feature `live`, on by default): the Foxglove live view and the keyboard (and, with
//!   feature `gamepad`, gamepad) teleop of `gaitmix sim --live` / `--teleop`.
//!
//! ```no_run
//! let robot = gaitmix::robots::h6::robot().expect("the built-in H6 loads");
//! println!("{} weighs {:.1} kg", robot.model.name, robot.model.total_mass());
//! ```

pub use gaitmix_core as core;
pub use gaitmix_mixer as mixer;
pub use gaitmix_patterns as patterns;
pub use gaitmix_robots as robots;
pub use gaitmix_sim as sim;

pub mod export;
#[cfg(feature = "live")]
pub mod live;
pub mod output;
pub mod plot;
pub mod posture;
