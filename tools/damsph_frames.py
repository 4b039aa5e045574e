"""Reading damsph run folders: the .pvd series, VTU frames and the parallel
sets (.pvtu) of runs on several ranks (with VTK's own readers, as ParaView
does) and the resolved case."""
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
    """[(time, {block: path})] from frames.pvd, in time order. Each frame is
    a fluid and a walls file, the two parts (blocks) of one timestep."""
    root = ET.parse(os.path.join(run_dir, "frames.pvd")).getroot()
    frames = {}
    for d in root.iter("DataSet"):
        t = float(d.get("timestep"))
        frames.setdefault(t, {})[d.get("name") or d.get("part")] = os.path.join(run_dir, d.get("file"))
    return sorted(frames.items())


def _read_vtu(path):
    # A run on several MPI ranks writes each part as a parallel set (.pvtu),
    # whose pieces VTK's parallel reader joins in piece order.
    r = vtk.vtkXMLPUnstructuredGridReader() if path.endswith(".pvtu") else vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    grid = r.GetOutput()
    if grid is None or r.GetErrorCode() != 0:
        raise RuntimeError(f"{path}: not a readable VTU file")
    data = {"points": vtk_to_numpy(grid.GetPoints().GetData()) if grid.GetPoints() else np.zeros((0, 3))}
    pd = grid.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        data[pd.GetArrayName(i)] = vtk_to_numpy(pd.GetArray(i))
    return data


def read_frame(source, blocks=None):
    """dict of numpy arrays: points (N,3) and every point-data array.
    `source` is one .vtu path (geometry.vtu) or a frame's {block: path} from
    frame_list, whose blocks (all, or those named in `blocks`) are joined in
    file order: the fluid first, then the walls."""
    paths = [source] if isinstance(source, str) else [p for b, p in source.items() if blocks is None or b in blocks]
    parts = [_read_vtu(p) for p in paths]
    parts = [p for p in parts if len(p["points"])] or parts[:1]
    if not parts or len(parts[0]["points"]) == 0:
        raise RuntimeError(f"{source}: no points read")
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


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
