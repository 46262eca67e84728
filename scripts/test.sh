#!/usr/bin/env bash
# The whole gaitmix test suite: every test of the Rust crates (unit, integration, doc) and of the
# Python bindings. Each step says what it guards and how long it took. The checks that only
# compile (fmt, clippy, rustdoc, the no_std build, the MSRV) are scripts/lint.sh; CI (.ci/run)
# runs both.
#
# Every cargo step runs in the release profile, as scripts/lint.sh's do: they share their build
# scripts, proc macros and dependency metadata instead of building each twice.
set -euo pipefail
cd "$(dirname "$0")/.."

source scripts/steps.sh

# All tests (unit, integration, doc), in release mode: the pattern and ZMP checks run millions of
# kinematics evaluations.
step "cargo test (scripts/run_tests.py)"
# Two published humanoid URDFs (JVRC-1, GR1T2) for the tests of `robot init` and the loader on
# URDFs gaitmix was not made for: fetched at pinned versions once, cached in target/.
bash scripts/fetch-robots.sh >/dev/null
# The test binaries `cargo test --workspace --release` builds, in one schedule instead of one
# after another: the CLI's (real-time walks that mostly wait, and JVRC-1 started first) at
# normal priority, the others beside it at nice 19, four tests at a time each; and beside them
# the Python wheel (maturin, installed in the test venv) and, once it and the JVRC-1 test are
# done, the Python bindings' tests (pytest, two workers, each test file on one). Those read the
# CLI that `cargo test` built (a test compares a Python walk with it) and JVRC-1's robot.toml
# and library that tests/it/published.rs made (the same two commands on the same URDF), not
# made a second time.
venv=$(bash scripts/py-env.sh)
# PyO3's build scripts read the interpreter from the environment (PYO3_PYTHON and three more);
# maturin sets them for its build, and any cargo step with other values reruns them and compiles
# pyo3, numpy and the bindings' crate again. Every cargo step here gets maturin's values for
# the interpreter it is given (`-i`): the wheel and the doc tests share one build of the three.
py=$(python3 -c 'import sys; print(sys.executable)')
export PYO3_PYTHON="$py" PYTHON_SYS_EXECUTABLE="$py" PYO3_BUILD_EXTENSION_MODULE=1
export PYO3_ENVIRONMENT_SIGNATURE=$("$py" -c 'import struct, sys; v = sys.version_info; print("cpython-%d.%d-%dbit" % (v[0], v[1], 8 * struct.calcsize("P")))')
rm -rf target/wheels
python3 scripts/run_tests.py --test-threads 4 \
    --beside wheel - "
    '$venv/bin/maturin' build --release --locked --quiet -i '$py' -m crates/py/Cargo.toml -o target/wheels &&
    '$venv/bin/python' -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps target/wheels/gaitmix-*.whl" \
    --beside pytest wheel,gaitmix-it-long0 "
    GAITMIX_EXE='$PWD/target/release/gaitmix' GAITMIX_PUBLISHED_JVRC1='$PWD/target/test-published/jvrc1' \
    '$venv/bin/python' -m pytest -q -n 2 --dist loadfile crates/py/tests"

# The stubs (crates/py/gaitmix.pyi) must match the compiled module: names, signatures, types.
step "Python stubs (mypy stubtest)"
(cd target && "../$venv/bin/python" -m mypy.stubtest gaitmix --allowlist ../crates/py/stubtest-allowlist.txt)

# Fuzzing: `cargo test` above replays every committed seed and crash artifact of the five
# cargo-fuzz targets through their checks (tests/it/fuzz_seeds.rs, fuzz/checks.rs) on stable
# Rust. The fuzzing runs themselves (nightly, cargo-fuzz, AddressSanitizer) are
# `bash scripts/fuzz.sh [SECONDS]`, outside this suite: the five-second smoke runs that were here
# added little beyond the seeds and cost ~5 min (nightly, cargo-fuzz and a build of the workspace).

step "all tests passed"
printf '    (total: %d s)\n' $((SECONDS - started))
