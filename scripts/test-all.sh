#!/usr/bin/env bash
# The whole test suite: formatting, clippy and the documentation build, the Rust tests, the
# `mpi` feature's tests (mpirun with 1 to 4 ranks; needs Open MPI, docs/mpi.md), the Python
# package's tests (python/ci.sh) and the ParaView filters' tests (python/tests_paraview/ci.sh).
# .ci/run runs it as it is (README § Tests).
#
# Usage: scripts/test-all.sh [--no-install | --dry-run]
#
# Before building anything it checks what the tests need and installs what is missing (on
# Debian/Ubuntu): the system packages with apt-get (as root, or through sudo), and the Python
# readers vtk, numpy and pyvista into the venv $SPHMOMENTS_READERS_VENV (default
# target/readers-venv; never the system Python). It exports SPHMOMENTS_READERS_PYTHON, that venv's
# python, for the Rust tests that read files with them (tests/io_util/mod.rs).
#   --no-install  only check: if something is missing, print one line naming it and the commands
#                 that install it, and exit with code 2
#   --dry-run     print what is missing and the commands that would install it, and exit (code
#                 0) without installing or testing anything
set -euo pipefail
cd "$(dirname "$0")/.."

mode=install
if [ $# -gt 1 ]; then
    set -- --usage
fi
case "${1:-}" in
    "") ;;
    --no-install) mode=check ;;
    --dry-run) mode=dry-run ;;
    *)
        echo "usage: scripts/test-all.sh [--no-install | --dry-run]" >&2
        exit 2
        ;;
esac
readers_venv="${SPHMOMENTS_READERS_VENV:-target/readers-venv}"
readers=(vtk numpy pyvista)

# --- what the tests need -----------------------------------------------------------------------
missing=()       # what is missing
apt=()           # the Debian packages that provide it
pip_missing=()   # the Python readers missing from the readers' venv
need() {         # need NAME PACKAGE: record NAME as missing, provided by PACKAGE
    missing+=("$1")
    [[ " ${apt[*]-} " == *" $2 "* ]] || apt+=("$2")
}
has_libclang() {
    # bindgen (rsmpi's build) loads libclang.so; libclang-cpp.so is another library
    [ -n "${LIBCLANG_PATH:-}" ] && compgen -G "$LIBCLANG_PATH/libclang*.so*" > /dev/null && return 0
    ldconfig -p 2> /dev/null | grep -Eq 'libclang(-[0-9.]+)?\.so' && return 0
    compgen -G "/usr/lib/llvm-*/lib/libclang.so*" > /dev/null && return 0
    compgen -G "/usr/lib/llvm-*/lib/libclang-[0-9]*.so*" > /dev/null
}
check() {        # fill missing, apt and pip_missing
    missing=()
    apt=()
    pip_missing=()
    command -v pvpython > /dev/null || need pvpython paraview
    command -v Xvfb > /dev/null || need Xvfb xvfb
    command -v mpirun > /dev/null || need mpirun openmpi-bin
    command -v mpicc > /dev/null || need "Open MPI headers (mpicc)" libopenmpi-dev
    has_libclang || need libclang libclang-dev
    if ! command -v python3 > /dev/null; then
        need python3 python3
        need "python3 -m venv" python3-venv
    elif ! python3 -c 'import venv, ensurepip' 2> /dev/null; then
        need "python3 -m venv" python3-venv
    fi
    local module
    for module in "${readers[@]}"; do
        "$readers_venv/bin/python" -c "import $module" 2> /dev/null || pip_missing+=("$module")
    done
}
# plan: the commands that install what check found missing, one per line; with `plan run`
# each is printed and run (apt-get update once, before the one apt-get install)
plan() {
    local run=${1:-}
    local sudo=()
    [ "$(id -u)" -eq 0 ] || ! command -v sudo > /dev/null || sudo=(sudo)
    step() {
        if [ -n "$run" ]; then
            echo "+ $*" >&2
            "$@"
        else
            echo "$*"
        fi
    }
    if [ ${#apt[@]} -gt 0 ]; then
        step "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
        step "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${apt[@]}"
    fi
    if [ ${#pip_missing[@]} -gt 0 ]; then
        [ -x "$readers_venv/bin/python" ] || step python3 -m venv "$readers_venv"
        step "$readers_venv/bin/python" -m pip install --quiet --disable-pip-version-check \
            "${pip_missing[@]}"
    fi
}
what_missing() {
    local what=("${missing[@]}")
    [ ${#pip_missing[@]} -eq 0 ] || what+=("${pip_missing[*]} in $readers_venv")
    local joined
    joined=$(printf '%s, ' "${what[@]}")
    echo "${joined%, }"
}
one_line() { sed ':a;N;$!ba;s/\n/ \&\& /g'; }

check
if [ ${#missing[@]} -gt 0 ] || [ ${#pip_missing[@]} -gt 0 ]; then
    case "$mode" in
        check)
            echo "test-all.sh: missing $(what_missing); install with: $(plan | one_line)" >&2
            exit 2
            ;;
        dry-run)
            echo "test-all.sh: missing $(what_missing); would install with:" >&2
            plan | sed 's/^/  /' >&2
            exit 0
            ;;
    esac
    if [ ${#apt[@]} -gt 0 ] && ! command -v apt-get > /dev/null; then
        echo "test-all.sh: missing $(what_missing); apt-get not found: install the Debian" \
            "packages ${apt[*]} or their equivalents with this system's package manager" >&2
        exit 2
    fi
    if [ ${#apt[@]} -gt 0 ] && [ "$(id -u)" -ne 0 ] && ! command -v sudo > /dev/null; then
        echo "test-all.sh: missing $(what_missing); not root and sudo not found: as root, run" \
            "$(plan | one_line)" >&2
        exit 2
    fi
    echo "test-all.sh: missing $(what_missing); installing them" >&2
    plan run
    check
    if [ ${#missing[@]} -gt 0 ] || [ ${#pip_missing[@]} -gt 0 ]; then
        echo "test-all.sh: still missing after installing: $(what_missing)" >&2
        exit 1
    fi
elif [ "$mode" = dry-run ]; then
    echo "test-all.sh: nothing to install" >&2
    exit 0
fi
SPHMOMENTS_READERS_PYTHON="$(cd "$readers_venv" && pwd)/bin/python"
export SPHMOMENTS_READERS_PYTHON

# --- formatting, lints, documentation ----------------------------------------------------------
cargo fmt --all -- --check
cargo clippy --all-targets -- -D warnings
# the core alone, as the Python package and other programs build it (without `progress`)
cargo clippy -p sphmoments-core --all-targets -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps
# the same with the `mpi` feature (its modules are compiled only with it)
cargo clippy --all-targets --features mpi -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --features mpi

# --- tests ---------------------------------------------------------------------------------------
cargo test --release
# the rest of the suite does not change with the feature: its own tests and unit tests only
cargo test --release --features mpi --test mpi --test mpi_check --test mpi_run
cargo test --release --features mpi --lib distributed
bash python/ci.sh
bash python/tests_paraview/ci.sh
