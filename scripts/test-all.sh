#!/usr/bin/env bash
# The whole test suite: the Rust tests, the Python package's tests (python/ci.sh) and the
# ParaView filters' tests (python/tests_paraview/ci.sh). What .ci/run runs after installing
# the system packages (README § Tests).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --release
bash python/ci.sh
bash python/tests_paraview/ci.sh
