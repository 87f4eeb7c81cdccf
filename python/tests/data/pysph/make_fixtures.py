"""Run PySPH's 2D dam break (pysph.examples.dam_break_2d, WCSPH) at a coarse spacing for a few
time steps and keep its output; called by make_fixtures.sh with PySPH's Python.

Usage: python make_fixtures.py FORMAT OUTDIR    (FORMAT: hdf5 or npz)

The example sets h and m of its particles from its module's default spacing (0.03) whatever
--dx says; here they follow the coarse spacing: h = hdx * dx, m = dx^2 * rho0, so that a
particle has neighbours within the kernel's support 2 h. The solver writes .hdf5 when h5py is
importable and .npz otherwise; FORMAT=npz hides h5py from PySPH.
"""

import sys

import pysph
from pysph.examples import dam_break_2d

DX = 0.1
END = 0.003


class CoarseDamBreak(dam_break_2d.DamBreak2D):
    def create_particles(self):
        particles = super().create_particles()
        for pa in particles:
            pa.h[:] = self.hdx * self.dx
            pa.m[:] = self.dx**2 * dam_break_2d.ro
        return particles


def main():
    fmt, outdir = sys.argv[1], sys.argv[2]
    if fmt == "npz":
        pysph._has_h5py = False
    elif fmt != "hdf5":
        sys.exit(f"make_fixtures.py: FORMAT is hdf5 or npz, got {fmt}")
    app = CoarseDamBreak(fname="dam_break_2d")
    app.run(["--dx", str(DX), "--tf", str(END), "--pfreq", "1000000", "--kernel",
             "WendlandQuintic", "-d", outdir, "-q"])


if __name__ == "__main__":
    main()
