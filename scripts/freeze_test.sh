#!/usr/bin/env bash
# The process split's freeze test at full size: each of the six modules of a `gaitmix launch`
# stopped (SIGSTOP) at seeded random times inside the walk, for 0.1 s, 1 s and for good, 20
# runs of each in real time and 10 in lockstep (540 runs, about 8 s each: over an hour). Each
# run checks: standing (no fall, torso tilt under 2 degrees); a stop the run survives lets the
# walk finish; a stop for good ends the launch within 5 s with an error naming the module.
# CI runs one module of each mode frozen for good and one stopped for a second.
#
#   bash scripts/freeze_test.sh                       # 20 runs per case, seed 9
#   GAITMIX_FREEZE_RUNS=2 GAITMIX_KILL_SEED=42 bash scripts/freeze_test.sh
#   GAITMIX_FREEZE_MODULES=robot,balancer bash scripts/freeze_test.sh   # those modules, in that order
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_BUILD_JOBS="${CARGO_BUILD_JOBS:-1}"
GAITMIX_FREEZE_RUNS="${GAITMIX_FREEZE_RUNS:-20}" \
    cargo test --release --locked --test it ipc_faults::stopping_each_module -- --ignored --nocapture --test-threads=1
