"""The ParaView filters' data: reading particles from VTK point sets (points, volume, mass,
density, smoothing length and tag arrays, multiblocks merged) and writing the package's result
columns back as point arrays.

Imported by the plugin file (sphmoments_filters.py) inside ParaView; needs VTK's Python modules.
"""

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid
from vtkmodules.vtkFiltersCore import vtkAppendFilter

import sphmoments

from .names import AUTO, NONE

# ---------------------------------------------------------------------------------------------
# Reading the VTK data.


class SPHFilterError(ValueError):
    """Bad filter settings or data; the message names the property to change."""


def point_array(data, name, what):
    arr = data.GetPointData().GetArray(name)
    if arr is None:
        raise SPHFilterError(
            "%s: the data has no numeric point array `%s` (its arrays: %s)"
            % (what, name, ", ".join(array_names(data)) or "none")
        )
    if arr.GetNumberOfComponents() != 1:
        raise SPHFilterError(
            "%s: array `%s` has %d components, expected 1" % (what, name, arr.GetNumberOfComponents())
        )
    return numpy_support.vtk_to_numpy(arr).astype(np.float64)


def as_point_set(data, what):
    """A point set as it is; the point-set blocks of a multiblock (or any composite data set)
    appended into one unstructured grid, keeping the point arrays all blocks have."""
    if data is None or data.IsA("vtkPointSet"):
        return data
    if not data.IsA("vtkCompositeDataSet"):
        raise SPHFilterError("%s: a %s is not a point set" % (what, data.GetClassName()))
    append = vtkAppendFilter()
    append.MergePointsOff()
    it = data.NewIterator()
    it.InitTraversal()
    blocks = 0
    while not it.IsDoneWithTraversal():
        leaf = it.GetCurrentDataObject()
        if leaf is not None and leaf.IsA("vtkPointSet") and leaf.GetNumberOfPoints() > 0:
            append.AddInputData(leaf)
            blocks += 1
        it.GoToNextItem()
    if blocks == 0:
        raise SPHFilterError("%s: the multiblock data set has no block with points" % what)
    append.Update()
    merged = vtkUnstructuredGrid()
    merged.ShallowCopy(append.GetOutput())
    return merged


def array_names(data):
    pd = data.GetPointData()
    return [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]


def table(data):
    """The points as columns x, y, z and every one-component numeric point array (but those
    named x, y or z), as float64: a table for the package."""
    p = numpy_support.vtk_to_numpy(data.GetPoints().GetData()).astype(np.float64)
    table = {"x": p[:, 0], "y": p[:, 1], "z": p[:, 2]}
    pd = data.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        a = pd.GetArray(i)  # None for arrays that are not numeric
        if a is None or a.GetNumberOfComponents() != 1 or a.GetName() in (None, "x", "y", "z"):
            continue
        table[a.GetName()] = numpy_support.vtk_to_numpy(a).astype(np.float64)
    return table


def particles(data, o, dim, what):
    """Positions (n, dim) and volumes V = m/ρ, chosen by the package as the command line
    chooses them (2D: the x-y plane when every z is 0, else x-z when every y is 0; the Volume,
    Mass and Density Arrays, or the recognised names), else the Volume property."""
    if data.GetNumberOfPoints() == 0:
        return np.zeros((0, dim)), np.zeros(0)

    def chosen(key):
        return None if o[key] in (AUTO, "") else o[key]

    try:
        pos, vol = sphmoments._sphmoments.table_particles(
            table(data), dim, chosen("volume_array"), chosen("mass_array"),
            chosen("density_array"),
        )
    except ValueError as e:
        raise SPHFilterError(
            "%s: %s (see Dimension, Volume Array, Mass Array, Density Array)" % (what, e)
        ) from None
    if vol is None:
        if not (o["volume"] > 0 and np.isfinite(o["volume"])):
            raise SPHFilterError(
                "%s: no volume (or mass and density) array; set Volume, or choose Volume Array "
                "or Mass Array and Density Array" % what
            )
        vol = np.full(len(pos), o["volume"])
    return np.ascontiguousarray(pos), vol


def smoothing_lengths(data, o, what):
    """The Smoothing Length Array h_s per point (length), or None without one."""
    name = o["smoothing_length_array"]
    if name in (NONE, ""):
        return None
    f = o["support_factor"]
    if not (np.isfinite(f) and f > 0):
        raise SPHFilterError(
            "Support Factor must be positive with a Smoothing Length Array (got %r)" % f
        )
    return point_array(data, name, what)


def tag_rows(data, o):
    """Boolean mask of the input's boundary rows (Boundary Tag Array), or None."""
    name = o["tag_array"]
    if name in (NONE, ""):
        return None
    values = []
    for v in o["tag_values"].split(","):
        try:
            values.append(float(v.strip()))
        except ValueError:
            raise SPHFilterError("Boundary Tag Values must be numbers, got `%s`" % v) from None
    if not values:
        raise SPHFilterError("Boundary Tag Values is empty")
    arr = data.GetPointData().GetArray(name)
    if arr is None or arr.GetNumberOfComponents() != 1:
        raise SPHFilterError(
            "Boundary Tag Array: no one-component numeric point array `%s`" % name
        )
    tag = numpy_support.vtk_to_numpy(arr).astype(np.float64)
    return np.isin(tag, values)


def periodic(o, dim):
    axes = [a.strip() for a in o["periodic_axes"].split(",")]
    axes = [a for a in axes if a and a.lower() != "none"]
    if not axes:
        return None
    names = "xyz"[:dim]
    out = []
    for a in axes:
        if a not in names:
            raise SPHFilterError(
                "Periodic Axes: `%s` is not an axis of %dD data (%s)" % (a, dim, ", ".join(names))
            )
        k = names.index(a)
        lo, hi = o["periodic_domain"][2 * k], o["periodic_domain"][2 * k + 1]
        out.append((a, lo, hi))
    return out


# ---------------------------------------------------------------------------------------------
# Writing the result.


def columns(result):
    """The package's result as {CSV column name: 1-D array}, without id and coordinates."""
    out = {}
    for name, values in result.items():
        if name in ("id", "x", "y", "z"):
            continue
        a = np.asarray(values)
        if a.ndim == 3:  # `matrix` (n, d+1, d+1): the m{i}{j} columns hold the same entries
            if "m00" in result:
                continue
            for i in range(a.shape[1]):
                for j in range(a.shape[2]):
                    out["m%d%d" % (i, j)] = a[:, i, j]
            continue
        out[name] = a
    return out


def to_vtk(name, values, rows, n):
    """A point array of length n: `values` on `rows`, NaN (floats) or 0 (counts, flags) elsewhere."""
    v = np.asarray(values)
    if v.dtype.kind in "biu":
        full = np.zeros(n, dtype=np.uint32)
        full[rows] = v
    else:
        full = np.full(n, np.nan)
        full[rows] = v
    arr = numpy_support.numpy_to_vtk(full, deep=1)
    arr.SetName(name)
    return arr
