#!/usr/bin/env bash
# The process split's fault test at full size: 100 SIGKILLs at seeded random times, spread over the main
# planner, the generator and the logger of a real-time `gaitmix launch` (34 each, 102 runs).
# Each run checks: no fall, torso tilt under 2 degrees, a stop step and standing (main planner or
# generator killed), the walk completed (logger killed), a log readable to its last flushed step.
# CI runs the same test with 7 kills per module. About 6 s of wall time per run.
#
#   bash scripts/kill_test.sh            # seed 9
#   GAITMIX_KILL_SEED=42 bash scripts/kill_test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_BUILD_JOBS="${CARGO_BUILD_JOBS:-1}"
GAITMIX_KILL_RUNS="${GAITMIX_KILL_RUNS:-100}" \
    cargo test --release --locked --test it ipc_faults::killing -- --nocapture --test-threads=3
