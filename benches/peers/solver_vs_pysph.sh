#!/usr/bin/env bash
# Solver throughput beside PySPH, 2D dam break, both runs in one session on the same threads.
#
# PySPH 1.0b2's example `dam_break_2d` (WCSPH, Wendland quintic C2 with h = 1.3 dx and support
# 2h, water column 1 m x 2 m, 2278 fluid + 1660 boundary particles, OpenMP) runs to t = 0.4 s.
# sphmoments runs `cases/dambreak_koshizuka_2d.toml`, the same column shape (L x 2L,
# L = 0.146 m), at the resolution whose fluid count is closest to PySPH's and to the same
# dimensionless time T = t sqrt(2g/L): 0.4 s sqrt(2g/1 m) = 1.77.
# Prints particle-steps per second (all particles, fluid and wall, times the steps, over the
# whole process's wall time) of each and their ratio.
#
# Usage, from the repository root:
#   benches/peers/solver_vs_pysph.sh BIN [THREADS]
#     BIN      the sphmoments binary (target/release/sphmoments)
#     THREADS  threads for both codes (default 2)
# Environment: PYSPH_VENV, the virtual environment holding PySPH (default
# target/peers/pysph-venv, created with pip on first use; benches/peers/README.md).
set -euo pipefail
bin=${1:?usage: benches/peers/solver_vs_pysph.sh BIN [THREADS]}
threads=${2:-2}
case=cases/dambreak_koshizuka_2d.toml
name=solver_vs_pysph.sh
here=$(cd "$(dirname "$0")" && pwd)
. "$here/common.sh"

# PySPH: a short run first compiles the example's kernels, so the timed run measures stepping.
"$venv/bin/pysph" run dam_break_2d --tf 0.005 --openmp --disable-output -d "$work/warm" > /dev/null 2>&1
t0=$(now)
"$venv/bin/pysph" run dam_break_2d --tf 0.4 --openmp --disable-output -d "$work/pysph" > "$work/pysph.log" 2>&1
t1=$(now)
read -r _ py_n py_steps < <("$here/pysph_counts.py" "$work/pysph.log" "$work/pysph/profile_info.csv")

# sphmoments: H/dx = 67 gives 34 x 67 = 2278 fluid particles, PySPH's count; the end time
# 1.77 / sqrt(2g/L) = 0.153 s.
end_time=$(python3 -c "import math; print('%.4f' % (0.4 * math.sqrt(2 * 9.81 / 1.0) / math.sqrt(2 * 9.81 / 0.146)))")
t2=$(now)
"$bin" run "$case" --resolution 67 --end-time "$end_time" --output-interval "$end_time" \
    --no-figures --out "$work/ours" > "$work/ours.log" 2>&1
t3=$(now)

python3 - "$py_n" "$py_steps" "$t0" "$t1" "$work/ours/summary.json" "$t2" "$t3" "$threads" << 'EOF'
import json
import sys

py_n, py_steps = int(sys.argv[1]), int(sys.argv[2])
py_time = float(sys.argv[4]) - float(sys.argv[3])
s = json.load(open(sys.argv[5]))
our_time = float(sys.argv[7]) - float(sys.argv[6])
py_rate = py_n * py_steps / py_time
our_rate = s["particle_steps"] / our_time
print(f"PySPH dam_break_2d:  {py_n} particles x {py_steps} steps in {py_time:.2f} s: "
      f"{py_rate:.3e} particle-steps/s ({sys.argv[8]} threads)")
print(f"sphmoments (H/dx 67): {s['n_fluid']} fluid + {s['n_wall']} wall particles x {s['steps']} "
      f"steps in {our_time:.2f} s: {our_rate:.3e} particle-steps/s")
print(f"ratio sphmoments / PySPH: {our_rate / py_rate:.2f}")
EOF
