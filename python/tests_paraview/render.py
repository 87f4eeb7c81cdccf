"""Screenshots of the SPH Classify filter's output (offscreen render windows on an X display,
e.g. the Xvfb that ci.sh starts):

    DISPLAY=:N pvpython --force-offscreen-rendering render.py SNAPSHOT.vtu DET_ERR.png REFINE.png

DET_ERR.png: the particles coloured by det_err (log scale; walls, which get no diagnostics,
in grey); REFINE.png: walls grey, fluid coloured by free_surface (0 blue, 1 orange), the
particles with refine = 1 drawn larger in red on top. Each image must show more than a
handful of colours (checked here).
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
    Text,
    Threshold,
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
    Render(view)  # the first render resets the camera: frame afterwards
    frame(view, source, size)
    Render(view)
    return view, d


def frame(view, source, size):
    """Parallel projection onto the x-y plane, the data's bounds filling the view."""
    b = source.GetDataInformation().GetBounds()
    cx, cy = (b[0] + b[1]) / 2, (b[2] + b[3]) / 2
    view.InteractionMode = "2D"
    view.CameraParallelProjection = 1
    view.CameraPosition = [cx, cy, 10.0]
    view.CameraFocalPoint = [cx, cy, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    aspect = size[0] / size[1]
    view.CameraParallelScale = 1.08 * max((b[3] - b[2]) / 2, (b[1] - b[0]) / 2 / aspect)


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
    v1, _ = view_of(c, "det_err", "det_err", True, (1e-4, 1.0), size)
    SaveScreenshot(det_png, v1, ImageResolution=size)

    fluid = Threshold(Input=c, Scalars=["POINTS", "wall"], LowerThreshold=0, UpperThreshold=0)
    walls = Threshold(Input=c, Scalars=["POINTS", "wall"], LowerThreshold=1, UpperThreshold=1)
    refine = Threshold(Input=c, Scalars=["POINTS", "refine"], LowerThreshold=1, UpperThreshold=1)
    v2, d = view_of(fluid, "free_surface", "free_surface", False, (0.0, 1.0), size)
    lut = GetColorTransferFunction("free_surface")
    lut.RGBPoints = [0.0, 0.23, 0.45, 0.85, 1.0, 1.0, 0.55, 0.0]
    w = Show(walls, v2)
    ColorBy(w, None)
    w.SetRepresentationType("Points")
    w.PointSize, w.RenderPointsAsSpheres, w.AmbientColor = 4.0, 1, [0.6, 0.6, 0.6]
    w.DiffuseColor = [0.6, 0.6, 0.6]
    r = Show(refine, v2)
    ColorBy(r, None)
    r.SetRepresentationType("Points")
    r.PointSize, r.RenderPointsAsSpheres = 12.0, 1
    r.AmbientColor = r.DiffuseColor = [0.85, 0.0, 0.0]
    label = Text(Text="refine = 1: %d particles (red)" % refine.GetDataInformation().GetNumberOfPoints())
    t = Show(label, v2)
    t.Color, t.FontSize, t.WindowLocation = [0.0, 0.0, 0.0], 22, "Upper Left Corner"
    frame(v2, c, size)
    Render(v2)
    SaveScreenshot(refine_png, v2, ImageResolution=size)
    for png in (det_png, refine_png):
        n = distinct_colours(png)
        print("%s: %d bytes, %d distinct colours" % (png, os.path.getsize(png), n))
        if n < 10:
            print("FAIL: %s is nearly uniform" % png)
            sys.exit(1)


if __name__ == "__main__":
    main()
