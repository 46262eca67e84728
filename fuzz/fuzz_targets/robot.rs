//! robot.toml + URDF loading: the input is a robot.toml, a NUL byte, and a URDF. Any bytes
//! either load into a finished model or are a typed error; never a panic or a hang.
//! The checks are in `fuzz/checks.rs`, shared with the seed replay of `cargo test`.
#![no_main]

#[path = "../checks.rs"]
#[allow(dead_code)]
mod checks;

libfuzzer_sys::fuzz_target!(|data: &[u8]| checks::robot(data));
