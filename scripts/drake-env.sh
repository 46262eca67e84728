#!/usr/bin/env bash
# The Python environment of the comparison with Drake (benches/drake/zmp_planner.py): a venv in
# target/drake-venv with the pinned packages of benches/drake/requirements.txt. Idempotent;
# prints the venv. Not part of the tests: `bash scripts/test.sh` never installs Drake.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/drake-venv
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv" >&2
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r benches/drake/requirements.txt >&2
echo "$venv"
