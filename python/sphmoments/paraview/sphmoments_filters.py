"""ParaView plugin: the "SPH Moments" and "SPH Classify" filters of sphmoments.

Load this file in ParaView (Tools > Manage Plugins > Load New, or a directory holding it on
PV_PLUGIN_PATH, or ``LoadPlugin(path, ns=globals())`` in pvpython). The filters take any point
data set (vtkPolyData, vtkUnstructuredGrid, any vtkPointSet) whose points are the particles and
add, as point arrays, the moments diagnostics of ``sphmoments moments`` (``n_h``, ``sum_r``,
``det_err``, ``lambda_min``, ``m00`` ... ``m{d}{d}`` and, with Cheap, ``det_err_con``) and, for
SPH Classify, the criterion's flags and scores of ``sphmoments classify`` (``free_surface``,
``low_resolution``, ``nonuniform``, ``refine``, ``coarsen``, ``surface_score``, ...), under the
same names as the command line's CSV columns. The computation is done by the ``sphmoments``
Python package, which must be importable by ParaView's Python (see docs/paraview.md).

The output has the input's points, cells and arrays (a multiblock input is first merged into one
unstructured grid, keeping the point arrays every block has, as Merge Blocks does). Rows that the Boundary Tag Array marks as
boundary particles complete the kernel supports of the others, like the particles of the
Boundary input, and get NaN diagnostics and 0 flags (as the solver's snapshots do for walls).
"""

import inspect
from xml.sax.saxutils import escape, quoteattr

import numpy as np
from paraview.util.vtkAlgorithm import (
    VTKPythonAlgorithmBase,
    smdomain,
    smhint,
    smproperty,
    smproxy,
)
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkDataObject, vtkPointSet, vtkUnstructuredGrid
from vtkmodules.vtkFiltersCore import vtkAppendFilter
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm



def _package():
    try:
        import sphmoments
    except ImportError as e:
        raise ImportError(
            "the SPH Moments / SPH Classify filters need the sphmoments Python package in "
            "ParaView's Python (put its directory on PYTHONPATH; see docs/paraview.md): %s" % e
        ) from e
    return sphmoments


sphmoments = _package()

paraview_plugin_name = "sphmoments"
paraview_plugin_version = sphmoments.__version__

# The library's names and defaults, from the package (so they cannot drift from the command
# line's): kernels, surface methods and the criterion's thresholds. Positions and volumes are
# chosen by the package too (`_particles`).
KERNELS = tuple(sphmoments.KERNELS)
SURFACE_METHODS = tuple(sphmoments.SURFACE_METHODS)
CLASSIFY_DEFAULTS = dict(sphmoments.CLASSIFY_DEFAULTS)
# the panel's first choices: the package's defaults
DEFAULT_KERNEL = KERNELS.index(inspect.signature(sphmoments.moments).parameters["kernel"].default)
DEFAULT_SURFACE_METHOD = SURFACE_METHODS.index(
    inspect.signature(sphmoments.classify).parameters["surface_method"].default
)

AUTO = "(auto)"
NONE = "None"

# ---------------------------------------------------------------------------------------------
# Property declarations. ParaView orders a Python proxy's properties by method name, so the
# setters are named P01..., P02..., in the order they appear in the panel.


def _doc(text):
    return smdomain.xml("<Documentation>%s</Documentation>" % escape(text))


def _enum(entries):
    rows = "".join(
        "<Entry value=%s text=%s/>" % (quoteattr(str(v)), quoteattr(t)) for v, t in entries
    )
    return smdomain.xml('<EnumerationDomain name="enum">%s</EnumerationDomain>' % rows)


def _array_list(none_string, input_name="Input"):
    return smdomain.xml(
        '<ArrayListDomain name="array_list" attribute_type="Scalars" none_string=%s>'
        '<RequiredProperties><Property name=%s function="Input"/></RequiredProperties>'
        "</ArrayListDomain>" % (quoteattr(none_string), quoteattr(input_name))
    )


def _setter(command, key, convert):
    def setter(self, *values):
        value = convert(*values)
        if self._options.get(key) != value:
            self._options[key] = value
            self.Modified()

    setter.__name__ = command
    return setter


