//! The `gaitmix` command line and facade, one binary: the CLI as a Unix tool, the behaviour
//! goldens, the fuzz seeds, a killed demo, the CSV export checked from its own columns, pictures.

mod bad_input;
mod cli;
mod demo;
mod fuzz_seeds;
mod golden;
mod ipc_faults;
mod ipc_garbage;
mod ipc_lockstep;
#[cfg(feature = "live")]
mod live;
mod outputs;
mod plot;
mod published;
mod refusals;
mod reports;
mod run_csv;
mod signals;
#[cfg(feature = "live")]
mod teleop;
