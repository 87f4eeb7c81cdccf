"""The SPH Moments and SPH Classify ParaView filters against the sphmoments command line.

Run with ParaView's Python, headless:

    QT_QPA_PLATFORM=offscreen pvpython test_filters.py SNAPSHOT.vtu WORKDIR

SNAPSHOT.vtu is a 2D snapshot of `sphmoments run` (fluid and walls in one file, the array
`wall` = 1 on walls, `mass` and `density`, `support_radius`); WORKDIR receives the command
line's outputs. The command line is $SPHMOMENTS_BIN (default: `sphmoments` on PATH); the
sphmoments package and, for Debian's ParaView 5.11, the sitecustomize.py workaround must be on
PYTHONPATH (ci.sh sets both up).

Every array the command line writes must equal the filter's array exactly (bit for bit, NaN
only where the command line has none: on wall rows): both call the same library on the same
float64 values, so any difference is a bug, not round-off.
"""

import os
import subprocess
import sys

import numpy as np
from paraview import servermanager
from paraview.simple import (
    LoadPlugin,
    PVTrivialProducer,
    Threshold,
    XMLUnstructuredGridReader,
)
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

HERE = os.path.dirname(os.path.abspath(__file__))
PLUGIN = os.path.join(HERE, "..", "sphmoments", "paraview", "sphmoments_filters.py")
BIN = os.environ.get("SPHMOMENTS_BIN", "sphmoments")

COMPUTED = {"n_h", "sum_r", "det_err", "lambda_min", "det_err_con"} | {
    "m%d%d" % (i, j) for i in range(4) for j in range(4)
} | {"free_surface", "low_resolution", "nonuniform", "refine", "coarsen", "surface_score",
     "low_resolution_score", "nonuniform_score", "free_surface_paper", "free_surface_marrone",
     "surface_score_paper", "surface_score_marrone"}
INPUT_ONLY = set()
FAILURES = []
CHECKS = [0]


def check(cond, message):
    CHECKS[0] += 1
    if not cond:
        FAILURES.append(message)
        print("FAIL:", message, flush=True)


def cli(*args):
    cmd = [BIN, *args]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd), r.returncode, r.stderr))
    return r


def load_npz(path):
    with np.load(path) as z:
        return {k: z[k] for k in z.files}


def arrays(proxy):
    """The filter's output: {name: numpy array}, its dataset class name."""
    proxy.UpdatePipeline()
    data = servermanager.Fetch(proxy)
    pd = data.GetPointData()
    out = {}
    for i in range(pd.GetNumberOfArrays()):
        a = pd.GetArray(i)
        if a is not None:
            out[a.GetName()] = numpy_support.vtk_to_numpy(a).copy()
    return out, data.GetClassName()


def same(a, b):
    """Bitwise equality of float arrays (NaN equal to NaN), plain equality of integers."""
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape:
        return False
    if a.dtype.kind == "f" or b.dtype.kind == "f":
        a64, b64 = a.astype(np.float64), b.astype(np.float64)
        return bool(np.all((a64 == b64) | (np.isnan(a64) & np.isnan(b64))))
    return bool(np.array_equal(a, b))


def compare(label, got, expected, rows, n, skip=("id", "x", "y", "z"), carried=()):
    """Every command-line column equals the filter's array on `rows`; the computed ones (not
    in `carried`, the input's arrays that both carry through) are NaN/0 elsewhere."""
    other = np.setdiff1d(np.arange(n), rows)
    names = [k for k in expected if k not in skip]
    for name in names:
        if name not in got:
            check(False, "%s: the filter has no array `%s`" % (label, name))
            continue
        g = got[name]
        check(len(g) == n, "%s: `%s` has %d values, expected %d" % (label, name, len(g), n))
        if len(g) != n:
            continue
        ok = same(g[rows], expected[name])
        if not ok:
            d = np.nanmax(np.abs(g[rows].astype(float) - expected[name].astype(float)))
            check(False, "%s: `%s` differs from the command line (max |diff| %g)" % (label, name, d))
        else:
            check(True, "")
        if other.size and name not in carried:
            fill = g[other]
            expect_fill = np.isnan(fill).all() if g.dtype.kind == "f" else (fill == 0).all()
            check(expect_fill, "%s: `%s` is not NaN/0 on the boundary rows" % (label, name))
        if g.dtype.kind != "f":
            check(
                g.dtype == np.uint32,
                "%s: `%s` is %s, expected uint32 (as the command line's .vtu)" % (label, name, g.dtype),
            )
    print("%s: %d arrays equal to the command line (%d of them computed)"
          % (label, len(names), len([k for k in names if k not in carried])), flush=True)
    return names


