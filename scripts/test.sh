#!/usr/bin/env bash
# The whole gaitmix test suite, as CI runs it. Each step says what it guards.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

# Formatting: one style across the workspace.
step "cargo fmt --check"
cargo fmt --all -- --check

# Lints: warnings are errors, for every target (tests, benches, examples).
step "cargo clippy -D warnings"
cargo clippy --workspace --all-targets --all-features --locked -- -D warnings

# All tests (unit, integration, doc), in release mode: the pattern and ZMP checks run millions of
# kinematics evaluations.
step "cargo test"
cargo test --workspace --release --locked

# The allocation-free crates build for a bare-metal Cortex-M target without alloc.
step "no_std build for thumbv7em-none-eabihf"
if rustup target list --installed 2>/dev/null | grep -qx thumbv7em-none-eabihf; then
    cargo build -p gaitmix-core -p gaitmix-mixer --target thumbv7em-none-eabihf --release --locked
    # No crate in the embedded build may enable an `alloc` feature or link the alloc crate.
    for crate in gaitmix-core gaitmix-mixer; do
        if cargo tree -p "$crate" --target thumbv7em-none-eabihf -e normal,features --locked | grep -E 'feature "(alloc|std)"'; then
            echo "error: $crate pulls in alloc or std on the embedded target" >&2
            exit 1
        fi
    done
    if grep -rn 'extern crate alloc' crates/core/src crates/mixer/src; then
        echo "error: the no_std crates use the alloc crate" >&2
        exit 1
    fi
else
    echo "SKIPPED: rustup reports the thumbv7em-none-eabihf target unavailable on this machine"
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

step "all checks passed"