class _Props:
    """Collects the decorated setters of one filter class, in panel order."""

    def __init__(self):
        self.methods = {}

    def _add(self, name, key, convert, decorators):
        command = "P%02dSet%s" % (len(self.methods) + 1, name)
        f = _setter(command, key, convert)
        for d in reversed(decorators):
            f = d(f)
        self.methods[command] = f

    def integer(self, name, label, key, default, doc, domain=None, advanced=False):
        decorators = [
            smproperty.intvector(
                name=name,
                label=label,
                command="P%02dSet%s" % (len(self.methods) + 1, name),
                number_of_elements=1,
                default_values=default,
                panel_visibility="advanced" if advanced else None,
            )
        ]
        if domain is not None:
            decorators.append(domain)
        decorators.append(_doc(doc))
        self._add(name, key, int, decorators)

    def boolean(self, name, label, key, default, doc, advanced=False):
        self.integer(
            name, label, key, int(default), doc, smdomain.xml('<BooleanDomain name="bool"/>'),
            advanced,
        )

    def double(self, name, label, key, default, doc, advanced=False, n=1):
        decorators = [
            smproperty.doublevector(
                name=name,
                label=label,
                command="P%02dSet%s" % (len(self.methods) + 1, name),
                number_of_elements=n,
                default_values=default,
                panel_visibility="advanced" if advanced else None,
            ),
            _doc(doc),
        ]
        convert = float if n == 1 else (lambda *v: tuple(float(x) for x in v))
        self._add(name, key, convert, decorators)

    def string(self, name, label, key, default, doc, domain=None, advanced=False):
        decorators = [
            smproperty.stringvector(
                name=name,
                label=label,
                command="P%02dSet%s" % (len(self.methods) + 1, name),
                number_of_elements=1,
                default_values=default,
                panel_visibility="advanced" if advanced else None,
            )
        ]
        if domain is not None:
            decorators.append(domain)
        decorators.append(_doc(doc))
        self._add(name, key, str, decorators)


def _shared_properties(p):
    p.integer(
        "Dimension", "Dimension", "dimension", 2,
        "Spatial dimension: 2 (the points' x, y; or x, z when every y is 0 and some z is not, "
        "as the command line reads 2D DualSPHysics output) or 3 (x, y, z).",
        _enum([(2, "2"), (3, "3")]),
    )
    p.integer(
        "Kernel", "Kernel", "kernel", DEFAULT_KERNEL,
        "Kernel shape (sphmoments kernels lists α_d and c_K of each).",
        _enum(list(enumerate(KERNELS))),
    )
    p.double(
        "SupportRadius", "Support Radius", "h", 0.0,
        "Kernel support radius h in the length unit of the points (W = 0 for r >= h; codes "
        "with support k·h_s pass h = k·h_s). Ignored when a Smoothing Length Array is chosen.",
    )
    p.string(
        "SmoothingLengthArray", "Smoothing Length Array", "smoothing_length_array", NONE,
        "Point array holding a smoothing length h_s per particle (length): the support radius "
        "of particle a is h_a = F·h_s,a (F: Support Factor) and every pair uses "
        "(h_a + h_b)/2. The Boundary input needs the same array.",
        _array_list(NONE),
    )
    p.double(
        "SupportFactor", "Support Factor", "support_factor", 0.0,
        "F = support radius / smoothing length (dimensionless; 2 for the cubic spline and "
        "Wendland kernels of DualSPHysics, pysph and SPHinXsys, 3 for pysph's quintic spline "
        "and Gaussian, 1 when the array is the support radius itself). Required with a "
        "Smoothing Length Array.",
    )
    p.string(
        "VolumeArray", "Volume Array", "volume_array", AUTO,
        "Point array holding the particle volume V (length^dim). (auto): an array named "
        "volume, vol or VolumetricMeasure (any case), else Mass Array / Density Array.",
        _array_list(AUTO),
    )
    p.string(
        "MassArray", "Mass Array", "mass_array", AUTO,
        "Point array holding the particle mass m; V = m/ρ. (auto): mass, Mass or m.",
        _array_list(AUTO),
    )
    p.string(
        "DensityArray", "Density Array", "density_array", AUTO,
        "Point array holding the density ρ (mass/length^dim). (auto): density, rho, Rhop or "
        "dens (any case).",
        _array_list(AUTO),
    )
    p.double(
        "Volume", "Volume", "volume", 0.0,
        "Volume V (length^dim) of every particle, used only when the data has no volume (or "
        "mass and density) array; 0: none.",
    )
    p.string(
        "BoundaryTagArray", "Boundary Tag Array", "tag_array", NONE,
        "Point array marking boundary (wall) particles of the input: the rows whose value is "
        "one of Boundary Tag Values complete the kernel supports of the others and get NaN "
        "diagnostics and 0 flags.",
        _array_list(NONE),
    )
    p.string(
        "BoundaryTagValues", "Boundary Tag Values", "tag_values", "1",
        "Comma-separated values of the Boundary Tag Array that mark boundary particles (e.g. "
        "1, or 0,1; compared as numbers).",
    )
    p.string(
        "PeriodicAxes", "Periodic Axes", "periodic_axes", "none",
        "Comma-separated periodic axes (x, y, z), e.g. x or x,y; empty: none. Particles within "
        "h of one end of the Periodic Domain are neighbours of those at the other end. none: no "
        "periodic axis.",
        advanced=True,
    )
    p.double(
        "PeriodicDomain", "Periodic Domain", "periodic_domain", [0.0] * 6,
        "xmin xmax ymin ymax zmin zmax (length) of the periodic domain; only the ranges of the "
        "Periodic Axes are used, and every particle must lie inside them.",
        advanced=True,
        n=6,
    )
    p.boolean(
        "Force", "Force", "force", 0,
        "Run even when h gives far more neighbours than SPH uses (more than 10^3 per particle "
        "in 2D, 10^4 in 3D: usually h or the points in the wrong unit).",
        advanced=True,
    )


