#!/usr/bin/env python3
"""Read files written by sphmoments with VTK's own reader, pyvista and NumPy and compare them
with the CSV output of the same run.

Usage: check_vtu.py REF.csv FILE [FILE ...]
  .vtu  read with vtkXMLUnstructuredGridReader
  .pvd  read with pyvista's PVDReader; every time step must equal REF.csv
  .npz  read with numpy.load
Every numeric CSV column must appear with identical values (float64 round trip is exact),
no array may appear that the CSV lacks, and points must equal x, y[, z] (z = 0 in 2D).
Exit code 0 when everything matches, 1 otherwise (the message says what differs).
"""
import csv
import sys

import numpy as np


def load_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names, body = rows[0], rows[1:]
    cols = {}
    for k, name in enumerate(names):
        try:
            cols[name] = np.array([float(r[k]) for r in body])
        except ValueError:
            pass  # text column: not written to .vtu/.npz
    return len(body), cols


def compare(label, n, ref, arrays, points=None):
    errors = []
    got_n = len(next(iter(arrays.values()))) if arrays else 0
    if got_n != n:
        errors.append(f"{label}: {got_n} rows, CSV has {n}")
    for name, ref_v in ref.items():
        if name not in arrays:
            errors.append(f"{label}: array {name} missing")
        elif not np.array_equal(np.asarray(arrays[name], dtype=float), ref_v):
            diff = np.max(np.abs(np.asarray(arrays[name], dtype=float) - ref_v))
            errors.append(f"{label}: array {name} differs (max |diff| = {diff})")
    for name in arrays:
        if name not in ref:
            errors.append(f"{label}: array {name} is not in the CSV")
    if points is not None:
        axes = [ref[a] for a in ("x", "y", "z") if a in ref]
        expect = np.zeros((n, 3))
        for k, a in enumerate(axes):
            expect[:, k] = a
        if points.shape != (n, 3) or not np.array_equal(points, expect):
            errors.append(f"{label}: points differ from the x, y[, z] columns")
    return errors


def read_vtu(path):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    pd = grid.GetPointData()
    arrays = {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}
    points = vtk_to_numpy(grid.GetPoints().GetData()).astype(float) if grid.GetPoints() else np.zeros((0, 3))
    errors = []
    if grid.GetNumberOfCells() != grid.GetNumberOfPoints():
        errors.append(f"{path}: {grid.GetNumberOfCells()} cells for {grid.GetNumberOfPoints()} points")
    return arrays, points, errors


def check_pvd(path, n, ref):
    import pyvista as pv

    reader = pv.PVDReader(path)
    errors = []
    if not reader.time_values:
        errors.append(f"{path}: no time steps")
    for t in reader.time_values:
        reader.set_active_time_value(t)
        block = reader.read()[0]
        arrays = {k: np.asarray(block.point_data[k]) for k in block.point_data.keys()}
        label = f"{path} t={t}"
        errors += compare(label, n, ref, arrays, np.asarray(block.points, dtype=float))
        if block.n_cells != block.n_points:
            errors.append(f"{label}: {block.n_cells} cells for {block.n_points} points")
    print(f"{path}: {len(reader.time_values)} time steps {reader.time_values}")
    return errors


def main():
    ref_path, files = sys.argv[1], sys.argv[2:]
    n, ref = load_csv(ref_path)
    errors = []
    for path in files:
        if path.endswith(".vtu"):
            arrays, points, errs = read_vtu(path)
            errors += errs + compare(path, n, ref, arrays, points)
        elif path.endswith(".pvd"):
            errors += check_pvd(path, n, ref)
        elif path.endswith(".npz"):
            with np.load(path) as z:
                errors += compare(path, n, ref, {k: z[k] for k in z.files})
        else:
            errors.append(f"{path}: unknown extension")
        print(f"checked {path} against {ref_path}: {n} points, {len(ref)} numeric columns")
    for e in errors:
        print("MISMATCH", e)
    sys.exit(1 if errors else 0)


if __name__ == "__main__":
    main()
