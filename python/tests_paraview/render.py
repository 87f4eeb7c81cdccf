"""Screenshots of the SPH Classify filter's output (run with pvbatch under a display):

    xvfb-run -a pvbatch render.py SNAPSHOT.vtu DET_ERR.png REFINE.png

DET_ERR.png: the particles coloured by det_err (log scale; walls, which get no diagnostics,
in grey); REFINE.png: coloured by the refine flag (1 red, 0 blue), free-surface particles
larger. Each image must show more than a handful of colours (checked here).
"""

import os
import sys

from paraview.simple import (
    ColorBy,
    CreateView,
    GetColorTransferFunction,
    GetScalarBar,
    LoadPlugin,
    Render,
    SaveScreenshot,
    Show,
    XMLUnstructuredGridReader,
)

HERE = os.path.dirname(os.path.abspath(__file__))
PLUGIN = os.path.join(HERE, "..", "sphmoments", "paraview", "sphmoments_filters.py")


def view_of(source, array, title, log, rng, size):
    view = CreateView("RenderView")
    view.ViewSize = size
    view.OrientationAxesVisibility = 0
    view.Background = [1.0, 1.0, 1.0]
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    d = Show(source, view)
    d.SetRepresentationType("Points")
    d.PointSize = 4.0
    d.RenderPointsAsSpheres = 1
    ColorBy(d, ("POINTS", array))
    lut = GetColorTransferFunction(array)
    if log:
        lut.ApplyPreset("Viridis (matplotlib)", True)
        lut.MapControlPointsToLogSpace()
        lut.UseLogScale = 1
    else:
        lut.ApplyPreset("Cool to Warm", True)
    lut.RescaleTransferFunction(*rng)
    lut.AutomaticRescaleRangeMode = "Never"
    lut.NanColor = [0.6, 0.6, 0.6]
    bar = GetScalarBar(lut, view)
    bar.Title = title
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
    bar.Visibility = 1
    d.SetScalarBarVisibility(view, True)
    view.InteractionMode = "2D"
    view.ResetCamera(False)
    view.CameraParallelProjection = 1
    Render(view)
    return view


def distinct_colours(png):
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkIOImage import vtkPNGReader

    r = vtkPNGReader()
    r.SetFileName(png)
    r.Update()
    img = r.GetOutput()
    px = numpy_support.vtk_to_numpy(img.GetPointData().GetScalars())
    return len({tuple(p[:3]) for p in px[:: max(1, len(px) // 200000)]})


def main():
    snapshot, det_png, refine_png = sys.argv[1:4]
    LoadPlugin(PLUGIN, ns=globals())
    reader = XMLUnstructuredGridReader(FileName=[snapshot])
    reader.UpdatePipeline()
    h = reader.PointData["support_radius"].GetRange()[0]
    c = globals()["SPHClassify"](
        Input=reader, Dimension=2, SupportRadius=h, BoundaryTagArray="wall", BoundaryTagValues="1"
    )
    c.UpdatePipeline()
    size = [1400, 700]
    v1 = view_of(c, "det_err", "det_err = |det M - 1|", True, (1e-4, 1.0), size)
    SaveScreenshot(det_png, v1, ImageResolution=size)
    v2 = view_of(c, "refine", "refine", False, (0.0, 1.0), size)
    SaveScreenshot(refine_png, v2, ImageResolution=size)
    for png in (det_png, refine_png):
        n = distinct_colours(png)
        print("%s: %d bytes, %d distinct colours" % (png, os.path.getsize(png), n))
        if n < 10:
            print("FAIL: %s is nearly uniform" % png)
            sys.exit(1)


if __name__ == "__main__":
    main()
