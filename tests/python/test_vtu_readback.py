#!/usr/bin/env python3
"""VTU frames read back with VTK's XML reader (as ParaView does): point
count, fields and values match what damsph wrote (summary.json, series)."""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

exe, src = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(src, "tools"))
import damsph_frames as dfr  # noqa: E402

CASE_2D = """[case]
name = "readback"
dimension = {dim}
[tank]
min = {lo}
max = {hi}
[[fluid]]
min = {lo}
max = {fhi}
[particles]
dx = {dx}
[time]
end = 0.03
[output]
frame_interval = 0.01
"""

failures = 0


def check(cond, what):
    global failures
    if not cond:
        failures += 1
        print("FAIL:", what)
    else:
        print("ok:", what)


for dim, lo, hi, fhi, dx in [(2, [0.0, 0.0], [0.4, 0.2], [0.1, 0.1], 0.01),
                             (3, [0.0, 0.0, 0.0], [0.2, 0.1, 0.1], [0.05, 0.1, 0.06], 0.01)]:
    with tempfile.TemporaryDirectory() as d:
        case = os.path.join(d, "c.toml")
        with open(case, "w") as f:
            f.write(CASE_2D.format(dim=dim, lo=lo, hi=hi, fhi=fhi, dx=dx))
        out = os.path.join(d, "out")
        subprocess.run([exe, "run", case, "--out", out, "--quiet"], check=True)
        summary = json.load(open(os.path.join(out, "summary.json")))
        n = summary["fluid_particles"] + summary["boundary_particles"]
        frames = dfr.frame_list(out)
        check(len(frames) == 4, f"{dim}D: 4 frames listed in frames.pvd (got {len(frames)})")
        check(abs(frames[-1][0] - 0.03) < 1e-9, f"{dim}D: last frame at t = 0.03 s")
        for t, path in frames:
            f = dfr.read_frame(path)
            check(f["points"].shape == (n, 3), f"{dim}D t={t:.3f}: {n} points")
            for name, comps in [("velocity", 3), ("density", 1), ("pressure", 1), ("kind", 1), ("id", 1)]:
                a = f.get(name)
                shape_ok = a is not None and a.shape[0] == n and (a.ndim == 1 if comps == 1 else a.shape[1] == comps)
                check(shape_ok, f"{dim}D t={t:.3f}: field {name} with {comps} component(s)")
            check(len(np.unique(f["id"])) == n, f"{dim}D: ids unique")
            check(int((f["kind"] == 0).sum()) == summary["fluid_particles"], f"{dim}D: fluid count matches summary")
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

print(f"{0 if failures else 1} passed, {failures} failed")
sys.exit(1 if failures else 0)
