#!/usr/bin/env bash
# The whole gaitmix test suite, as CI runs it. Each step says what it guards and how long it took.
#
# Every cargo step below runs in the release profile: clippy, rustdoc and the tests then share
# their build scripts, proc macros and dependency metadata instead of building each twice.
set -euo pipefail
cd "$(dirname "$0")/.."

started=$SECONDS
last=$SECONDS
step() {
    if [ -n "${current:-}" ]; then
        printf '    (%s: %d s)\n' "$current" $((SECONDS - last))
    fi
    current="$*"
    last=$SECONDS
    printf '\n==> %s\n' "$*"
}

# Formatting: one style across the workspace.
step "cargo fmt --check"
cargo fmt --all -- --check

# Lints: warnings are errors, for every target (tests, benches, examples). `missing_docs` is a
# workspace lint, so an undocumented public item fails here. clippy's `incompatible_msrv` lint
# (on by default) refuses std APIs newer than the workspace's `rust-version`.
step "cargo clippy -D warnings"
cargo clippy --workspace --all-targets --all-features --release --locked -- -D warnings

# The API documentation builds without a warning (broken intra-doc links, bad HTML).
step "cargo doc -D warnings"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --release --locked

# All tests (unit, integration, doc), in release mode: the pattern and ZMP checks run millions of
# kinematics evaluations.
step "cargo test"
cargo test --workspace --release --locked

# The allocation-free crates build for a bare-metal Cortex-M target without alloc. The target is
# installed when rustup can; a machine that cannot build for it fails here.
step "no_std build for thumbv7em-none-eabihf"
if command -v rustup >/dev/null && ! rustup target list --installed | grep -qx thumbv7em-none-eabihf; then
    rustup target add thumbv7em-none-eabihf
fi
cargo build -p gaitmix-core -p gaitmix-mixer -p gaitmix-robots --no-default-features \
    --target thumbv7em-none-eabihf --release --locked
# No crate in the embedded build may enable an `alloc` or `std` feature or link the alloc crate.
for crate in gaitmix-core gaitmix-mixer gaitmix-robots; do
    if cargo tree -p "$crate" --no-default-features --target thumbv7em-none-eabihf -e normal,features --locked | grep -E 'feature "(alloc|std)"'; then
        echo "error: $crate pulls in alloc or std on the embedded target" >&2
        exit 1
    fi
done
if grep -rn 'extern crate alloc' crates/core/src crates/mixer/src crates/robots/src; then
    echo "error: the no_std crates use the alloc crate" >&2
    exit 1
fi

# The minimum supported Rust version (the workspace's `rust-version`) compiles everything, when
# its toolchain is installed (.ci/run installs it).
msrv=$(sed -n 's/^rust-version = "\(.*\)"/\1/p' Cargo.toml)
step "MSRV $msrv: cargo check"
if command -v rustup >/dev/null && rustup toolchain list | grep -q "^$msrv"; then
    # The libraries and the CLI, as a user builds them (tests and benchmarks use newer tools).
    CARGO_TARGET_DIR=target/msrv cargo "+$msrv" check --workspace --locked
else
    echo "skipped: toolchain $msrv is not installed (rustup toolchain install $msrv --profile minimal)"
fi

# The Python bindings: build the wheel with maturin, install it in the test venv, run pytest.
step "Python bindings (maturin + pytest)"
venv=$(bash scripts/py-env.sh)
rm -rf target/wheels
"$venv/bin/maturin" build --release --locked --quiet -m crates/py/Cargo.toml -o target/wheels
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps target/wheels/gaitmix-*.whl
"$venv/bin/python" -m pytest -q crates/py/tests
# The stubs (crates/py/gaitmix.pyi) must match the compiled module: names, signatures, types.
(cd target && "../$venv/bin/python" -m mypy.stubtest gaitmix --allowlist ../crates/py/stubtest-allowlist.txt)

# Fuzzing smoke: every cargo-fuzz target of fuzz/ (the scenario parser, robot.toml + URDF, the
# pattern library, the MCAP reader behind plot, the walker) for a few seconds on its committed
# seeds, in an unoptimised build; scripts/fuzz.sh installs nightly and cargo-fuzz when missing.
# The long runs are `bash scripts/fuzz.sh 600`.
step "fuzz smoke (5 s per target)"
bash scripts/fuzz.sh --smoke 5

step "all checks passed"
printf '    (total: %d s)\n' $((SECONDS - started))
