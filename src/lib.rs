//! # gaitmix
//!
//! Online humanoid walking control by footprint specification, after Nishiwaki, Sugihara,
//! Kagami, Inaba and Inoue, "Online Mixture and Connection of Basic Motions for Humanoid Walking
//! Control by Footprint Specification".
//!
//! This crate is the facade and the `gaitmix` command-line tool. The allocation-free parts live
//! in [`core`] (`gaitmix-core`: robot model, kinematics, whole-body ZMP).
//!
//! ```no_run
//! let robot = gaitmix::robot::default_robot().expect("the built-in H6 loads");
//! println!("{} weighs {:.1} kg", robot.model.name, robot.model.total_mass());
//! ```

pub use gaitmix_core as core;
pub use gaitmix_mixer as mixer;

pub mod plot;
pub mod posture;
pub mod robot;
pub mod verify;
pub mod walk;
pub mod wholebody;
