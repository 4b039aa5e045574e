#!/usr/bin/env python3
"""Plot a damsph run: particle snapshots coloured by speed and the water
depth along the flume at several times (optionally against Ritter's
dry-bed dam-break solution). 3D runs are seen along y, with the obstacles
and the tank's outline (not its side walls). Writes RUN/free_surface.png."""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import damsph_frames as dfr  # noqa: E402
from dam_break_refs import ritter  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("run", help="damsph output folder")
    ap.add_argument("--times", type=float, nargs="*", help="times to show (s); default: four evenly spaced")
    ap.add_argument("--ritter", action="store_true", help="overlay Ritter's solution for the first fluid block")
    ap.add_argument("--out", help="PNG path (default RUN/free_surface.png)")
    a = ap.parse_args()

    case = dfr.read_case(a.run)
    frames = dfr.frame_list(a.run)
    if not frames:
        sys.exit(f"{a.run}: no frames")
    t_end = frames[-1][0]
    times = a.times or [t_end * k / 4 for k in (1, 2, 3, 4)]
    chosen = []
    for t in times:
        chosen.append(min(frames, key=lambda f: abs(f[0] - t)))

    dim = case["case"]["dimension"]
    lo, hi = case["tank"]["min"], case["tank"]["max"]
    fig, axes = plt.subplots(len(chosen) + 1, 1, figsize=(10, 2.0 * (len(chosen) + 1) + 1), constrained_layout=True)
    for ax, (t, path) in zip(axes[:-1], chosen):
        f = dfr.read_frame(path)
        p, v = f["points"], f["velocity"]
        fluid = f["kind"] == 0
        zc = 2 if dim == 3 or p.shape[1] == 3 else 1
        speed = np.linalg.norm(v, axis=1)
        if dim == 2:
            ax.scatter(p[~fluid, 0], p[~fluid, zc], s=0.3, c="0.4", linewidths=0)
        sc = ax.scatter(p[fluid, 0], p[fluid, zc], s=0.5, c=speed[fluid], cmap="viridis", linewidths=0,
                        vmin=0, vmax=max(speed.max(), 1e-6))
        if dim == 3:
            # Seen along y the tank's side walls would cover the whole view: the
            # tank is its outline, and the obstacles (body 2 + k) go on top,
            # translucent, so both they and the water around them show.
            ax.plot([lo[0], lo[0], hi[0], hi[0]], [hi[2], lo[2], lo[2], hi[2]], color="0.4", lw=0.8)
            solid = f["body"] >= 2
            ax.scatter(p[solid, 0], p[solid, zc], s=2.0, c="0.25", alpha=0.35, linewidths=0)
        ax.set_xlim(lo[0] - 0.02 * (hi[0] - lo[0]), hi[0] + 0.02 * (hi[0] - lo[0]))
        ax.set_ylim(lo[-1] - 0.01, hi[-1])
        ax.set_aspect("auto")
        ax.set_ylabel("z (m)")
        ax.set_title(f"{case['case']['name']}: t = {t:.3f} s" + (" (all y; obstacles grey)" if dim == 3 else ""),
                     fontsize=9)
        fig.colorbar(sc, ax=ax, label="|v| (m/s)")
    ax = axes[-1]
    for t, path in chosen:
        x, h = dfr.depth_profile(dfr.read_frame(path, blocks=("fluid",)), case)
        line, = ax.plot(x, h, label=f"damsph t = {t:.2f} s")
        if a.ritter and case.get("fluid"):
            blk = case["fluid"][0]
            x0, h0 = blk["max"][0], blk["max"][-1] - blk["min"][-1]
            ax.plot(x, ritter(x, t, x0, h0, case["physics"]["gravity"]), "--", color=line.get_color(),
                    label=f"Ritter t = {t:.2f} s")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("water depth (m)")
    ax.set_xlim(lo[0], hi[0])
    ax.legend(fontsize=7, ncol=2)
    ax.set_title("water depth from the fluid volume per 4 dx bin", fontsize=9)
    out = a.out or os.path.join(a.run, "free_surface.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
