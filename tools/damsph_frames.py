"""Reading damsph run folders: the .pvd series, VTU frames (with VTK's own
reader, as ParaView does) and the resolved case."""
import os
import tomllib
import xml.etree.ElementTree as ET

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def read_case(run_dir):
    with open(os.path.join(run_dir, "case.toml"), "rb") as f:
        return tomllib.load(f)


def frame_list(run_dir):
    """[(time, path)] from frames.pvd, in time order."""
    root = ET.parse(os.path.join(run_dir, "frames.pvd")).getroot()
    out = [(float(d.get("timestep")), os.path.join(run_dir, d.get("file"))) for d in root.iter("DataSet")]
    return sorted(out)


def read_frame(path):
    """dict of numpy arrays: points (N,3) and every point-data array."""
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    grid = r.GetOutput()
    if grid is None or grid.GetNumberOfPoints() == 0:
        raise RuntimeError(f"{path}: no points read")
    data = {"points": vtk_to_numpy(grid.GetPoints().GetData())}
    pd = grid.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        data[pd.GetArrayName(i)] = vtk_to_numpy(pd.GetArray(i))
    return data


def depth_profile(frame, case, bin_width=None):
    """Water depth along x from the fluid volume in each x bin (4 dx wide by default):
    depth = (particles in bin) * dx^D / (bin width * flume width).
    Volume-based, so stray droplets barely change it."""
    dim = case["case"]["dimension"]
    dx = case["particles"]["dx"]
    lo, hi = case["tank"]["min"], case["tank"]["max"]
    width = 1.0 if dim == 2 else hi[1] - lo[1]
    bw = bin_width or 4 * dx
    fluid = frame["kind"] == 0
    x = frame["points"][fluid, 0]
    edges = np.arange(lo[0], hi[0] + bw, bw)
    counts, _ = np.histogram(x, bins=edges)
    return 0.5 * (edges[1:] + edges[:-1]), counts * dx**dim / (bw * width)
