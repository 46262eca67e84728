#!/usr/bin/env bash
# The faults a deployment meets, at full size, by hand (the test suite runs a short set of each
# on every `bash scripts/test.sh`): each module of a `gaitmix launch` killed at seeded random
# times (kill_test.sh, ~10 min), stopped for 0.1 s, 1 s and for good (freeze_test.sh, over an
# hour), and garbage written into every kind of shared-memory file of a running launch (zeros,
# random bytes, truncation, bit flips in turn; real time and lockstep; 20 runs per kind of file,
# ~15 min).
# The bad-input cases (URDFs, robot.toml, scenarios, libraries, logs, the Python API) are
# ordinary tests: tests/it/bad_input.rs, crates/*/tests, crates/py/tests.
#
#   bash scripts/faults.sh                      # everything, 20 runs per case, seed 9
#   bash scripts/faults.sh garbage              # one part: kill, freeze or garbage
#   GAITMIX_FAULT_RUNS=2 GAITMIX_KILL_SEED=42 bash scripts/faults.sh
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_BUILD_JOBS="${CARGO_BUILD_JOBS:-1}"
runs="${GAITMIX_FAULT_RUNS:-20}"
parts=("${@:-kill freeze garbage}")
for part in ${parts[*]}; do
    case "$part" in
        kill) GAITMIX_KILL_RUNS=$((runs * 5)) bash scripts/kill_test.sh ;;
        freeze) GAITMIX_FREEZE_RUNS="$runs" bash scripts/freeze_test.sh ;;
        garbage)
            GAITMIX_GARBAGE_RUNS="$runs" cargo test --release --locked --test it \
                ipc_garbage::garbage_in_every_kind -- --ignored --nocapture --test-threads=1 ;;
        *) echo "unknown part $part (kill, freeze, garbage)" >&2; exit 2 ;;
    esac
done