def polydata_from_vtu(path):
    """A vtkPolyData (points + vertex cells + point arrays) with the points of a .vtu."""
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    ug = r.GetOutput()
    pts = vtkPoints()
    pts.SetDataType(ug.GetPoints().GetDataType())  # DeepCopy into float32 points would round
    pts.DeepCopy(ug.GetPoints())
    pd = vtkPolyData()
    pd.SetPoints(pts)
    verts = vtkCellArray()
    for i in range(ug.GetNumberOfPoints()):
        verts.InsertNextCell(1)
        verts.InsertCellPoint(i)
    pd.SetVerts(verts)
    pd.GetPointData().DeepCopy(ug.GetPointData())
    return pd


def multiblock_and_names(water, walls, h, common, exp_c, nf, n, carried):
    """7. a multiblock input (a fluid block and a wall block) needs no Merge Blocks: the
    blocks are appended in order, so the rows and the sums are those of the tag-array run;
    8. the plugin's version and choices come from the package."""
    from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet

    SPHClassify = globals()["SPHClassify"]

    mb = vtkMultiBlockDataSet()
    mb.SetNumberOfBlocks(2)
    mb.SetBlock(0, servermanager.Fetch(water))
    mb.SetBlock(1, servermanager.Fetch(walls))
    prod_mb = PVTrivialProducer()
    prod_mb.GetClientSideObject().SetOutput(mb)
    cmb = SPHClassify(Input=prod_mb, SupportRadius=h, **common)
    got_mb, cls_mb = arrays(cmb)
    check(cls_mb == "vtkUnstructuredGrid", "SPH Classify on a multiblock gives %s" % cls_mb)
    compare("classify (multiblock)", got_mb, exp_c, np.arange(nf), n, carried=carried)

    # 8. the plugin's version and choices come from the package
    import sphmoments
    import sphmoments_filters as sf

    check(sf.paraview_plugin_version == sphmoments.__version__, "plugin version %r" % sf.paraview_plugin_version)
    check(list(sf.KERNELS) == sphmoments.kernels()["kernel"], "the plugin's kernels are the package's")
    check(sf.SPHClassifyFilter._EXTRA_DEFAULTS["surface_drop"] == sphmoments.CLASSIFY_DEFAULTS["surface_drop"],
          "the plugin's Surface Drop default is the package's")


