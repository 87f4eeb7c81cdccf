#!/usr/bin/env bash
# The measurements of docs/mpi.md: peak memory per rank, time and bytes sent against P.
# Usage: benches/mpi/run.sh DIM N_SIDE H_FACTOR [P...]   (run from the repository root after
# `cargo build --release --features mpi`); writes into ${OUT:-/tmp/sphmoments-mpi-bench}.
set -euo pipefail
dim=$1; side=$2; hf=$3; shift 3
ranks=${*:-1 2 4}
bin=$PWD/target/release/sphmoments
out=${OUT:-/tmp/sphmoments-mpi-bench}
mkdir -p "$out"; cd "$out"
dx=$(python3 -c "print(1/$side)")
h=$(python3 -c "print($hf/$side)")
ext=1,1; [ "$dim" = 3 ] && ext=1,1,1
in=in_${dim}d_$side.csv
[ -f "$in" ] || "$bin" generate jittered --dim "$dim" --dx "$dx" --extent "$ext" --seed 1 -o "$in" >&2
n=$(($(wc -l < "$in") - 1))
echo "# ${dim}D, N = $n, dx = $dx, h = $h, input $(du -h "$in" | cut -f1)"
# the single-process run (no MPI), its peak memory from /usr/bin/time
/usr/bin/time -f "serial wall_s %e peak_rss_mib %M" env SPHMOMENTS_NO_MPI=1 \
  "$bin" moments -i "$in" --dim "$dim" --h "$h" -o serial.vtu 2>&1 | grep -E "^serial|error" \
  | awk '{ $5 = sprintf("%.1f", $5 / 1024); print }'
for p in $ranks; do
  start=$(date +%s.%N)
  SPHMOMENTS_MPI_REPORT=1 mpirun --allow-run-as-root --oversubscribe -np "$p" \
    "$bin" moments -i "$in" --dim "$dim" --h "$h" -o "p$p.pvtu" 2> "p$p.log"
  end=$(date +%s.%N)
  echo "P=$p wall_s $(python3 -c "print(round($end - $start, 2))")"
  grep '^rank' "p$p.log" | sort -t' ' -k2,2
done
