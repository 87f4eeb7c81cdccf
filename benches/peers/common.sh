# Set-up shared by the solver peer scripts (sourced, not run): checks the case file and the
# binary, finds or builds the PySPH environment (pysph_venv.sh), makes a work directory removed
# on exit and gives both codes the same threads. The caller sets name, bin, threads, case, here.
[ -f "$case" ] || { echo "$name: run from the repository root ($case not found)" >&2; exit 2; }
[ -x "$bin" ] || { echo "$name: $bin is not an executable" >&2; exit 2; }
venv=$("$here/pysph_venv.sh")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMP_NUM_THREADS=$threads RAYON_NUM_THREADS=$threads
now() { date +%s.%N; }
