//! The MCAP log reader behind `gaitmix plot` (`WalkTrace::from_mcap`) and `gaitmix log
//! recover`: any bytes are a walk, or a typed error; never a panic, an abort on a huge
//! declared size, or a hang. What `recover` writes reads back complete, with the same messages.
//! The checks are in `fuzz/checks.rs`, shared with the seed replay of `cargo test`.
#![no_main]

#[path = "../checks.rs"]
#[allow(dead_code)]
mod checks;

libfuzzer_sys::fuzz_target!(|data: &[u8]| checks::mcap_log(data));
