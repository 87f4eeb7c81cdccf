#!/usr/bin/env python3
"""Write a legacy VTK POLYDATA file in the style of DualSPHysics 2D output with VTK's own
writer: points in the x-z plane, point data Idp (uint32), Vel (3 components), Rhop, Mass, Type.

Usage: make_legacy.py OUT.vtk ascii|binary NX NZ DX SEED
The positions are a jittered NX×NZ lattice; Mass = 1000·DX², Rhop = 1000·(1 + 0.01·u).
Also writes OUT.vtk.csv with the same particles as a 2D CSV (x, y = z, mass, density; exact
float64 text), the reference the test compares the analysis of the .vtk with.
"""
import sys

import numpy as np
import vtk
from vtk.util.numpy_support import numpy_to_vtk
from vtk.util.numpy_support import vtk_to_numpy as vtk_to_np


def main():
    out, mode, nx, nz, dx, seed = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5]), int(sys.argv[6])
    rng = np.random.default_rng(seed)
    i, k = np.meshgrid(np.arange(nx), np.arange(nz), indexing="xy")
    n = nx * nz
    pts = np.zeros((n, 3))
    pts[:, 0] = (i.ravel() + 0.5) * dx + rng.uniform(-0.1, 0.1, n) * dx
    pts[:, 2] = (k.ravel() + 0.5) * dx + rng.uniform(-0.1, 0.1, n) * dx
    poly = vtk.vtkPolyData()
    points = vtk.vtkPoints()
    points.SetData(numpy_to_vtk(pts, deep=True))
    poly.SetPoints(points)
    verts = vtk.vtkCellArray()
    for p in range(n):
        verts.InsertNextCell(1)
        verts.InsertCellPoint(p)
    poly.SetVerts(verts)

    def add(name, values, vtk_type):
        arr = numpy_to_vtk(values, deep=True, array_type=vtk_type)
        arr.SetName(name)
        poly.GetPointData().AddArray(arr)

    add("Idp", np.arange(n, dtype=np.uint32), vtk.VTK_UNSIGNED_INT)
    add("Vel", rng.normal(size=(n, 3)), vtk.VTK_DOUBLE)
    add("Rhop", 1000.0 * (1.0 + 0.01 * rng.uniform(size=n)), vtk.VTK_DOUBLE)
    add("Mass", np.full(n, 1000.0 * dx * dx), vtk.VTK_DOUBLE)
    add("Type", np.zeros(n, dtype=np.uint8), vtk.VTK_UNSIGNED_CHAR)
    writer = vtk.vtkPolyDataWriter()
    writer.SetFileName(out)
    writer.SetInputData(poly)
    if mode == "binary":
        writer.SetFileTypeToBinary()
    else:
        writer.SetFileTypeToASCII()
    if not writer.Write():
        sys.exit("writing failed")
    # the reference: what VTK's own reader finds in the file (ASCII files hold rounded digits)
    reader = vtk.vtkPolyDataReader()
    reader.SetFileName(out)
    reader.ReadAllScalarsOn()
    reader.Update()
    back = reader.GetOutput()
    xyz = vtk_to_np(back.GetPoints().GetData()).astype(float)
    mass = vtk_to_np(back.GetPointData().GetArray("Mass")).astype(float)
    rhop = vtk_to_np(back.GetPointData().GetArray("Rhop")).astype(float)
    if back.GetNumberOfPoints() != n:
        sys.exit("VTK read back a different number of points")
    with open(out + ".csv", "w") as f:
        f.write("x,y,mass,density\n")
        for p in range(n):
            f.write(f"{float(xyz[p, 0])!r},{float(xyz[p, 2])!r},{float(mass[p])!r},{float(rhop[p])!r}\n")


if __name__ == "__main__":
    main()
