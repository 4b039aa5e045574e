#!/usr/bin/env python3
"""Preview of `damsph geometry DIR`: the initial particles coloured by body
(fluid, tank, each obstacle). 2D: the whole case; 3D: a horizontal section
at mid-depth of the water and a vertical section through the tank's middle.
Writes DIR/geometry.png."""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import damsph_frames as dfr  # noqa: E402


def main():
    out = sys.argv[1]
    case = dfr.read_case(out)
    f = dfr.read_frame(os.path.join(out, "geometry.vtu"))
    p, body = f["points"], f["body"]
    dim = case["case"]["dimension"]
    dx = case["particles"]["dx"]
    names = ["fluid", "tank"] + [o["name"] for o in case.get("obstacle", [])]
    colors = plt.cm.tab10(np.arange(len(names)) % 10)
    if dim == 2:
        fig, axes = plt.subplots(1, 1, figsize=(10, 4), constrained_layout=True)
        views = [(axes, np.ones(len(p), bool), 0, 2, "x (m)", "z (m)", "x-z")]
    else:
        zmid = 0.5 * max(b["max"][2] for b in case.get("fluid", [{"max": [0, 0, 0.1]}]))
        ymid = 0.5 * (case["tank"]["min"][1] + case["tank"]["max"][1])
        fig, axes = plt.subplots(2, 1, figsize=(10, 7), constrained_layout=True)
        views = [(axes[0], np.abs(p[:, 2] - zmid) < 0.6 * dx, 0, 1, "x (m)", "y (m)", f"section z = {zmid:.3f} m"),
                 (axes[1], np.abs(p[:, 1] - ymid) < 0.6 * dx, 0, 2, "x (m)", "z (m)", f"section y = {ymid:.3f} m")]
    for ax, sel, a, b, xl, yl, title in views:
        for k, name in enumerate(names):
            m = sel & (body == k)
            if m.any():
                ax.scatter(p[m, a], p[m, b], s=1.0, color=colors[k], label=f"{name} ({int((body == k).sum())})",
                           linewidths=0)
        ax.set_aspect("equal")
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_title(f"{case['case']['name']}: {title}", fontsize=9)
        ax.legend(fontsize=7, markerscale=6, loc="upper right")
    fig.savefig(os.path.join(out, "geometry.png"), dpi=110)
    print(f"wrote {os.path.join(out, 'geometry.png')}")


if __name__ == "__main__":
    main()
