#!/usr/bin/env bash
# Build the Python package sphmoments and run its tests (python/tests) against the release
# command-line binary.
#
# Needs python3 (3.10 or newer) with pip and the venv module, and cargo. On Debian the venv
# module is the apt package `python3-venv` (apt-get install -y python3-venv).
#
# Environment: SPHMOMENTS_VENV (default target/python-venv) is the virtual environment used.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)

venv="${SPHMOMENTS_VENV:-target/python-venv}"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet "maturin>=1.16,<2" numpy pytest h5py

# the wheel (abi3: one file for CPython 3.10 and newer), installed into the venv
wheels=$(mktemp -d)
trap 'rm -rf "$wheels"' EXIT
"$venv/bin/maturin" build --release --manifest-path python/Cargo.toml --out "$wheels"
"$venv/bin/python" -m pip install --quiet --force-reinstall --no-deps "$wheels"/sphmoments-*.whl

# the command line, whose output the tests compare with
cargo build --release

"$venv/bin/python" -m pytest python/tests -q
echo "python/ci.sh: done in $(( $(date +%s) - start )) s"
