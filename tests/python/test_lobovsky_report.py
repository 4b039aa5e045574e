#!/usr/bin/env python3
"""tools/lobovsky_report.py through validate_2d_report.py on synthetic run
folders (no simulation): sensor records with a known impact peak (a 0.4 ms
spike on top of a 3 ms pulse) and a known plateau, and gauges with known
arrival times, at two spacings. Checks the peaks (raw and 1 ms mean) and their
t*, the plateau, H1, the arrivals against the experiment's figures, the
flags and the convergence figure."""
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import numpy as np
from checks import check, finish

exe, src = sys.argv[1], sys.argv[2]


g, H, rho = 9.81, 0.3, 1000.0
ts = math.sqrt(g / H)
pref = rho * g * H
# The shipped case (its sensors and gauges), at the spacing of each fake run.
with open(os.path.join(src, "cases", "2d", "lobovsky_2014.toml")) as f:
    CASE = re.sub(r"(?m)^dx = .*$", "dx = {dx}", f.read().replace("{", "{{").replace("}", "}}"))

# The synthetic sensor p*: a plateau of 0.68 from t* = 3, a 3 ms pulse of
# height A at t* = T and a 0.4 ms spike of height S on it.
PEAKS = {1: (2.0, 2.455, 1.0), 2: (1.5, 2.60, 0.4), 3: (1.0, 2.70, 0.3), 4: (0.4, 3.68, 0.0)}


def p_star(k, tstar, scale):
    A, T, S = PEAKS[k]
    t = tstar / ts
    base = np.where(tstar > 3.0, 0.68, 0.0) if k == 1 else np.zeros_like(t)
    return base + scale * (A * np.exp(-0.5 * ((t - T / ts) / 1.5e-3) ** 2) +
                           S * np.exp(-0.5 * ((t - T / ts) / 0.2e-3) ** 2))


def make_run(out, name, dx, scale):
    d = os.path.join(out, "runs", name)
    os.makedirs(d)
    open(os.path.join(d, "case.toml"), "w").write(CASE.format(dx=dx))
    json.dump({"status": "completed", "fluid_particles": 100, "boundary_particles": 10, "wall_seconds": 1.0},
              open(os.path.join(d, "summary.json"), "w"))
    t = np.arange(0, 7.0 / ts, 5e-5)
    with open(os.path.join(d, "sensors.csv"), "w") as f:
        f.write("time_s," + ",".join(f"sensor{k}_Pa" for k in range(1, 5)) + "\n")
        cols = [p_star(k, t * ts, scale) * pref for k in range(1, 5)]
        for i in range(len(t)):
            f.write(f"{t[i]:.9g}," + ",".join(f"{c[i]:.8g}" for c in cols) + "\n")
    # Gauges: H1 falls linearly 1 -> 0.5 over t* 0..4 (then stays); H2-H4 wet
    # (h/H = 0.1) from t* = 1.04, 1.80 and 2.10.
    tg = np.arange(0, 7.0 / ts, 0.0025)
    tgs = tg * ts
    h1 = np.where(tgs < 4, 1 - 0.125 * tgs, 0.5) * H
    wet = {"H2": 1.04, "H3": 1.80, "H4": 2.10}
    with open(os.path.join(d, "gauges.csv"), "w") as f:
        f.write("time_s,H1_m,H2_m,H3_m,H4_m\n")
        for i in range(len(tg)):
            f.write(f"{tg[i]:.9g},{h1[i]:.6g}," + ",".join(f"{0.1 * H if tgs[i] >= wet[n] else 0.0:.6g}"
                                                           for n in ("H2", "H3", "H4")) + "\n")


out = tempfile.mkdtemp(prefix="damsph_lobovsky_report_")
make_run(out, "lob_coarse", 0.005, 1.0)
make_run(out, "lob_fine", 0.0035, 1.05)
meta = {"run": "lobovsky", "variant": "modern", "series": "lobovsky", "reference": "lobovsky_2014"}
json.dump({"suite": "2d", "quick": False, "manifest": "synthetic",
           "runs": [{"name": n, "dir": f"runs/{n}", "status": "completed", "sets": [], "meta": meta}
                    for n in ("lob_coarse", "lob_fine")]},
          open(os.path.join(out, "suite.json"), "w"))
