#!/usr/bin/env bash
# Print the path of the virtual environment holding PySPH for the peer scripts, creating it on
# first use: $PYSPH_VENV, default target/peers/pysph-venv under the repository root.
# Creating it builds PySPH from source with pip (several minutes; needs a C compiler with
# OpenMP and the Python headers, benches/peers/README.md).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
venv=${PYSPH_VENV:-$root/target/peers/pysph-venv}
if [ ! -x "$venv/bin/pysph" ]; then
    echo "pysph_venv.sh: installing PySPH 1.0b2 into $venv" >&2
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet --disable-pip-version-check "pysph==1.0b2" >&2
fi
echo "$venv"
