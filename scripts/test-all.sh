#!/usr/bin/env bash
# The whole test suite: the Rust tests, the `mpi` feature's tests (mpirun with 1 to 4 ranks;
# needs Open MPI, docs/mpi.md), the Python package's tests (python/ci.sh) and the ParaView
# filters' tests (python/tests_paraview/ci.sh). What .ci/run runs after installing the system
# packages (README § Tests).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --release
# the rest of the suite does not change with the feature: its own tests and unit tests only
cargo test --release --features mpi --test mpi --test mpi_check
cargo test --release --features mpi --lib distributed
bash python/ci.sh
bash python/tests_paraview/ci.sh
