#!/usr/bin/env bash
# The Python environment of the bindings' tests: a virtualenv in target/py-venv with the pinned
# tools of crates/py/requirements-dev.txt (maturin, numpy, pytest). Idempotent; prints the venv.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/py-venv
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv" >&2
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r crates/py/requirements-dev.txt >&2
echo "$venv"