def _moments_properties(cls):
    p = _Props()
    _shared_properties(p)
    p.boolean(
        "Cheap", "Cheap", "cheap", 0,
        "Also compute det_err_con of the cheap matrix M_con (∇W ≈ −(c_K/h²) r W, the "
        "paper's Eq. 13).",
    )
    for name, f in p.methods.items():
        setattr(cls, name, f)
    return cls


def _classify_properties(cls):
    p = _Props()
    _shared_properties(p)
    p.integer(
        "SurfaceMethod", "Surface Method", "surface_method", DEFAULT_SURFACE_METHOD,
        "Free-surface detector: paper (diagonal of the first-order block against its median), "
        "marrone (Marrone et al. 2010, λ_min and scan region) or both (surface where both "
        "agree; both sets of columns are written).",
        _enum(list(enumerate(SURFACE_METHODS))),
    )
    p.double(
        "SurfaceDrop", "Surface Drop", "surface_drop", CLASSIFY_DEFAULTS["surface_drop"],
        "Paper's method: surface when min_i M[1+i][1+i] < (1 − drop)·median (dimensionless).",
        advanced=True,
    )
    p.double(
        "LambdaCandidate", "Lambda Candidate", "lambda_candidate",
        CLASSIFY_DEFAULTS["lambda_candidate"],
        "Marrone: candidate threshold on λ_min (dimensionless; the published value is 0.75).",
        advanced=True,
    )
    p.double(
        "LambdaIsolated", "Lambda Isolated", "lambda_isolated",
        CLASSIFY_DEFAULTS["lambda_isolated"],
        "Marrone: λ_min at or below which a particle is surface without the scan test.",
        advanced=True,
    )
    p.double(
        "ResolutionDrop", "Resolution Drop", "resolution_drop",
        CLASSIFY_DEFAULTS["resolution_drop"],
        "Low resolution when the truncation-corrected neighbour ratio is below 1 − drop.",
        advanced=True,
    )
    p.double(
        "CoarsenMargin", "Coarsen Margin", "coarsen_margin", CLASSIFY_DEFAULTS["coarsen_margin"],
        "Coarsen only particles whose resolution and uniformity diagnostics stay below this "
        "fraction (0 to 1) of the distance from the bulk median to their flag's threshold.",
        advanced=True,
    )
    for name, f in p.methods.items():
        setattr(cls, name, f)
    return cls


# ---------------------------------------------------------------------------------------------
# Reading the VTK data.


class SPHFilterError(ValueError):
    """Bad filter settings or data; the message names the property to change."""


def _point_array(data, name, what):
    arr = data.GetPointData().GetArray(name)
    if arr is None:
        raise SPHFilterError(
            "%s: the data has no numeric point array `%s` (its arrays: %s)"
            % (what, name, ", ".join(_array_names(data)) or "none")
        )
    if arr.GetNumberOfComponents() != 1:
        raise SPHFilterError(
            "%s: array `%s` has %d components, expected 1" % (what, name, arr.GetNumberOfComponents())
        )
    return numpy_support.vtk_to_numpy(arr).astype(np.float64)


def _as_point_set(data, what):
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


def _array_names(data):
    pd = data.GetPointData()
    return [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]


def _table(data):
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


