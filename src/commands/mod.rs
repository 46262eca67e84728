//! Subcommands of the `gaitmix` CLI.

pub mod build_patterns;
pub mod launch;
pub mod model;
pub mod node;
pub mod patterns;
pub mod plot;
pub mod robot;
pub mod run;
pub mod sim;
pub mod verify;
