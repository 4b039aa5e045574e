#!/usr/bin/env python3
"""`damsph study kernels` runs the dry-bed dam break with every kernel and
writes the table (run times, errors against Ritter) and the PNG plots."""
import csv
import os
import subprocess
import sys
import tempfile
from checks import check, finish

exe, src = sys.argv[1], sys.argv[2]


with tempfile.TemporaryDirectory() as d:
    out = os.path.join(d, "ks")
    r = subprocess.run([exe, "study", "kernels", os.path.join(src, "cases/2d/dam_break_1a.toml"), "--out", out,
                        "--set", "particles.dx=0.04", "--set", "particles.fill=nearest"], capture_output=True, text=True)
    check(r.returncode == 0, f"exit code 0 (got {r.returncode}: {r.stderr[-300:]})")
    rows = list(csv.DictReader(open(os.path.join(out, "kernel_study.csv"))))
    check([x["kernel"] for x in rows] == ["wendland", "cubic_spline", "quadratic", "gaussian"], "one run per kernel")
    check(all(x["status"] == "completed" and float(x["wall_seconds"]) > 0 for x in rows), "all completed, timed")
    for t in ("0.44", "0.80"):
        png = os.path.join(out, f"kernel_study_{t}s.png")
        check(os.path.exists(png) and open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n", f"plot at {t} s")
    md = open(os.path.join(out, "kernel_study.md")).read()
    lines = [l for l in md.splitlines() if l.startswith("| ") and "kernel" not in l]
    check(len(lines) == 4, "table has four kernel rows")
    # Every kernel's profile is within 3 cm RMS of Ritter's solution at this coarse spacing.
    for l in lines:
        cells = [c.strip() for c in l.strip("|").split("|")]
        check(float(cells[5]) < 0.03 and float(cells[7]) < 0.03, f"{cells[0]}: RMS vs Ritter {cells[5]}, {cells[7]} m")
    r2 = subprocess.run([exe, "study", "kernels", os.path.join(src, "cases/2d/dam_break_1a.toml"), "--out", out],
                        capture_output=True, text=True)
    check(r2.returncode == 2 and os.path.exists(os.path.join(out, "kernel_study.csv")),
          "existing output refused without --force, left intact")

finish()