r = subprocess.run(["/usr/bin/python3", os.path.join(src, "tools", "validate_2d_report.py"), out],
                   stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
print(r.stdout)
check(r.returncode == 0, f"the report exits 0 (got {r.returncode})")
s = json.load(open(os.path.join(out, "summary.json")))
lob = s.get("lobovsky", {})
check(set(lob.get("runs", {})) == {"lob_coarse", "lob_fine"}, "both runs analysed")
res = lob["runs"]["lob_coarse"]
for k, (A, T, S) in PEAKS.items():
    sk = res["sensors"][str(k)]
    check(abs(sk["peak"] - (A + S)) < 0.01 * (A + S), f"sensor {k}: raw peak {sk['peak']:.3f} = {A + S}")
    check(abs(sk["t_peak"] - T) < 0.002, f"sensor {k}: peak at t* {sk['t_peak']:.4f} = {T}")
    # The 1 ms mean smooths the 0.4 ms spike away and keeps most of the 3 ms pulse.
    check(A * 0.9 < sk["peak_mean_1ms"] < A + 0.5 * S + 1e-9,
          f"sensor {k}: 1 ms mean peak {sk['peak_mean_1ms']:.3f} between 0.9 A and A + S/2")
s2 = res["sensors"]["2"]
check(abs(s2["experiment_peak"] - 1.87) < 1e-12 and abs(s2["experiment_t_peak"] - 2.60) < 1e-12,
      "sensor 2 is compared with the median peak")
check(abs(s2["peak_error_percent"] - 100 * (1.9 / 1.87 - 1)) < 1.5, f"sensor 2 error {s2['peak_error_percent']:.2f} %")
f = res["flags"]
check(f["sensor2_peak_in_band"] and f["sensor2_t_peak_within_0.05"], "sensor 2: 1.9 at t* 2.60 passes")
check(f["sensor1_within_25_percent"], "sensor 1: 3.0 within 25 % of 3.04")
check(f["sensor3_within_20_percent"], "sensor 3: 1.3 within 20 % of 1.54")
check(not f["sensor4_within_20_percent"], "sensor 4: 0.4 is not within 20 % of 0.60")
pl = res["plateau"]
check(len(pl) == 2 and all(abs(x["p_star"] - 0.68) < 1e-6 for x in pl), f"plateau 0.68 at t* 4 and 5 ({pl})")
h1 = {x["t_star"]: x["h_over_H"] for x in res["H1"]}
check(all(abs(h1[t] - (1 - 0.125 * t)) < 1e-3 for t in (1.0, 2.0, 3.0, 4.0)), f"H1 read at the data's times ({h1})")
ar = res["arrival"]
check(abs(ar["H2"]["t_star"] - 1.04) < 0.02 and ar["H2"]["error"] == 0.0, f"H2 arrives inside the range ({ar['H2']})")
check(abs(ar["H3"]["error"] - (1.80 - 1.70)) < 0.02, f"H3 arrives 0.10 late ({ar['H3']})")
check(abs(ar["H4"]["error"] - (2.10 - 2.17)) < 0.02, f"H4 arrives 0.07 early ({ar['H4']})")
conv = lob["convergence"]
check(abs(conv["sensor2_change_percent"] - 5.0) < 0.5 and conv["sensor2_converged"],
      f"peaks 5 % apart count as converged ({conv.get('sensor2_change_percent')})")
check("lobovsky_sensors.png" in s["plots"] and os.path.getsize(os.path.join(out, "lobovsky_sensors.png")) > 10000,
      "lobovsky_sensors.png written")
html = open(os.path.join(out, "report.html")).read()
check("Lobovsky" in html and "FAIL" in html and "pass" in html, "the report has the section and its flags")
finish()
