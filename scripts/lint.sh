#!/usr/bin/env bash
# The checks of the gaitmix tree that only read or compile it: the docs and the layout, fmt,
# clippy, rustdoc, the no_std build for an embedded target and the minimum supported Rust
# version. Each step says what it guards and how long it took. The tests are scripts/test.sh;
# CI (.ci/run) runs both.
#
# Every cargo step runs in the release profile, as scripts/test.sh's do: they share their build
# scripts, proc macros and dependency metadata instead of building each twice.
set -euo pipefail
cd "$(dirname "$0")/.."

source scripts/steps.sh

# The docs: README.md at most 300 lines, no file citing a tracker issue by number, every
# relative link and every cited repository path in existence (seconds; no build).
step "docs check (scripts/check_docs.py)"
python3 scripts/check_docs.py

# The layout: no import cycle among the files of a crate, each printed with the lines that
# close it (seconds; no build).
step "layout check (scripts/check_layout.py)"
python3 scripts/check_layout.py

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

# The minimum supported Rust version (the workspace's `rust-version`). Every locked dependency
# declares a `rust-version` no newer than it (read from `cargo metadata`; instant), clippy's
# `incompatible_msrv` lint above refuses newer std APIs in our code, and the MSRV toolchain
# (.ci/run installs it) compiles the crates an embedded controller builds: core, mixer, robots.
# (Checking the whole workspace with it compiled every dependency a second time: ~10 min.)
msrv=$(sed -n 's/^rust-version = "\(.*\)"/\1/p' Cargo.toml)
step "MSRV $msrv: dependencies' rust-version, cargo check of core, mixer, robots"
cargo metadata --format-version 1 --locked --all-features | python3 -c '
import json, sys
msrv = tuple(int(x) for x in sys.argv[1].split("."))
newer = [f"{p['"'"'name'"'"']} {p['"'"'version'"'"']} needs Rust {p['"'"'rust_version'"'"']}"
         for p in json.load(sys.stdin)["packages"]
         if p.get("rust_version") and tuple(int(x) for x in p["rust_version"].split(".")[:3]) > msrv + (0,) * (3 - len(msrv))]
print("\n".join(newer) or "every dependency builds with Rust " + sys.argv[1])
sys.exit(1 if newer else 0)' "$msrv"
if command -v rustup >/dev/null && rustup toolchain list | grep -q "^$msrv"; then
    CARGO_TARGET_DIR=target/msrv cargo "+$msrv" check -p gaitmix-core -p gaitmix-mixer -p gaitmix-robots --locked
else
    echo "skipped: toolchain $msrv is not installed (rustup toolchain install $msrv --profile minimal)"
fi

step "all checks passed"
printf '    (total: %d s)\n' $((SECONDS - started))
