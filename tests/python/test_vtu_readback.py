#!/usr/bin/env python3
"""VTU frames read back with VTK's XML reader (as ParaView does): each frame
is a fluid and a walls file, two named parts of one timestep in frames.pvd;
point counts, fields and values match what damsph wrote (summary.json,
series)."""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

exe, src = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(src, "tools"))
import damsph_frames as dfr  # noqa: E402
from checks import check, column_case, finish  # noqa: E402



for dim, lo, hi, fhi, dx in [(2, [0.0, 0.0], [0.4, 0.2], [0.1, 0.1], 0.01),
                             (3, [0.0, 0.0, 0.0], [0.2, 0.1, 0.1], [0.05, 0.1, 0.06], 0.01)]:
    with tempfile.TemporaryDirectory() as d:
        case = os.path.join(d, "c.toml")
        with open(case, "w") as f:
            f.write(column_case("readback", dim, lo, hi, fhi, dx, 0.03))
        out = os.path.join(d, "out")
        subprocess.run([exe, "run", case, "--out", out, "--quiet"], check=True)
        summary = json.load(open(os.path.join(out, "summary.json")))
        n = summary["fluid_particles"] + summary["boundary_particles"]
        frames = dfr.frame_list(out)
        check(len(frames) == 4, f"{dim}D: 4 frames listed in frames.pvd (got {len(frames)})")
        check(abs(frames[-1][0] - 0.03) < 1e-9, f"{dim}D: last frame at t = 0.03 s")
        check(all(list(parts) == ["fluid", "walls"] for _, parts in frames),
              f"{dim}D: every timestep has two parts, the blocks 'fluid' and 'walls'")
        check([os.path.relpath(p, out) for p in frames[1][1].values()] ==
              ["frames/fluid_00001.vtu", "frames/walls_00001.vtu"], f"{dim}D: frame 1's files")
        ids0 = None
        for t, parts in frames:
            fl, wa = dfr.read_frame(parts["fluid"]), dfr.read_frame(parts["walls"])
            nf, nw = summary["fluid_particles"], summary["boundary_particles"]
            check(fl["points"].shape == (nf, 3), f"{dim}D t={t:.3f}: fluid file holds the {nf} fluid particles")
            check(wa["points"].shape == (nw, 3), f"{dim}D t={t:.3f}: walls file holds the {nw} wall particles")
            check(np.all(fl["kind"] == 0) and np.all(fl["body"] == 0), f"{dim}D t={t:.3f}: only fluid in the fluid file")
            check(np.all(wa["kind"] == 1) and np.all(wa["body"] >= 1), f"{dim}D t={t:.3f}: only walls in the walls file")
            # Together they are every particle once: ids of fluid and walls never meet.
            ids = np.concatenate([fl["id"], wa["id"]])
            check(len(np.unique(ids)) == n and ids.max() == n - 1, f"{dim}D t={t:.3f}: ids 0..{n - 1}, each once")
            if ids0 is None:
                ids0 = (set(fl["id"]), set(wa["id"]))
            check((set(fl["id"]), set(wa["id"])) == ids0, f"{dim}D t={t:.3f}: the same particles in each file")
            f = dfr.read_frame(parts)
            check(f["points"].shape == (n, 3), f"{dim}D t={t:.3f}: {n} points in the joined frame")
            for name, comps in [("velocity", 3), ("density", 1), ("pressure", 1), ("kind", 1), ("id", 1), ("body", 1)]:
                a = f.get(name)
                shape_ok = a is not None and a.shape[0] == n and (a.ndim == 1 if comps == 1 else a.shape[1] == comps)
                check(shape_ok, f"{dim}D t={t:.3f}: field {name} with {comps} component(s)")
            check(np.all((f["density"] > 900) & (f["density"] < 1100)), f"{dim}D: densities near 1000 kg/m^3")
            if dim == 2:
                check(np.all(f["points"][:, 1] == 0.0), "2D: written in the x-z plane (y = 0)")
        first = dfr.read_frame(frames[0][1])
        fluid = first["kind"] == 0
        check(np.all(first["velocity"][fluid] == 0.0), f"{dim}D: fluid starts at rest")
        last = dfr.read_frame(frames[-1][1])
        check(np.abs(last["velocity"]).max() > 0.01, f"{dim}D: water moves by the last frame")
        rows = np.loadtxt(os.path.join(out, "series.csv"), delimiter=",", skiprows=1, usecols=range(12))
        check(abs(rows[-1, 11] - np.linalg.norm(last["velocity"][last["kind"] == 0], axis=1).max()) < 1e-5,
              f"{dim}D: series max_speed equals the last frame's")

# mDBC walls in a frame carry the ghost-node state the pair loop saw at that
# time, the state a wall sensor reads (at the face, the frame at the
# particle): a floor sensor over one wall particle is wet exactly when that
# particle's pressure in the frame is, and writing frames leaves the
# solution unchanged (series.csv equal with frames off).
MDBC = """[case]
name = "mdbc_frames"
dimension = 2
[tank]
min = [0.0, 0.0]
max = [0.4, 0.2]
[[fluid]]
min = [0.0, 0.0]
max = [0.1, 0.1]
[particles]
dx = 0.01
[boundary]
model = "mdbc"
[time]
end = 0.3
[output]
frames = {frames}
frame_interval = 0.1
sensor_interval = 0.1
[[sensor]]
name = "floor"
at = [0.205, 0.0]
normal = [0, 1]
diameter = 0.004
"""
with tempfile.TemporaryDirectory() as d:
    series = []
    for frames in ("true", "false"):
        case = os.path.join(d, f"m_{frames}.toml")
        with open(case, "w") as f:
            f.write(MDBC.format(frames=frames))
        out = os.path.join(d, f"out_{frames}")
        subprocess.run([exe, "run", case, "--out", out, "--quiet"], check=True)
        series.append(open(os.path.join(out, "series.csv")).read())
        if frames == "true":
            sensor = np.loadtxt(os.path.join(out, "sensors.csv"), delimiter=",", skiprows=1)
            frame_p = []
            for t, parts in dfr.frame_list(out):
                w = dfr.read_frame(parts["walls"])
                k = np.argmin(np.hypot(w["points"][:, 0] - 0.205, w["points"][:, 2]))
                frame_p.append(w["pressure"][k])
            check(len(frame_p) == len(sensor), "mDBC: a sensor row for every frame")
            check(np.max(sensor[:, 1]) > 100, "mDBC: the floor sensor sees the flood (p > 100 Pa)")
            # The frame holds the wall particle's ghost-node state (its pressure
            # at the particle, dx/2 below the face); the sensor reads the same
            # ghost solution carried to the face, so the two differ by the
            # ghost's gradient over dx/2 but are wet and dry together.
            frame_p = np.array(frame_p)
            check(np.array_equal(frame_p > 0, sensor[:, 1] > 0) and frame_p.max() > 100,
                  f"mDBC: the walls frame's pressure is wet where the sensor is ({list(frame_p)} vs "
                  f"{list(sensor[:, 1])})")
    check(series[0] == series[1], "mDBC: frames do not change the solution (series.csv the same without them)")

finish()
