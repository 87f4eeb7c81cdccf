#!/usr/bin/env bash
# Solver throughput beside PySPH, 3D dam break, both runs in one session on the same threads.
#
# PySPH 1.0b2's example `dam_break_3d` (SPHERIC benchmark test 2: a column 1.228 x 1 x 0.55 m
# against an obstacle in a 3.22 x 1 x 1 m tank; WCSPH, Wendland quintic C2 with h = 1.3 dx and
# support 2h, one boundary layer, EPEC integrator, OpenMP) runs at spacing DX to END s.
# sphmoments runs CASE (default cases/dambreak_3d.toml, the Colagrossi column 2H x H x H/2,
# H = 0.6 m) to the same END at the spacing that gives it as many fluid particles as PySPH has.
# The flows differ, so the measure is the work both must do: fluid particle-steps per second
# over the whole process's wall time. All particle-steps per second (fluid, walls, obstacle)
# are printed for reference.
#
# Usage, from the repository root:
#   benches/peers/solver3d_vs_pysph.sh BIN [THREADS] [DX] [END]
#     BIN      the sphmoments binary (target/release/sphmoments)
#     THREADS  threads for both codes (default 2)
#     DX       PySPH's particle spacing in m (default 0.04)
#     END      simulated time in s (default 0.3)
# Environment: CASE (another 3D case file), PYSPH_VENV (benches/peers/pysph_venv.sh).
set -euo pipefail
bin=${1:?usage: benches/peers/solver3d_vs_pysph.sh BIN [THREADS] [DX] [END]}
threads=${2:-2}
dx=${3:-0.04}
end=${4:-0.3}
case=${CASE:-cases/dambreak_3d.toml}
name=solver3d_vs_pysph.sh
here=$(cd "$(dirname "$0")" && pwd)
. "$here/common.sh"

"$venv/bin/pysph" run dam_break_3d --dx "$dx" --tf 0.002 --openmp --disable-output -d "$work/warm" > /dev/null 2>&1
t0=$(now)
"$venv/bin/pysph" run dam_break_3d --dx "$dx" --tf "$end" --openmp --disable-output -d "$work/pysph" > "$work/pysph.log" 2>&1
t1=$(now)
read -r py_fluid py_total py_steps < <("$here/pysph_counts.py" "$work/pysph.log" "$work/pysph/profile_info.csv")

# The case's column volume and reference length give the resolution with PySPH's fluid count:
# n = V / dx^3, resolution = reference_length / dx.
resolution=$(python3 - "$case" "$py_fluid" << 'EOF_PY'
import sys
import tomllib

case = tomllib.load(open(sys.argv[1], "rb"))
lo, hi = case["geometry"]["column_min"], case["geometry"]["column_max"]
volume = 1.0
for a, b in zip(lo, hi):
    volume *= b - a
dx = (volume / int(sys.argv[2])) ** (1.0 / 3.0)
print("%.4g" % (case["discretization"]["reference_length"] / dx))
EOF_PY
)
t2=$(now)
"$bin" run "$case" --resolution "$resolution" --end-time "$end" --output-interval "$end" \
    --no-figures --out "$work/ours" > "$work/ours.log" 2>&1
t3=$(now)

python3 - "$py_fluid" "$py_total" "$py_steps" "$t0" "$t1" "$work/ours/summary.json" "$t2" "$t3" \
    "$threads" "$dx" "$end" "$case" "$resolution" << 'EOF_PY'
import json
import sys

a = sys.argv
py_fluid, py_total, py_steps = int(a[1]), int(a[2]), int(a[3])
py_time = float(a[5]) - float(a[4])
s = json.load(open(a[6]))
our_time = float(a[8]) - float(a[7])
py_f, py_all = py_fluid * py_steps / py_time, py_total * py_steps / py_time
our_f, our_all = s["fluid_particle_steps"] / our_time, s["particle_steps"] / our_time
print(f"PySPH dam_break_3d, dx = {a[10]} m: {py_fluid} fluid of {py_total} particles x "
      f"{py_steps} steps to t = {a[11]} s in {py_time:.1f} s ({a[9]} threads)")
print(f"  fluid particle-steps/s {py_f:.3e}, all particle-steps/s {py_all:.3e}")
print(f"sphmoments {a[12]}, resolution {a[13]}: {s['n_fluid']} fluid + {s['n_wall']} wall "
      f"particles x {s['steps']} steps in {our_time:.1f} s")
print(f"  fluid particle-steps/s {our_f:.3e}, all particle-steps/s {our_all:.3e}")
print(f"ratio sphmoments / PySPH (fluid particle-steps/s): {our_f / py_f:.2f}")
EOF_PY
