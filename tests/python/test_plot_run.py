#!/usr/bin/env python3
"""tools/plot_run.py turns a run folder into a PNG of the free surface."""
import os
import subprocess
import sys
import tempfile

exe, src = sys.argv[1], sys.argv[2]
with tempfile.TemporaryDirectory() as d:
    out = os.path.join(d, "run")
    subprocess.run([exe, "run", os.path.join(src, "cases/2d/dam_break_1a.toml"), "--out", out, "--quiet",
                    "--set", "time.end=0.04", "--set", "particles.dx=0.025", "--set", "output.frame_interval=0.01"],
                   check=True)
    subprocess.run([sys.executable, os.path.join(src, "tools/plot_run.py"), out, "--ritter"], check=True)
    png = os.path.join(out, "free_surface.png")
    with open(png, "rb") as f:
        head = f.read(8)
    ok = head == b"\x89PNG\r\n\x1a\n" and os.path.getsize(png) > 20000
    print(("1 passed, 0 failed" if ok else "0 passed, 1 failed"), "-", png, os.path.getsize(png))
    sys.exit(0 if ok else 1)
