#!/usr/bin/env bash
# The whole test suite: formatting, clippy and the documentation build, the Rust tests, the
# `mpi` feature's tests (mpirun with 1 to 4 ranks; needs Open MPI, docs/mpi.md), the Python
# package's tests (python/ci.sh) and the ParaView filters' tests (python/tests_paraview/ci.sh).
# What .ci/run runs after installing the system packages (README § Tests).
#
# Before building anything it checks that the system tools exist; if some are missing it prints
# one line naming the packages to install and exits with code 2.
set -euo pipefail
cd "$(dirname "$0")/.."

# --- system tools (the Debian packages of .ci/run) -------------------------------------------
missing=()       # what is missing
apt=()           # the Debian packages that provide it
need() {         # need NAME PACKAGE: record NAME as missing, provided by PACKAGE
    missing+=("$1")
    [[ " ${apt[*]-} " == *" $2 "* ]] || apt+=("$2")
}
command -v pvpython > /dev/null || need pvpython paraview
command -v Xvfb > /dev/null || need Xvfb xvfb
command -v mpirun > /dev/null || need mpirun openmpi-bin
command -v mpicc > /dev/null || need "Open MPI headers (mpicc)" libopenmpi-dev
has_libclang() {
    # bindgen (rsmpi's build) loads libclang.so; libclang-cpp.so is another library
    [ -n "${LIBCLANG_PATH:-}" ] && compgen -G "$LIBCLANG_PATH/libclang*.so*" > /dev/null && return 0
    ldconfig -p 2> /dev/null | grep -Eq 'libclang(-[0-9.]+)?\.so' && return 0
    compgen -G "/usr/lib/llvm-*/lib/libclang.so*" > /dev/null && return 0
    compgen -G "/usr/lib/llvm-*/lib/libclang-[0-9]*.so*" > /dev/null
}
has_libclang || need libclang libclang-dev
if ! command -v python3 > /dev/null; then
    need python3 python3
    need "python3 -m venv" python3-venv
elif ! python3 -c 'import venv, ensurepip' 2> /dev/null; then
    need "python3 -m venv" python3-venv
fi
pip_missing=()
if command -v python3 > /dev/null; then
    for module in vtk numpy pyvista; do
        python3 -c "import $module" 2> /dev/null || pip_missing+=("$module")
    done
fi
if [ ${#missing[@]} -gt 0 ] || [ ${#pip_missing[@]} -gt 0 ]; then
    what=("${missing[@]}" "${pip_missing[@]}")
    todo=()
    [ ${#apt[@]} -gt 0 ] && todo+=("apt-get install -y ${apt[*]}")
    [ ${#pip_missing[@]} -gt 0 ] && todo+=("python3 -m pip install ${pip_missing[*]}")
    joined=$(printf '%s, ' "${what[@]}")
    echo "test-all.sh: missing ${joined%, }; install with: $(printf '%s && ' "${todo[@]}" | sed 's/ && $//')" >&2
    exit 2
fi

# --- formatting, lints, documentation ----------------------------------------------------------
cargo fmt --all -- --check
cargo clippy --all-targets -- -D warnings
# the core alone, as the Python package and other programs build it (without `progress`)
cargo clippy -p sphmoments-core --all-targets -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps

# --- tests ---------------------------------------------------------------------------------------
cargo test --release
# the rest of the suite does not change with the feature: its own tests and unit tests only
cargo test --release --features mpi --test mpi --test mpi_check
cargo test --release --features mpi --lib distributed
bash python/ci.sh
bash python/tests_paraview/ci.sh
