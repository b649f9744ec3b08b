# Opens a run's XDMF in ParaView (pvpython, headless) as a user would, with ParaView's XDMF Reader by the path
# given (a bare name, a relative path from another folder, or a full path), and checks what the viewer sees
# against the run file: the time steps and their t/tau_ff, and at release, mid-collapse and at the end the
# grains (count, positions, radius, fields, the contact forces and stress equal to the run file's), the intact bonds and the cracks as lines (counts, the grains they
# join, the time each broke) and the walls; and that colouring by fragment_size over time takes the whole
# run's range, not the first step's.
# Usage: pvpython paraview_xdmf.py RUN.xdmf RUN.h5
import sys

import h5py
import numpy as np
from paraview import servermanager
from paraview.simple import ColorBy, GetActiveViewOrCreate, GetColorTransferFunction, Show, UpdatePipeline, XDMFReader
from vtk.util.numpy_support import vtk_to_numpy

xdmf, h5 = sys.argv[1:3]
f = h5py.File(h5, "r")
snaps = f["snapshots"]
t_expected, tau_ff = snaps["t"][:], float(snaps.attrs["tau_ff"])

reader = XDMFReader(FileNames=[xdmf])
reader.UpdatePipelineInformation()
times = np.array(reader.TimestepValues)
print("%s: %d time steps" % (xdmf, len(times)))
assert len(times) == len(t_expected), (len(times), len(t_expected))
assert np.array_equal(times, t_expected), (times, t_expected)


def blocks_at(t):
    UpdatePipeline(time=t, proxy=reader)
    data = servermanager.Fetch(reader)
    assert data.IsA("vtkMultiBlockDataSet"), data.GetClassName()
    return {data.GetMetaData(b).Get(data.NAME()): data.GetBlock(b) for b in range(data.GetNumberOfBlocks())}


def cells(grid):  # the point ids of each line
    ids = vtk_to_numpy(grid.GetCells().GetData()) if grid.GetNumberOfCells() else np.zeros(0, int)
    return ids.reshape(-1, 3)[:, 1:] if len(ids) else np.zeros((0, 2), int)


for k in (0, len(times) // 2, len(times) - 1):
    g = snaps["%06d" % k]
    b = blocks_at(times[k])
    assert sorted(b) == ["bonds", "cracks", "grains", "walls"], sorted(b)
    grains = b["grains"]
    pd = grains.GetPointData()
    assert grains.GetNumberOfPoints() == len(g["id"])
    assert np.array_equal(vtk_to_numpy(grains.GetPoints().GetData()), g["position"][:]), "positions differ"
    assert np.array_equal(vtk_to_numpy(pd.GetArray("radius")), g["radius"][:]), "radius differs"
    for name in ("velocity", "fragment_size", "z0", "bonds", "omega", "id", "fragment"):
        assert pd.GetArray(name) is not None, "no field " + name
    for name in ("contact_force", "contacts", "stress_xx", "stress_xz", "stress_zz", "pressure", "shear_stress"):
        assert pd.GetArray(name) is not None, "no field " + name
        assert np.array_equal(vtk_to_numpy(pd.GetArray(name)), g[name][:]), name + " differs from the run file's"
    t_tff = vtk_to_numpy(grains.GetFieldData().GetArray("t_tff"))[0]
    assert abs(t_tff - times[k] / tau_ff) <= 1e-12 * max(1.0, t_tff), (t_tff, times[k] / tau_ff)
    assert np.array_equal(cells(b["bonds"]), g["bond_rows"][:]), "bond lines differ from bond_rows"
    assert np.array_equal(cells(b["cracks"]), g["crack_rows"][:]), "crack lines differ from crack_rows"
    if len(g["crack_t"]):
        assert np.array_equal(vtk_to_numpy(b["cracks"].GetCellData().GetArray("t_broken")), g["crack_t"][:])
    assert b["walls"].GetNumberOfPoints() == len(snaps["walls/radius"]) > 0
    print("t/tau_ff %.3f: %d grains, %d bonds, %d cracks, %d wall spheres" % (
        t_tff, grains.GetNumberOfPoints(), b["bonds"].GetNumberOfCells(), b["cracks"].GetNumberOfCells(),
        b["walls"].GetNumberOfPoints()))
last = snaps["%06d" % (len(times) - 1)]
assert len(last["crack_rows"]) > 0, "the test's collapse broke no bond"
assert len(snaps["000000/crack_rows"]) == 0

# colour by fragment_size over the whole run, as docs/store.md's recipe does
sizes = [snaps["%06d" % k]["fragment_size"][:] for k in range(len(times))]
view = GetActiveViewOrCreate("RenderView")
view.ViewTime = times[0]
shown = Show(reader, view)
ColorBy(shown, ("POINTS", "fragment_size"))
lut = GetColorTransferFunction("fragment_size")
shown.RescaleTransferFunctionToDataRangeOverTime()
lo, hi = lut.RGBPoints[0], lut.RGBPoints[-4]
print("fragment_size colour range %g..%g (first step alone: %d..%d)" % (lo, hi, sizes[0].min(), sizes[0].max()))
assert (lo, hi) == (min(s.min() for s in sizes), max(s.max() for s in sizes)), (lo, hi)
assert lo < hi
