//! The pattern-library reader, and walking with what it accepts. The checksum is recomputed
//! over the input first, so the fuzzer reaches the structural checks behind it (a wrong
//! checksum alone is refused before anything else). A library that parses and indexes is
//! walked on H6's limits: a few footprints, then ticks until it rests; every output finite.
//! The checks are in `fuzz/checks.rs`, shared with the seed replay of `cargo test`.
#![no_main]

#[path = "../checks.rs"]
#[allow(dead_code)]
mod checks;

libfuzzer_sys::fuzz_target!(|data: &[u8]| checks::library(data));