def _particles(data, o, dim, what):
    """Positions (n, dim) and volumes V = m/ρ, chosen by the package as the command line
    chooses them (2D: the x-y plane when every z is 0, else x-z when every y is 0; the Volume,
    Mass and Density Arrays, or the recognised names), else the Volume property."""
    if data.GetNumberOfPoints() == 0:
        return np.zeros((0, dim)), np.zeros(0)

    def chosen(key):
        return None if o[key] in (AUTO, "") else o[key]

    try:
        pos, vol = sphmoments._sphmoments.table_particles(
            _table(data), dim, chosen("volume_array"), chosen("mass_array"),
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


def _smoothing_lengths(data, o, what):
    """The Smoothing Length Array h_s per point (length), or None without one."""
    name = o["smoothing_length_array"]
    if name in (NONE, ""):
        return None
    f = o["support_factor"]
    if not (np.isfinite(f) and f > 0):
        raise SPHFilterError(
            "Support Factor must be positive with a Smoothing Length Array (got %r)" % f
        )
    return _point_array(data, name, what)


def _tag_rows(data, o):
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


def _periodic(o, dim):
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
# The filters.


class _SPHFilterBase(VTKPythonAlgorithmBase):
    """Shared pipeline code; the two filters below differ in properties and in the call."""

    _DEFAULTS = {
        "dimension": 2,
        "kernel": DEFAULT_KERNEL,
        "h": 0.0,
        "smoothing_length_array": NONE,
        "support_factor": 0.0,
        "volume_array": AUTO,
        "mass_array": AUTO,
        "density_array": AUTO,
        "volume": 0.0,
        "tag_array": NONE,
        "tag_values": "1",
        "periodic_axes": "none",
        "periodic_domain": (0.0,) * 6,
        "force": 0,
    }
    _EXTRA_DEFAULTS = {}
    _ACTIVE = "det_err"

    def __init__(self):
        VTKPythonAlgorithmBase.__init__(
            self, nInputPorts=2, nOutputPorts=1, outputType="vtkPointSet"
        )
        self._options = dict(self._DEFAULTS)
        self._options.update(self._EXTRA_DEFAULTS)

    def FillInputPortInformation(self, port, info):
        # a point set, or a multiblock of point sets (merged here, as Merge Blocks would)
        info.Set(vtkAlgorithm.INPUT_REQUIRED_DATA_TYPE(), "vtkDataObject")
        if port == 1:
            info.Set(vtkAlgorithm.INPUT_IS_OPTIONAL(), 1)
        return 1

    def RequestDataObject(self, request, inInfo, outInfo):
        inp = vtkDataObject.GetData(inInfo[0])
        if inp is None:
            return 0
        out_info = outInfo.GetInformationObject(0)
        out = out_info.Get(vtkDataObject.DATA_OBJECT())
        kind = inp.GetClassName() if inp.IsA("vtkPointSet") else "vtkUnstructuredGrid"
        if out is None or out.GetClassName() != kind:
            out = inp.NewInstance() if inp.IsA("vtkPointSet") else vtkUnstructuredGrid()
            out_info.Set(vtkDataObject.DATA_OBJECT(), out)
        return 1

    def RequestData(self, request, inInfo, outInfo):
        inp = _as_point_set(vtkDataObject.GetData(inInfo[0]), "Input")
        out = vtkPointSet.GetData(outInfo)
        boundary = None
        if inInfo[1].GetNumberOfInformationObjects() > 0:
            boundary = _as_point_set(vtkDataObject.GetData(inInfo[1]), "Boundary")
        out.ShallowCopy(inp)
        columns, rows = self.compute(inp, boundary)
        n = inp.GetNumberOfPoints()
        pd = out.GetPointData()
        for name, values in columns.items():
            pd.AddArray(_to_vtk(name, values, rows, n))
        if self._ACTIVE in columns:
            pd.SetActiveScalars(self._ACTIVE)
        return 1

    def compute(self, inp, boundary):
        """The package's columns for the input's non-boundary rows, and those rows (indices)."""
        o = self._options
        dim = o["dimension"]
        if dim not in (2, 3):
            raise SPHFilterError("Dimension must be 2 or 3, got %r" % dim)
        n = inp.GetNumberOfPoints()
        pos, vol = _particles(inp, o, dim, "Input")
        hs = _smoothing_lengths(inp, o, "Input") if n else None
        tag = _tag_rows(inp, o)
        rows = np.arange(n) if tag is None else np.flatnonzero(~tag)
        bpos = [] if tag is None else [pos[tag]]
        bvol = [] if tag is None else [vol[tag]]
        bhs = [] if tag is None or hs is None else [hs[tag]]
        if boundary is not None and boundary.GetNumberOfPoints() > 0:
            p, v = _particles(boundary, o, dim, "Boundary")
            bpos.append(p)
            bvol.append(v)
            if hs is not None:
                bhs.append(_smoothing_lengths(boundary, o, "Boundary"))
        if hs is None and not (np.isfinite(o["h"]) and o["h"] > 0):
            raise SPHFilterError(
                "set Support Radius (h > 0), or choose a Smoothing Length Array with a "
                "Support Factor"
            )
        if rows.size == 0:
            return {}, rows
        kw = {"kernel": KERNELS[o["kernel"]], "force": bool(o["force"])}
        if hs is None:
            kw["h"] = o["h"]
        else:
            kw["smoothing_length"] = np.ascontiguousarray(hs[rows])
            kw["support_factor"] = o["support_factor"]
        if bpos and sum(len(b) for b in bpos) > 0:
            kw["boundary"] = {
                "positions": np.ascontiguousarray(np.concatenate(bpos)),
                "volumes": np.ascontiguousarray(np.concatenate(bvol)),
            }
            if hs is not None:
                kw["boundary"]["smoothing_length"] = np.ascontiguousarray(np.concatenate(bhs))
        periodic = _periodic(o, dim)
        if periodic:
            kw["periodic"] = ",".join(a for a, _, _ in periodic)
            kw["domain"] = [(lo, hi) for _, lo, hi in periodic]
        result = self.call(
            np.ascontiguousarray(pos[rows]), np.ascontiguousarray(vol[rows]), kw, o
        )
        return _columns(result), rows


def _columns(result):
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


def _to_vtk(name, values, rows, n):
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


@smproxy.filter(name="SPHMomentsFilter", label="SPH Moments")
@smhint.xml('<ShowInMenu category="sphmoments"/>')
@smproperty.input(name="Boundary", port_index=1)
@smhint.xml("<Optional/>")
@_doc(
    "Optional boundary (wall) particles: they complete the kernel supports of the input's "
    "particles and take part in M_a, but get no arrays of their own."
)
@smdomain.datatype(dataTypes=["vtkPointSet", "vtkCompositeDataSet"], composite_data_supported=True)
@smproperty.input(name="Input", port_index=0)
@smdomain.datatype(dataTypes=["vtkPointSet", "vtkCompositeDataSet"], composite_data_supported=True)
@_moments_properties
class SPHMomentsFilter(_SPHFilterBase):
    """Per-particle moments matrix and diagnostics (sphmoments moments)."""

    _EXTRA_DEFAULTS = {"cheap": 0}
    _ACTIVE = "det_err"

    def call(self, positions, volumes, kw, o):
        return sphmoments.moments(positions, volumes, cheap=bool(o["cheap"]), **kw)


@smproxy.filter(name="SPHClassifyFilter", label="SPH Classify")
@smhint.xml('<ShowInMenu category="sphmoments"/>')
@smproperty.input(name="Boundary", port_index=1)
@smhint.xml("<Optional/>")
@_doc(
    "Optional boundary (wall) particles: they complete the kernel supports of the input's "
    "particles and take part in M_a, but are not classified."
)
@smdomain.datatype(dataTypes=["vtkPointSet", "vtkCompositeDataSet"], composite_data_supported=True)
@smproperty.input(name="Input", port_index=0)
@smdomain.datatype(dataTypes=["vtkPointSet", "vtkCompositeDataSet"], composite_data_supported=True)
@_classify_properties
class SPHClassifyFilter(_SPHFilterBase):
    """Moments diagnostics plus the adaptivity criterion's flags (sphmoments classify)."""

    _EXTRA_DEFAULTS = {
        "surface_method": DEFAULT_SURFACE_METHOD,
        "surface_drop": CLASSIFY_DEFAULTS["surface_drop"],
        "lambda_candidate": CLASSIFY_DEFAULTS["lambda_candidate"],
        "lambda_isolated": CLASSIFY_DEFAULTS["lambda_isolated"],
        "resolution_drop": CLASSIFY_DEFAULTS["resolution_drop"],
        "coarsen_margin": CLASSIFY_DEFAULTS["coarsen_margin"],
    }
    _ACTIVE = "refine"

    def call(self, positions, volumes, kw, o):
        return sphmoments.classify(
            positions,
            volumes,
            surface_method=SURFACE_METHODS[o["surface_method"]],
            surface_drop=o["surface_drop"],
            lambda_candidate=o["lambda_candidate"],
            lambda_isolated=o["lambda_isolated"],
            resolution_drop=o["resolution_drop"],
            coarsen_margin=o["coarsen_margin"],
            **kw,
        )
