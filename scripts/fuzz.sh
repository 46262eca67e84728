#!/usr/bin/env bash
# Fuzzes every parser of outside bytes with cargo-fuzz (libFuzzer, nightly Rust), each target for
# SECONDS (default 60), one after the other:
#
#   scenario  gaitmix_mixer::scenario::Scenario::parse (run / sim scenario files)
#   robot     gaitmix_core::load::load_robot_from_str (robot.toml + URDF)
#   library   gaitmix_core::library::PatternLibrary::parse, then walking with the library
#   mcap_log  gaitmix::plot::WalkTrace::from_mcap (gaitmix plot) and gaitmix_sim::log::recover
#   walker    gaitmix_mixer::walker::Walker fed arbitrary footprint and joystick sequences
#
# Usage: bash scripts/fuzz.sh [--smoke] [SECONDS] [TARGET...]
#
# --smoke (scripts/test.sh): an unoptimised build without sanitizer or debug info, which compiles
# about twice as fast from scratch; for runs of a few seconds speed does not matter. Without it:
# release with debug assertions and AddressSanitizer (cargo-fuzz's defaults), for real runs.
#
# Installs what it needs: the nightly toolchain (rustup, minimal profile) and cargo-fuzz (pinned
# below, from crates.io). The committed seeds are fuzz/corpus/<target>/ (small; the generated
# ones come from `cargo +nightly run --release --example make_seeds` in fuzz/); what the fuzzer adds
# goes to target/fuzz-corpus/<target>/, its output to target/fuzz-logs/<target>.log, and a crash
# to fuzz/artifacts/<target>/ (then the script fails). The last line per target gives the
# executions per second and libFuzzer's coverage figures (cov: edges, ft: features).
set -euo pipefail
cd "$(dirname "$0")/.."

CARGO_FUZZ_VERSION=0.13.2
build=(-O)
work_root=target/fuzz-corpus
if [ "${1:-}" = "--smoke" ]; then
    build=(--dev --sanitizer none)
    work_root=target/fuzz-corpus-smoke
    shift
fi
seconds=${1:-60}
shift || true
if [ $# -gt 0 ]; then
    targets=("$@")
else
    targets=(scenario robot library mcap_log walker)
fi

# Where no nightly toolchain can be had (a machine that cannot download toolchains), the smoke
# run of scripts/test.sh says so and skips; a real run fails.
if ! rustup toolchain list | grep -q '^nightly'; then
    if ! rustup toolchain install nightly --profile minimal; then
        if [ "${build[0]}" = "--dev" ]; then
            echo "SKIPPED: no nightly toolchain, which cargo-fuzz needs; the fuzz smoke did not run" >&2
            exit 0
        fi
        exit 1
    fi
fi
if [ "$(cargo fuzz --version 2>/dev/null || true)" != "cargo-fuzz $CARGO_FUZZ_VERSION" ]; then
    cargo install cargo-fuzz --version "=$CARGO_FUZZ_VERSION" --locked
fi

# One build of every target.
(cd fuzz && cargo +nightly fuzz build "${build[@]}")

mkdir -p target/fuzz-logs
failed=0
for t in "${targets[@]}"; do
    work="$work_root/$t"
    mkdir -p "$work"
    log="target/fuzz-logs/$t.log"
    # -timeout: an input that runs 10 s is a hang, reported as a crash; -rss_limit_mb: so is
    # one that needs more than 2 GB. The seeds are read from fuzz/corpus, new inputs written to
    # the work corpus.
    if ! (cd fuzz && cargo +nightly fuzz run "${build[@]}" "$t" "../$work" "corpus/$t" -- \
        -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1) \
        >"$log" 2>&1; then
        failed=1
        echo "FAILED: $t (see $log and fuzz/artifacts/$t/)" >&2
        grep -E "ERROR|panicked|SUMMARY|Test unit written|out-of-memory|timeout" "$log" | head -n 20 >&2
    fi
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
    cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -n 1)
    printf '%-9s %ss: %s runs, %s exec/s, %s\n' "$t" "$seconds" "${runs:-?}" "${rate:-?}" "${cov:-?}"
done
exit $failed
