//! The walking pattern generator and the sequence manager (`Walker`, the built-in H6 library)
//! fed arbitrary footprint and joystick sequences: never a panic; a refused footprint leaves
//! the walker's state as it was; every 1 ms output is finite and the soles stay on or above
//! the ground.
//! The checks are in `fuzz/checks.rs`, shared with the seed replay of `cargo test`.
#![no_main]

#[path = "../checks.rs"]
#[allow(dead_code)]
mod checks;

libfuzzer_sys::fuzz_target!(|data: &[u8]| checks::walker(data));
