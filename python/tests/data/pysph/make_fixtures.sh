#!/usr/bin/env bash
# Regenerate the PySPH fixtures in this directory (README.md): PySPH's 2D dam break at
# dx = 0.1 m for 26 steps (make_fixtures.py), run twice, writing .hdf5 and .npz, then
# `pysph dump_vtk` of the .hdf5 (one .vtu per particle array) and the run's .info.
#
# Usage: python/tests/data/pysph/make_fixtures.sh
# Environment: PYSPH_VENV (default target/pysph-fixtures-venv) is the virtual environment that
# PySPH is installed into on first use; building PySPH from source takes several minutes and
# needs a C compiler and the Python headers.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../../.." && pwd)
venv=${PYSPH_VENV:-$root/target/pysph-fixtures-venv}
if [ ! -x "$venv/bin/pysph" ]; then
    echo "make_fixtures.sh: installing PySPH 1.0b2, h5py and pyvisfile into $venv" >&2
    python3 -m venv "$venv"
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
        "pysph==1.0b2" h5py pyvisfile
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$venv/bin/python" "$here/make_fixtures.py" hdf5 hdf5
"$venv/bin/python" "$here/make_fixtures.py" npz npz
# the last output of the run (the first is the initial state)
last=$(cd hdf5 && ls dam_break_2d_[0-9]*.hdf5 | sort | tail -n 1)
stem=${last%.hdf5}
if [ ! -f "npz/$stem.npz" ]; then
    echo "make_fixtures.sh: the npz run has no $stem.npz" >&2
    exit 1
fi
"$venv/bin/pysph" dump_vtk -s x,y,z,h,m,rho,p -d vtk "hdf5/$last"

rm -f "$here"/dam_break_2d*
cp "hdf5/$last" "npz/$stem.npz" hdf5/dam_break_2d.info vtk/*.vtu "$here/"
"$venv/bin/python" -c 'import h5py, numpy, pysph, pyvisfile.vtk
print("make_fixtures.sh: PySPH", pysph.__version__, "h5py", h5py.__version__, "NumPy",
      numpy.__version__)'
ls -l "$here"
