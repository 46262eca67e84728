//! Subcommands of the `gaitmix` CLI.

pub mod model;
