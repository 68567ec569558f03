#!/usr/bin/env bash
# Build the virtual environment .venv from nothing: the PyPI ROS 2 Jazzy wheels, the package's
# dependencies, and hipex_ros itself (editable). Idempotent; re-run after changing requirements.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${HIPEX_VENV:-.venv}
PYTHON=${PYTHON:-python3}
if [ ! -x "$VENV/bin/python" ]; then
    "$PYTHON" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install --quiet --upgrade pip
"$VENV/bin/python" -m pip install --quiet -r requirements-test.txt
# compat mode: a plain path entry, so a colcon install on PYTHONPATH takes precedence.
"$VENV/bin/python" -m pip install --quiet --no-deps -e . --config-settings editable_mode=compat
