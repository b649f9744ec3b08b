# Opens a run's XDMF in ParaView (pvpython, headless) as a user would, and checks what the viewer sees
# against the run file: the number of time steps and their times, the grain count of a snapshot, and
# its radius field (what glyphs scale by); then renders that snapshot as sphere glyphs to a PNG.
# Usage: pvpython paraview_xdmf.py RUN.xdmf RUN.h5 OUT.png
import sys

import h5py
import numpy as np
from paraview import servermanager
from paraview.simple import (ColorBy, GetActiveCamera, GetActiveViewOrCreate, GetColorTransferFunction,
                             GetScalarBar, Glyph, OpenDataFile, Render, ResetCamera, SaveScreenshot, Show,
                             UpdatePipeline)
from vtk.util.numpy_support import vtk_to_numpy

xdmf, h5, png = sys.argv[1:4]
with h5py.File(h5, "r") as f:
    snaps = f["snapshots"]
    t_expected = snaps["t"][:]
    k = len(t_expected) // 2  # a snapshot mid-collapse
    g = snaps["%06d" % k]
    n_expected = len(g["id"])
    radius_expected = g["radius"][:]
    position_expected = g["position"][:]

reader = OpenDataFile(xdmf)
if reader is None:
    sys.exit("ParaView found no reader for " + xdmf)
reader.UpdatePipelineInformation()
times = np.array(reader.TimestepValues)
print("reader %s, %d time steps, snapshot %d at t = %g s" % (reader.GetXMLName(), len(times), k, times[k]))
assert len(times) == len(t_expected), (len(times), len(t_expected))
assert np.allclose(times, t_expected, rtol=1e-12, atol=0), (times, t_expected)

UpdatePipeline(time=times[k], proxy=reader)
data = servermanager.Fetch(reader)
if data.IsA("vtkMultiBlockDataSet"):  # some readers wrap the grid
    data = data.GetBlock(0)
n = data.GetNumberOfPoints()
print("grains %d (run file %d)" % (n, n_expected))
assert n == n_expected, (n, n_expected)
radius = vtk_to_numpy(data.GetPointData().GetArray("radius"))
assert np.array_equal(radius, radius_expected), "radius differs from the run file"
points = vtk_to_numpy(data.GetPoints().GetData())
assert np.allclose(points, position_expected, rtol=0, atol=1e-9), "positions differ from the run file"
for name in ("velocity", "fragment_size", "z0", "bonds", "omega", "id"):
    assert data.GetPointData().GetArray(name) is not None, "no field " + name

view = GetActiveViewOrCreate("RenderView")
view.ViewTime = times[k]
glyph = Glyph(Input=reader, GlyphType="Sphere")
glyph.ScaleArray = ["POINTS", "radius"]
glyph.ScaleFactor = 2.0  # the sphere source has radius 0.5: a glyph of diameter 2 R
glyph.GlyphMode = "All Points"
display = Show(glyph, view)
ColorBy(display, ("POINTS", "z0"))
display.SetScalarBarVisibility(view, True)
bar = GetScalarBar(GetColorTransferFunction("z0"), view)
bar.Title, bar.ComponentTitle = "height at release z0 [m]", ""
bar.WindowLocation = "Any Location"
bar.Position, bar.ScalarBarLength, bar.ScalarBarThickness = [0.78, 0.15], 0.7, 12
bar.TitleFontSize, bar.LabelFontSize, bar.DrawTickLabels, bar.RangeLabelFormat = 12, 11, 0, "%.3g"
view.CameraPosition = [0, -1, 0]  # looking along +y at the x-z plane of the collapse
view.CameraFocalPoint = [0, 0, 0]
view.CameraViewUp = [0, 0, 1]
ResetCamera(view)
GetActiveCamera().Zoom(0.85)  # room for the bar beside the grains
Render(view)
SaveScreenshot(png, view, ImageResolution=[900, 450])
print("rendered", png)
