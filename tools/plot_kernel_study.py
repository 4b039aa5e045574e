#!/usr/bin/env python3
"""Plots and tabulates `damsph study kernels DIR`: water-depth profiles at
0.44 s and 0.8 s for each kernel against Ritter's dry-bed solution, and each
kernel's run time. Writes DIR/kernel_study_<t>.png and DIR/kernel_study.md."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import damsph_frames as dfr  # noqa: E402
from dam_break_refs import ritter  # noqa: E402
from profile_errors import read_profile  # noqa: E402


def main():
    out = sys.argv[1]
    runs = list(csv.DictReader(open(os.path.join(out, "kernel_study.csv"))))
    case = dfr.read_case(os.path.join(out, runs[0]["kernel"]))
    blk = case["fluid"][0]
    x0, h0 = blk["max"][0], blk["max"][-1] - blk["min"][-1]
    g = case["physics"]["gravity"]
    table = []
    for k, target in enumerate([0.44, 0.8]):
        fig, ax = plt.subplots(figsize=(9, 3.6), constrained_layout=True)
        xr = None
        for r in runs:
            path = os.path.join(out, r["kernel"], "profiles", f"profile_{k:02d}.csv")
            if not os.path.exists(path):
                continue
            t, x, h = read_profile(path)
            ax.plot(x, h, label=f"{r['kernel']} (t = {t:.3f} s)")
            ref = ritter(x, t, x0, h0, g)
            wet = ref > 0.01 * h0  # behind the analytic front
            rms = float(np.sqrt(np.mean((h[wet] - ref[wet]) ** 2)))
            eq41 = float(np.mean(np.abs(h[wet] - ref[wet]) / ref[wet]) * 100)
            table.append((r["kernel"], target, rms, eq41))
            xr = x
        if xr is not None:
            ax.plot(xr, ritter(xr, target, x0, h0, g), "k--", label="Ritter (shallow water)")
        ax.set_xlim(x0 - 2.5, x0 + 4)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("water depth (m)")
        ax.set_title(f"dry-bed dam break, t = {target} s: kernels compared")
        ax.legend(fontsize=8)
        fig.savefig(os.path.join(out, f"kernel_study_{target:.2f}s.png"), dpi=110)
        plt.close(fig)
    with open(os.path.join(out, "kernel_study.md"), "w") as f:
        f.write("| kernel | particles | steps | wall (s) | status | RMS vs Ritter 0.44 s (m) | eq. 4-1 0.44 s (%) "
                "| RMS vs Ritter 0.8 s (m) | eq. 4-1 0.8 s (%) |\n|---|---|---|---|---|---|---|---|---|\n")
        for r in runs:
            e = {t: (rms, q) for (k, t, rms, q) in table if k == r["kernel"]}
            cells = [f"{e[t][0]:.4f} | {e[t][1]:.1f}" if t in e else "- | -" for t in (0.44, 0.8)]
            n = int(r["fluid_particles"]) + int(r["boundary_particles"])
            f.write(f"| {r['kernel']} | {n} | {r['steps']} | {float(r['wall_seconds']):.2f} | {r['status']} | "
                    f"{cells[0]} | {cells[1]} |\n")
    print(open(os.path.join(out, "kernel_study.md")).read())


if __name__ == "__main__":
    main()
