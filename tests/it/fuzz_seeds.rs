//! Every committed fuzz seed (`fuzz/corpus/<target>/`) and crash artifact
//! (`fuzz/artifacts/<target>/`) through the checks of its fuzz target (`fuzz/checks.rs`), on
//! stable Rust: what the fuzzer once found, or was seeded with, stays checked by `cargo test`.
//! Fuzzing itself is `bash scripts/fuzz.sh [SECONDS]` (nightly, cargo-fuzz).

use std::path::Path;

#[path = "../../fuzz/checks.rs"]
mod checks;

/// Runs `check` on every file of `fuzz/corpus/<target>/` and `fuzz/artifacts/<target>/`;
/// returns how many seeds there were (the artifacts are usually none).
fn replay(target: &str, check: fn(&[u8])) -> usize {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    let mut seeds = 0;
    for dir in ["corpus", "artifacts"] {
        let Ok(entries) = std::fs::read_dir(root.join(dir).join(target)) else {
            continue;
        };
        let mut paths: Vec<_> = entries
            .map(|e| e.expect("a directory entry").path())
            .collect();
        paths.sort();
        for p in paths.iter().filter(|p| p.is_file()) {
            let data = std::fs::read(p).expect("a seed reads");
            // A panic names the file: the input to look at with the fuzz target.
            eprintln!("{}", p.display());
            check(&data);
            if dir == "corpus" {
                seeds += 1;
            }
        }
    }
    seeds
}

#[test]
fn scenario_seeds_pass_the_parser_checks() {
    assert!(replay("scenario", checks::scenario) >= 5);
}

#[test]
fn robot_seeds_pass_the_loader_checks() {
    assert!(replay("robot", checks::robot) >= 1);
}

#[test]
fn library_seeds_pass_the_reader_and_walk_checks() {
    assert!(replay("library", checks::library) >= 1);
}

#[test]
fn mcap_log_seeds_pass_the_reader_and_recover_checks() {
    assert!(replay("mcap_log", checks::mcap_log) >= 2);
}

#[test]
fn walker_seeds_pass_the_walker_checks() {
    assert!(replay("walker", checks::walker) >= 40);
}
