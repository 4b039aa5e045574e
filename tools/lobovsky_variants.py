#!/usr/bin/python3
"""Numerical variants of the Lobovsky et al. (2014) case, side by side.

Runs cases/2d/lobovsky_2014.toml (its wall sensors, gauges and numerics)
once per variant and spacing, each a set of `--set` overrides, into
OUT/dx<mm>_<variant>/ (a completed run is kept and not run again, so the
study resumes), then --table prints a markdown table of every completed run:
per sensor the raw first-impact peak p* and its t*, sensor 2's peaks of the
1 ms and 5 ms centred running means, sensor 1's plateau at t* = 4 and the
arrival at H4, all as tools/lobovsky_report.py defines them, and the largest
change of p* from one sample to the next at any sensor in the first impact.

  tools/lobovsky_variants.py --exe build/damsph --out DIR [--dx 0.01 0.005] [--variants ...]
  tools/lobovsky_variants.py --out DIR --table
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tomllib

import numpy as np

TOOLS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, TOOLS)
import lobovsky_report as lr  # noqa: E402

CASE = os.path.join(TOOLS, "..", "cases", "2d", "lobovsky_2014.toml")
END = 0.8  # s: t* = 4.6, past the first impact and the plateau at t* = 4
VARIANTS = {
    "baseline": [],
    "smooth": ["boundary.ghost_transition=smooth"],  # the mDBC ghost density over a ramp of the coverage
    "riemann": ["physics.viscosity.model=riemann", "physics.viscosity.alpha=0"],
    "riemann_av": ["physics.viscosity.model=riemann"],  # with the case's alpha = 0.02 beside it
    "dynamic": ["boundary.model=dynamic"],
    "shifting": ["physics.shifting=fickian"],  # Lind et al. 2012 with Sun et al.'s anti-clumping term
    "riemann_shifting": ["physics.viscosity.model=riemann", "physics.viscosity.alpha=0", "physics.shifting=fickian"],
}


def run(exe, out, dx, variant):
    folder = os.path.join(out, f"dx{dx * 1e3:g}mm_{variant}")
    summary = os.path.join(folder, "summary.json")
    if os.path.exists(summary) and json.load(open(summary)).get("status") == "completed":
        return
    args = [exe, "run", CASE, "--out", folder, "--threads", "1", "--quiet", "--set", f"particles.dx={dx}",
            "--set", "particles.fill=nearest", "--set", f"time.end={END}", "--set", "output.frame_interval=0"]
    for s in VARIANTS[variant]:
        args += ["--set", s]
    print(" ".join(args), flush=True)
    subprocess.run(args, check=True)


def table(out):
    exp = lr.experiment()
    rows = []
    for d in sorted(os.listdir(out)):
        folder = os.path.join(out, d)
        summary = os.path.join(folder, "summary.json")
        if not d.startswith("dx") or not os.path.exists(summary):
            continue
        if json.load(open(summary)).get("status") != "completed":
            continue
        with open(os.path.join(folder, "case.toml"), "rb") as f:
            case = tomllib.load(f)
        res = lr.analyse({"name": d, "case": case, "folder": folder}, exp, [])
        cols = lr._columns(os.path.join(folder, "sensors.csv"))
        H, g, rho = lr.scales(case)
        t = cols["time_s"]
        first = t * math.sqrt(g / H) < lr.FIRST_IMPACT_END
        p2 = cols[case["sensor"][1]["name"] + "_Pa"] / (rho * g * H)
        m1, m5 = (float(np.max(np.where(first, lr.running_mean(t, p2, w), -np.inf))) for w in (1e-3, 5e-3))
        # The largest change from one sample to the next at any sensor during the first impact.
        jump = max(float(np.max(np.abs(np.diff(cols[sc["name"] + "_Pa"][first])))) / (rho * g * H)
                   for sc in case["sensor"])
        s = res["sensors"]
        plateau = next((p["p_star"] for p in res["plateau"] if p["t_star"] == 4.0), math.nan)
        rows.append((res["dx"], d.split("_", 1)[1], s, m1, m5, plateau, res["arrival"]["H4"]["t_star"], jump))
    rows.sort(key=lambda r: (-r[0], r[1]))
    print("| dx | variant | s1 peak p* (t*) | s2 peak (t*) | s2 1 ms | s2 5 ms | s3 peak | s4 peak | s1 plateau t* = 4 "
          "| H4 arrival t* | largest jump |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for dx, v, s, m1, m5, pl, h4, jump in rows:
        print(f"| {dx * 1e3:g} mm | {v} | {s['1']['peak']:.2f} ({s['1']['t_peak']:.2f}) | {s['2']['peak']:.2f} "
              f"({s['2']['t_peak']:.2f}) | {m1:.2f} | {m5:.2f} | {s['3']['peak']:.2f} | {s['4']['peak']:.2f} | "
              f"{pl:.2f} | {h4:.2f} | {jump:.2f} |")
    e = {k: lr.reference_peak(exp, k) for k in (1, 2, 3, 4)}
    pe = next(p for k, tt, p in exp["plateau"] if k == 1 and tt == 4.0)
    print(f"| experiment | | {e[1][0]:.2f} ({e[1][1]:.2f}) | {e[2][0]:.2f} ({e[2][1]:.2f}) | | | {e[3][0]:.2f} | "
          f"{e[4][0]:.2f} | {pe:.2f} | {exp['arrival']['H4'][0]:.2f}-{exp['arrival']['H4'][1]:.2f} | |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default="build/damsph")
    ap.add_argument("--out", required=True)
    ap.add_argument("--dx", type=float, nargs="+", default=[0.01, 0.005])
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    ap.add_argument("--table", action="store_true", help="print the table of the completed runs in --out")
    a = ap.parse_args()
    if a.table:
        table(a.out)
        return
    for dx in a.dx:
        for v in a.variants:
            run(a.exe, a.out, dx, v)


if __name__ == "__main__":
    main()
