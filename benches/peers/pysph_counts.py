#!/usr/bin/env python3
"""Particle and step counts of a PySPH dam-break run, for the peer scripts.

Usage: pysph_counts.py LOG PROFILE_CSV

LOG is the run's standard output: PySPH's dam-break geometries print
"2D dam break with F fluid, B boundary particles" or
"3D dam break with F fluid, B boundary, O obstacle particles". PROFILE_CSV is the run's
profile_info.csv, whose row for Integrator.stage1 counts the calls of the integrator's first
stage: one per time step. Prints "FLUID TOTAL STEPS".
"""
import csv
import re
import sys


def counts(log_path, profile_path):
    text = open(log_path, encoding="utf-8", errors="replace").read()
    m = re.search(r"dam break with (\d+) fluid, (\d+) boundary(?:, (\d+) obstacle)? particles", text)
    if m is None:
        raise SystemExit(f"pysph_counts.py: no particle count in {log_path}")
    fluid = int(m.group(1))
    total = fluid + int(m.group(2)) + int(m.group(3) or 0)
    steps = None
    with open(profile_path, newline="") as fh:
        for row in csv.reader(fh):
            if len(row) > 3 and row[2].strip() == "Integrator.stage1":
                steps = int(float(row[3]))
                break
    if steps is None:
        raise SystemExit(f"pysph_counts.py: no Integrator.stage1 row in {profile_path}")
    return fluid, total, steps


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    print(*counts(sys.argv[1], sys.argv[2]))