def main():
    snapshot, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    os.makedirs(work, exist_ok=True)
    LoadPlugin(PLUGIN, ns=globals())
    SPHMoments, SPHClassify = globals()["SPHMoments"], globals()["SPHClassify"]

    reader = XMLUnstructuredGridReader(FileName=[snapshot])
    reader.UpdatePipeline()
    raw = servermanager.Fetch(reader)
    n = raw.GetNumberOfPoints()
    wall = numpy_support.vtk_to_numpy(raw.GetPointData().GetArray("wall"))
    fluid = np.flatnonzero(wall == 0)
    support = numpy_support.vtk_to_numpy(raw.GetPointData().GetArray("support_radius"))
    h = float(support[0])
    print("snapshot: %d particles (%d fluid, %d wall), h = %r" % (n, fluid.size, n - fluid.size, h))
    check(np.all(support == h), "the snapshot has one support radius")
    # the snapshot's arrays that the filters do not compute (kept on every row)
    global INPUT_ONLY
    pd = raw.GetPointData()
    INPUT_ONLY = {pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())} - COMPUTED

    common = dict(Dimension=2, Kernel="wendland-c2", BoundaryTagArray="wall", BoundaryTagValues="1")
    hx = repr(h)

    # 1. SPH Moments, tag array, --cheap
    m = SPHMoments(Input=reader, SupportRadius=h, Cheap=1, **common)
    got, cls = arrays(m)
    check(cls == "vtkUnstructuredGrid", "SPH Moments on a .vtu gives %s" % cls)
    cli("moments", "-i", snapshot, "--dim", "2", "--kernel", "wendland-c2", "--h", hx,
        "--boundary-where", "wall=1", "--cheap", "-o", os.path.join(work, "moments.npz"))
    exp = load_npz(os.path.join(work, "moments.npz"))
    carried = INPUT_ONLY
    names = compare("moments (tag array)", got, exp, fluid, n, carried=carried)
    want = ["n_h", "sum_r", "det_err", "lambda_min"] + ["m%d%d" % (i, j) for i in range(3) for j in range(3)] + ["det_err_con"]
    check(all(w in names for w in want), "moments: the command line wrote %s" % names)
    for k in ("pressure", "vx", "wall"):  # the input's arrays are kept
        check(k in got, "moments: the input array `%s` is kept" % k)

    # 2. SPH Classify, tag array, paper's method
    c = SPHClassify(Input=reader, SupportRadius=h, **common)
    got_c, _ = arrays(c)
    cli("classify", "-i", snapshot, "--dim", "2", "--kernel", "wendland-c2", "--h", hx,
        "--boundary-where", "wall=1", "-o", os.path.join(work, "classify.npz"))
    exp_c = load_npz(os.path.join(work, "classify.npz"))
    names = compare("classify (tag array)", got_c, exp_c, fluid, n, carried=carried)
    for w in ("free_surface", "low_resolution", "nonuniform", "refine", "coarsen",
              "surface_score", "low_resolution_score", "nonuniform_score"):
        check(w in names, "classify: column `%s` compared" % w)
    nsurf = int(got_c["free_surface"][fluid].sum())
    check(0 < nsurf < fluid.size // 2, "classify: %d surface particles of %d" % (nsurf, fluid.size))
    print("classify: %d free_surface, %d refine, %d coarsen of %d fluid" % (
        nsurf, got_c["refine"][fluid].sum(), got_c["coarsen"][fluid].sum(), fluid.size))

    # 3. SPH Classify with the walls as the second input (Threshold keeps the point order):
    # the same arrays as with the tag array
    walls = Threshold(Input=reader, Scalars=["POINTS", "wall"], LowerThreshold=0.5, UpperThreshold=1.5)
    water = Threshold(Input=reader, Scalars=["POINTS", "wall"], LowerThreshold=-0.5, UpperThreshold=0.5)
    c2 = SPHClassify(Input=water, Boundary=walls, SupportRadius=h, Dimension=2)
    got_c2, _ = arrays(c2)
    nf = fluid.size
    check(len(got_c2["det_err"]) == nf, "two inputs: %d output points" % len(got_c2["det_err"]))
    compare("classify (second input)", got_c2, exp_c, np.arange(nf), nf, carried=carried)

    # 4. Smoothing-length array + support factor, Marrone and both surface methods
    c3 = SPHClassify(Input=reader, SmoothingLengthArray="support_radius", SupportFactor=1.0,
                     SurfaceMethod="both", **common)
    got_c3, _ = arrays(c3)
    cli("classify", "-i", snapshot, "--dim", "2", "--smoothing-length-from", "support_radius",
        "--support-factor", "1", "--boundary-where", "wall=1", "--surface-method", "both",
        "-o", os.path.join(work, "classify_both.npz"))
    exp_c3 = load_npz(os.path.join(work, "classify_both.npz"))
    names = compare("classify (h_s array, both methods)", got_c3, exp_c3, fluid, n,
                    carried=carried)
    check("free_surface_marrone" in names, "classify both: free_surface_marrone compared")

    # non-default thresholds and kernel
    c4 = SPHClassify(Input=reader, SupportRadius=h, Dimension=2, Kernel="quintic-spline",
                     BoundaryTagArray="wall", SurfaceMethod="marrone", LambdaCandidate=0.75,
                     ResolutionDrop=0.4, CoarsenMargin=0.3)
    got_c4, _ = arrays(c4)
    cli("classify", "-i", snapshot, "--dim", "2", "--kernel", "quintic-spline", "--h", hx,
        "--boundary-where", "wall=1", "--surface-method", "marrone", "--lambda-candidate", "0.75",
        "--resolution-drop", "0.4", "--coarsen-margin", "0.3",
        "-o", os.path.join(work, "classify_marrone.npz"))
    compare("classify (marrone, quintic)", got_c4, load_npz(os.path.join(work, "classify_marrone.npz")), fluid, n,
            carried=carried)

    # 5. 3D, vtkPolyData input, recognised `volume` array, no boundary
    g3 = os.path.join(work, "jittered3d.vtu")
    cli("generate", "jittered", "--dim", "3", "--dx", "0.1", "--extent", "1,1,0.6", "--seed", "7",
        "-o", g3)
    prod = PVTrivialProducer()
    prod.GetClientSideObject().SetOutput(polydata_from_vtu(g3))
    m3 = SPHMoments(Input=prod, Dimension=3, Kernel="cubic-spline", SupportRadius=0.3)
    got3, cls3 = arrays(m3)
    check(cls3 == "vtkPolyData", "SPH Moments on a vtkPolyData gives %s" % cls3)
    cli("moments", "-i", g3, "--dim", "3", "--kernel", "cubic-spline", "--h", "0.3",
        "-o", os.path.join(work, "moments3d.npz"))
    exp3 = load_npz(os.path.join(work, "moments3d.npz"))
    n3 = len(exp3["det_err"])
    names = compare("moments 3D (polydata)", got3, exp3, np.arange(n3), n3,
                    skip=("id", "x", "y", "z", "spacing", "boundary_distance"))
    check("m33" in names, "moments 3D: the 4x4 matrix is compared")

    # 6. a time series (.pvd): the filter follows the time steps
    pvd = os.path.join(os.path.dirname(snapshot), "snapshots.pvd")
    if os.path.exists(pvd):
        from paraview.simple import PVDReader

        series = PVDReader(FileName=pvd)
        times = list(series.TimestepValues)
        check(len(times) >= 2, "the .pvd has %d time steps" % len(times))
        ms = SPHMoments(Input=series, SupportRadius=h, **common)
        first = None
        for k, t in enumerate(times):
            ms.UpdatePipeline(t)
            d = servermanager.Fetch(ms)
            det = numpy_support.vtk_to_numpy(d.GetPointData().GetArray("det_err")).copy()
            if first is None:
                first = det
            name = os.path.join(os.path.dirname(snapshot), "snapshot_%04d.vtu" % k)
            if k == len(times) - 1 and os.path.exists(name):
                cli("moments", "-i", name, "--dim", "2", "--h", hx, "--boundary-where", "wall=1",
                    "-o", os.path.join(work, "moments_last.npz"))
                last = load_npz(os.path.join(work, "moments_last.npz"))["det_err"]
                wl = numpy_support.vtk_to_numpy(d.GetPointData().GetArray("wall"))
                check(same(det[wl == 0], last), "time series: det_err at t = %g equals the command line" % t)
        check(not same(first, det), "time series: det_err changes between the time steps")
        print("time series: %d steps" % len(times))

    multiblock_and_names(water, walls, h, common, exp_c, nf, n, carried)
    import sphmoments_filters as sf

    # 9. errors name the property to change (the algorithm called directly)
    def error_of(**options):
        f = sf.SPHMomentsFilter()
        f._options.update(options)
        try:
            f.compute(raw, None)
        except Exception as e:  # noqa: BLE001
            return str(e)
        return ""

    check("Support Radius" in error_of(), "no h: the error names Support Radius")
    check("Support Factor" in error_of(smoothing_length_array="support_radius"),
          "no support factor: the error names Support Factor")
    check("Density Array" in error_of(h=h, mass_array="mass", density_array="nonexistent")
          or "nonexistent" in error_of(h=h, mass_array="mass", density_array="nonexistent"),
          "a missing density array is named")
    check("numbers" in error_of(h=h, tag_array="wall", tag_values="fluid"),
          "non-numeric tag values are refused")
    big = error_of(h=h * 100)
    check("force" in big.lower(), "an h in the wrong unit stops without Force: %r" % big[:120])

    print("%d checks, %d failures" % (CHECKS[0], len(FAILURES)))
    if FAILURES:
        sys.exit(1)


if __name__ == "__main__":
    main()
