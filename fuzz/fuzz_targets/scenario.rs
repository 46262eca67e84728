//! The scenario parser (`gaitmix run` / `sim` files): any bytes either parse into a scenario
//! whose numbers are all finite and in range, or are a typed error; never a panic.
//! The checks are in `fuzz/checks.rs`, shared with the seed replay of `cargo test`.
#![no_main]

#[path = "../checks.rs"]
#[allow(dead_code)]
mod checks;

libfuzzer_sys::fuzz_target!(|data: &[u8]| checks::scenario(data));
