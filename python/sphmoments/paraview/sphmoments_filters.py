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

import numpy as np
from paraview.util.vtkAlgorithm import (
    VTKPythonAlgorithmBase,
    smdomain,
    smhint,
    smproperty,
    smproxy,
)
from vtkmodules.vtkCommonDataModel import vtkDataObject, vtkPointSet, vtkUnstructuredGrid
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

# The names and defaults, the panel's properties and the data handling live in the package,
# in sphmoments/paraview/plugin/: names.py, properties.py and vtk_data.py.
from sphmoments.paraview.plugin.names import (  # noqa: E402
    AUTO,
    CLASSIFY_DEFAULTS,
    DEFAULT_KERNEL,
    DEFAULT_SURFACE_METHOD,
    KERNELS,
    NONE,
    SURFACE_METHODS,
)
from sphmoments.paraview.plugin.properties import (  # noqa: E402
    classify_properties,
    documentation,
    moments_properties,
)
from sphmoments.paraview.plugin import vtk_data  # noqa: E402
from sphmoments.paraview.plugin.vtk_data import SPHFilterError  # noqa: E402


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
        inp = vtk_data.as_point_set(vtkDataObject.GetData(inInfo[0]), "Input")
        out = vtkPointSet.GetData(outInfo)
        boundary = None
        if inInfo[1].GetNumberOfInformationObjects() > 0:
            boundary = vtk_data.as_point_set(vtkDataObject.GetData(inInfo[1]), "Boundary")
        out.ShallowCopy(inp)
        columns, rows = self.compute(inp, boundary)
        n = inp.GetNumberOfPoints()
        pd = out.GetPointData()
        for name, values in columns.items():
            pd.AddArray(vtk_data.to_vtk(name, values, rows, n))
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
        pos, vol = vtk_data.particles(inp, o, dim, "Input")
        hs = vtk_data.smoothing_lengths(inp, o, "Input") if n else None
        tag = vtk_data.tag_rows(inp, o)
        rows = np.arange(n) if tag is None else np.flatnonzero(~tag)
        bpos = [] if tag is None else [pos[tag]]
        bvol = [] if tag is None else [vol[tag]]
        bhs = [] if tag is None or hs is None else [hs[tag]]
        if boundary is not None and boundary.GetNumberOfPoints() > 0:
            p, v = vtk_data.particles(boundary, o, dim, "Boundary")
            bpos.append(p)
            bvol.append(v)
            if hs is not None:
                bhs.append(vtk_data.smoothing_lengths(boundary, o, "Boundary"))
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
        periodic = vtk_data.periodic(o, dim)
        if periodic:
            kw["periodic"] = ",".join(a for a, _, _ in periodic)
            kw["domain"] = [(lo, hi) for _, lo, hi in periodic]
        result = self.call(
            np.ascontiguousarray(pos[rows]), np.ascontiguousarray(vol[rows]), kw, o
        )
        return vtk_data.columns(result), rows


@smproxy.filter(name="SPHMomentsFilter", label="SPH Moments")
@smhint.xml('<ShowInMenu category="sphmoments"/>')
@smproperty.input(name="Boundary", port_index=1)
@smhint.xml("<Optional/>")
@documentation(
    "Optional boundary (wall) particles: they complete the kernel supports of the input's "
    "particles and take part in M_a, but get no arrays of their own."
)
@smdomain.datatype(dataTypes=["vtkPointSet", "vtkCompositeDataSet"], composite_data_supported=True)
@smproperty.input(name="Input", port_index=0)
@smdomain.datatype(dataTypes=["vtkPointSet", "vtkCompositeDataSet"], composite_data_supported=True)
@moments_properties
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
@documentation(
    "Optional boundary (wall) particles: they complete the kernel supports of the input's "
    "particles and take part in M_a, but are not classified."
)
@smdomain.datatype(dataTypes=["vtkPointSet", "vtkCompositeDataSet"], composite_data_supported=True)
@smproperty.input(name="Input", port_index=0)
@smdomain.datatype(dataTypes=["vtkPointSet", "vtkCompositeDataSet"], composite_data_supported=True)
@classify_properties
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
