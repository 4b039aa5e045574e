#!/usr/bin/env python3
"""Report of `damsph validate 3d`: the study's column runs (3D-1 square,
3D-2 cylinder, 3D-3 45-degree column) against the Yeh & Petroff experiment.

Reads DIR/suite.json and each run folder (forces.csv, probes.csv, frames),
writes DIR/report.html, DIR/summary.json and PNGs:
  force_<shape>.png     streamwise force on the column against time, every
                        resolution of that shape, with the experiment;
  velocity.png          probe velocity (x = 0.814 m, z = 0.026 m);
  slices_<run>.png      a horizontal slice and a vertical section at
                        t = 0.3, 0.4, 0.5, 0.6, 0.8, 1.0 s, coloured by speed,
                        with velocity vectors.

Force measures (documented in docs/validation.md):
  peak       the largest streamwise force Fx after a centred moving average
             over `smooth` = 0.02 s (SPH force histories carry acoustic
             noise at the sound-crossing frequency; the raw maximum is also
             listed);
  t_peak     its time;
  RMS        root-mean-square difference between the smoothed force and the
             experiment binned on 0.01 s, over 0.3 <= t <= 1.5 s.
"""
import csv
from html import escape
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import comparison_checks as cc  # noqa: E402
import report_page as rp  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data", "validation", "yeh_petroff_column")
SNAP_TIMES = [0.3, 0.4, 0.5, 0.6, 0.8, 1.0]
SMOOTH = 0.02  # s, moving-average window for the peak
RMS_WINDOW = (0.3, 1.5)  # s
PROBE = (0.814, 0.30, 0.026)  # m
STUDY = {"peak_time_s": 0.35, "note": "peak at about 0.35 s, above the experiment's peak"}
SHAPES = {"square": "3D-1 square column", "cylinder": "3D-2 cylinder", "column45": "3D-3 column at 45°"}


def experiment_force():
    """(t, F) of both digitisations, sorted by time."""
    pts = []
    with open(os.path.join(DATA, "force_digitised_pysph.csv")) as f:
        for r in csv.DictReader(f):
            pts.append((float(r["t_s"]), float(r["F_N"])))
    with open(os.path.join(DATA, "anuga_for_exp_force.txt")) as f:
        for line in f:
            p = line.split()
            if len(p) >= 2:
                pts.append((float(p[0]), float(p[1])))
    pts.sort()
    a = np.array(pts)
    return a[:, 0], a[:, 1]


def experiment_binned(bin_width=0.01):
    """Experiment force averaged in bins of bin_width: (centres, mean) of non-empty bins."""
    t, F = experiment_force()
    edges = np.arange(0.0, t.max() + bin_width, bin_width)
    idx = np.digitize(t, edges) - 1
    c, m = [], []
    for k in range(len(edges) - 1):
        sel = idx == k
        if sel.any():
            c.append(0.5 * (edges[k] + edges[k + 1]))
            m.append(F[sel].mean())
    return np.array(c), np.array(m)


def experiment_peak():
    c, m = experiment_binned(0.02)
    k = int(np.argmax(m))
    return float(m[k]), float(c[k])


def experiment_velocity():
    pts = []
    with open(os.path.join(DATA, "velocity_digitised_pysph.csv")) as f:
        for r in csv.DictReader(f):
            pts.append((float(r["t_s"]), float(r["u_m_per_s"])))
    pts.sort()
    a = np.array(pts)
    return a[:, 0], a[:, 1]


def unit_columns(reader, *names):
    """Headers of the quantities `names` with their units ("Fx" -> "Fx_N"; a
    bare "Fx", as older run folders have, is taken as well)."""
    fields = reader.fieldnames or []
    return [next((f for f in fields if f == n or f.startswith(n + "_")), n) for n in names]


def read_body_force(path, body="column"):
    """(t, Fx, Fy) of one body from forces.csv."""
    t, fx, fy = [], [], []
    with open(path, newline="") as f:
        rows = csv.DictReader(f)
        ct, cx, cy = unit_columns(rows, "time", "Fx", "Fy")
        for r in rows:
            if r["obstacle"] == body:
                t.append(float(r[ct]))
                fx.append(float(r[cx]))
                fy.append(float(r[cy]))
    return np.array(t), np.array(fx), np.array(fy)


def smooth(t, y, window):
    """Centred moving average over `window` seconds (uniform samples assumed)."""
    if len(t) < 3 or window <= 0:
        return y.copy()
    dt = np.median(np.diff(t))
    n = max(1, int(round(window / dt)))
    if n <= 1:
        return y.copy()
    k = np.ones(n) / n
    pad = n // 2
    yp = np.concatenate([np.full(pad, y[0]), y, np.full(n - 1 - pad, y[-1])])
    return np.convolve(yp, k, mode="valid")


def lowpass(t, y, fc):
    """Zero-phase low-pass: a first-order filter with cut-off fc (Hz) run
    forwards and backwards (plots only; the files keep the raw series)."""
    if fc <= 0 or len(t) < 3:
        return y.copy()
    dt = np.median(np.diff(t))
    a = np.exp(-2 * np.pi * fc * dt)

    def once(v):
        o = np.empty_like(v)
        acc = v[0]
        for i, x in enumerate(v):
            acc = a * acc + (1 - a) * x
            o[i] = acc
        return o

    return once(once(y)[::-1])[::-1]


ONSET_N = 5.0  # N: the front has reached the column
IMPACT_S = 0.04  # s after the onset: the impact (water-hammer) spike
MEAN_WINDOW = (0.5, 1.2)  # s: the quasi-steady load


def measures(t, f):
    """Force measures of one smoothed history f(t) (the experiment's too):
    onset (first time above ONSET_N), the impact peak in the IMPACT_S after
    it, the peak after the impact up to 0.8 s, and the mean over MEAN_WINDOW."""
    m = {}
    above = np.flatnonzero(f > ONSET_N)
    if len(above) == 0:
        return m
    t0 = t[above[0]]
    m["onset_s"] = float(t0)
    sel = (t >= t0) & (t <= t0 + IMPACT_S)
    k = np.flatnonzero(sel)[np.argmax(f[sel])]
    m["impact_peak_N"], m["impact_time_s"] = float(f[k]), float(t[k])
    sel = (t > t0 + IMPACT_S) & (t <= 0.8)
    if sel.any():
        k = np.flatnonzero(sel)[np.argmax(f[sel])]
        m["post_peak_N"], m["post_time_s"] = float(f[k]), float(t[k])
    sel = (t >= MEAN_WINDOW[0]) & (t <= MEAN_WINDOW[1])
    if sel.any():
        m["mean_N"] = float(f[sel].mean())
    return m


def force_measures(t, fx):
    """peak, t_peak, raw peak, RMS error against the binned experiment over
    RMS_WINDOW, and the onset / impact / post-impact / mean measures."""
    fs = smooth(t, fx, SMOOTH)
    k = int(np.argmax(fs))
    c, m = experiment_binned()
    sel = (c >= RMS_WINDOW[0]) & (c <= RMS_WINDOW[1]) & (c <= t.max())
    rms = float(np.sqrt(np.mean((np.interp(c[sel], t, fs) - m[sel]) ** 2))) if sel.any() else float("nan")
    out = {"peak_N": float(fs[k]), "t_peak_s": float(t[k]), "raw_peak_N": float(fx.max()), "rms_N": rms}
    out.update(measures(t, fs))
    return out


def experiment_measures():
    c, m = experiment_binned()
    return measures(c, smooth(c, m, SMOOTH))


def read_probe(path, name="upstream"):
    t, u, wet = [], [], []
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        rows = csv.DictReader(f)
        ct, cu = unit_columns(rows, "time", "vx")
        for r in rows:
            if r["probe"] == name:
                t.append(float(r[ct]))
                u.append(float(r[cu]))
                wet.append(int(r["wet"]))
    return np.array(t), np.array(u), np.array(wet, dtype=bool)


def plot_slices(run_dir, png, title):
    """Horizontal slice (a slab near z = 0.02 m) and vertical section (a slab
    at the probe's y) at the snapshot times, coloured by speed."""
    import damsph_frames as dfr

    case = dfr.read_case(run_dir)
    dx = case["particles"]["dx"]
    if not os.path.exists(os.path.join(run_dir, "frames.pvd")):  # a run with output.frames = false
        return False
    frames = dfr.frame_list(run_dir)
    picks = []
    for ts in SNAP_TIMES:
        best = min(frames, key=lambda f: abs(f[0] - ts)) if frames else None
        if best and abs(best[0] - ts) < 0.51 * max(case["output"]["frame_interval"], 1e-9) + 1e-9:
            picks.append((ts, best))
    if not picks:
        return False
    fig, axes = plt.subplots(len(picks), 2, figsize=(12, 2.3 * len(picks)), constrained_layout=True, squeeze=False)
    lo, hi = case["tank"]["min"], case["tank"]["max"]
    sc = None
    for row, (ts, (t, path)) in enumerate(picks):
        fr = dfr.read_frame(path)
        x = fr["points"]
        v = fr["velocity"]
        speed = np.linalg.norm(v, axis=1)
        fluid = fr["kind"] == 0
        solid = ~fluid
        zc = max(0.02, 1.5 * dx)
        for col, (sel_f, sel_s, a, b, label) in enumerate([
            (fluid & (np.abs(x[:, 2] - zc) < 0.75 * dx), solid & (np.abs(x[:, 2] - zc) < 0.75 * dx), 0, 1,
             f"horizontal slice z = {zc:.3f} m"),
            (fluid & (np.abs(x[:, 1] - PROBE[1]) < 0.75 * dx), solid & (np.abs(x[:, 1] - PROBE[1]) < 0.75 * dx), 0, 2,
             f"vertical section y = {PROBE[1]:.2f} m"),
        ]):
            ax = axes[row][col]
            ax.scatter(x[sel_s, a], x[sel_s, b], s=2, c="0.6", lw=0)
            sc = ax.scatter(x[sel_f, a], x[sel_f, b], s=4, c=speed[sel_f], cmap="viridis", vmin=0, vmax=3.5, lw=0)
            step = max(1, int(sel_f.sum() // 400))
            idx = np.flatnonzero(sel_f)[::step]
            if len(idx):
                ax.quiver(x[idx, a], x[idx, b], v[idx, a], v[idx, b], scale=60, width=0.002, color="k", alpha=0.6)
            ax.set_xlim(lo[a], hi[a])
            ax.set_ylim(lo[b], hi[b] if b == 1 else 0.4)
            ax.set_aspect("equal")
            ax.set_xlabel("x (m)")
            ax.set_ylabel("y (m)" if b == 1 else "z (m)")
            ax.set_title(f"{title}: t = {t:.2f} s, {label}", fontsize=9)
    if sc is not None:
        fig.colorbar(sc, ax=axes, label="speed (m/s)", shrink=0.6)
    fig.savefig(png, dpi=90)
    plt.close(fig)
    return True


def main(out):
    with open(os.path.join(out, "suite.json")) as f:
        suite = json.load(f)
    te, Fe = experiment_force()
    exp_peak, exp_tpeak = experiment_peak()
    rows, problems, checked = [], [], []
    by_shape = {}
    for r in suite["runs"]:
        meta = r.get("meta", {})
        d = os.path.join(out, r["dir"])
        row = {"run": r["name"], "shape": meta.get("shape", "?"), "settings": meta.get("settings", "?"),
               "status": r["status"]}
        try:
            import damsph_frames as dfr

            case = dfr.read_case(d)
            # The runs of one shape and settings are its resolution series (force_<shape>.png).
            checked.append({"name": r["name"], "series": f"{row['shape']} {row['settings']}", "case": case})
            row["dx_m"] = case["particles"]["dx"]
            t, fx, fy = read_body_force(os.path.join(d, "forces.csv"))
            if len(t) < 3:
                raise RuntimeError("no column force rows")
            row.update(force_measures(t, fx))
            row["peak_error_pct"] = 100 * (row["peak_N"] - exp_peak) / exp_peak
            row["t_peak_error_s"] = row["t_peak_s"] - exp_tpeak
            row["end_time_s"] = float(t.max())
            row["lowpass_hz"] = float(case.get("output", {}).get("force_lowpass_hz", 0) or 0)
            by_shape.setdefault(row["shape"], []).append((row, t, fx))
        except Exception as e:  # a failed or missing run is reported, not fatal
            problems.append(f"{r['name']}: {e}")
        rows.append(row)

    # Force against time, per shape.
    pngs = []
    for shape, runs in by_shape.items():
        fig, ax = plt.subplots(figsize=(8, 4), constrained_layout=True)
        ax.plot(te, Fe, ".", ms=2.5, color="0.45", label="experiment (Yeh & Petroff, two digitisations)")
        for row, t, fx in sorted(runs, key=lambda x: -x[0].get("dx_m", 0)):
            fc = row.get("lowpass_hz", 0)
            curve = lowpass(t, fx, fc) if fc > 0 else smooth(t, fx, SMOOTH)
            how = f"low-pass {fc:g} Hz" if fc > 0 else f"{SMOOTH} s average"
            ax.plot(t, curve, lw=1.2, label=f"damsph {row['settings']}, dx = {row.get('dx_m', '?')} m ({how})")
        ax.axvline(STUDY["peak_time_s"], color="r", ls=":", lw=1, label="study's SPH peak time (0.35 s)")
        ax.set_xlabel("time since the gate opened (s)")
        ax.set_ylabel("streamwise force on the column Fx (N)")
        ax.set_xlim(0, 1.6)
        ax.set_title(SHAPES.get(shape, shape))
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        png = f"force_{shape}.png"
        fig.savefig(os.path.join(out, png), dpi=110)
        plt.close(fig)
        pngs.append(png)

    # Probe velocity.
    fig, ax = plt.subplots(figsize=(8, 3.6), constrained_layout=True)
    tv, uv = experiment_velocity()
    ax.plot(tv, uv, ".", ms=3, color="0.45", label="experiment (time from the front's arrival)")
    any_probe = False
    for r in suite["runs"]:
        pr = read_probe(os.path.join(out, r["dir"], "probes.csv"))
        if pr is None or not pr[2].any():
            continue
        t, u, wet = pr
        t0 = t[np.argmax(wet)]
        ax.plot(t[wet] - t0, u[wet], lw=1, label=f"{r['name']} (front arrives at {t0:.3f} s)")
        any_probe = True
    ax.set_xlabel("time since the front reached the probe (s)")
    ax.set_ylabel("streamwise velocity u (m/s)")
    ax.set_title("velocity at x = 0.814 m, y = 0.30 m, z = 0.026 m (dry samples left out)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.savefig(os.path.join(out, "velocity.png"), dpi=110)
    plt.close(fig)
    if any_probe:
        pngs.append("velocity.png")

    # Slices: the finest run of each shape.
    for shape, runs in by_shape.items():
        row = min(runs, key=lambda x: x[0].get("dx_m", 1))[0]
        png = f"slices_{row['run']}.png"
        try:
            if plot_slices(os.path.join(out, "runs", row["run"]), os.path.join(out, png),
                           SHAPES.get(shape, shape)):
                pngs.append(png)
        except Exception as e:
            problems.append(f"{row['run']} slices: {e}")

    summary = {"suite": "3d", "quick": suite.get("quick", False),
               "experiment": dict({"peak_N": exp_peak, "t_peak_s": exp_tpeak,
                                   "note": "binned mean of both digitisations, 0.02 s bins"}, **experiment_measures()),
               "study": STUDY, "smooth_s": SMOOTH, "rms_window_s": list(RMS_WINDOW), "runs": rows,
               "problems": problems, "warnings": cc.comparison_warnings(checked, "the experiment")}
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)

    def fmt(v, p=3):
        return f"{v:.{p}f}" if isinstance(v, float) else ("" if v is None else str(v))

    table = ["<table border=1 cellpadding=4><tr><th>run</th><th>shape</th><th>settings</th><th>dx (m)</th>"
             "<th>status</th><th>peak Fx (N)</th><th>t of peak (s)</th><th>raw max (N)</th>"
             "<th>peak error</th><th>RMS 0.3–1.5 s (N)</th><th>onset (s)</th><th>peak after the impact (N)</th>"
             "<th>its time (s)</th><th>mean 0.5–1.2 s (N)</th></tr>"]
    for r in rows:
        table.append("<tr>" + "".join(f"<td>{x}</td>" for x in [
            r["run"], r["shape"], r["settings"], fmt(r.get("dx_m"), 4), r["status"], fmt(r.get("peak_N"), 1),
            fmt(r.get("t_peak_s"), 3), fmt(r.get("raw_peak_N"), 1),
            (fmt(r.get("peak_error_pct"), 1) + " %") if "peak_error_pct" in r else "",
            fmt(r.get("rms_N"), 2), fmt(r.get("onset_s"), 3), fmt(r.get("post_peak_N"), 1),
            fmt(r.get("post_time_s"), 3), fmt(r.get("mean_N"), 1)]) + "</tr>")
    em = experiment_measures()
    table.append(f"<tr><td>experiment</td><td>square</td><td>Yeh &amp; Petroff</td><td></td><td></td>"
                 f"<td>{exp_peak:.1f}</td><td>{exp_tpeak:.3f}</td><td></td><td></td><td></td>"
                 f"<td>{fmt(em.get('onset_s'), 3)}</td><td>{fmt(em.get('post_peak_N'), 1)}</td>"
                 f"<td>{fmt(em.get('post_time_s'), 3)}</td><td>{fmt(em.get('mean_N'), 1)}</td></tr>")
    table.append("<tr><td>reference study (SPHysics)</td><td>square</td><td>study</td><td>0.0225</td><td></td>"
                 "<td>above the experiment</td><td>≈ 0.35</td><td></td><td></td><td></td><td></td><td></td>"
                 "<td></td><td></td></tr></table>")
    html = ["<h1>damsph validate 3d: dam break against a column (Yeh &amp; Petroff)</h1>",
            f"<p>Tier: {'quick (coarse spacings)' if suite.get('quick') else 'full'}. "
            f"Peak: the largest streamwise force after a {SMOOTH} s moving average; RMS: against the experiment "
            f"binned on 0.01 s over {RMS_WINDOW[0]}–{RMS_WINDOW[1]} s. The experiment's force is that of the "
            "square column; the cylinder and the 45° column are compared with it only to show how the shape "
            "changes the load (the study's finding: the square column reflects the highest wave, the 45° "
            "column the lowest).</p>", "".join(table)]
    if problems:
        html.append("<h2>Problems</h2><ul>" + "".join(f"<li>{p}</li>" for p in problems) + "</ul>")
    html.append("<h2>Comparisons that say little</h2><ul>"
                + ("".join(f"<li class=warn>{escape(w)}</li>" for w in summary["warnings"]) or "<li>none</li>")
                + "</ul>")
    for p in pngs:
        html.append(f"<h3>{p}</h3><img src='{p}' style='max-width:100%'>")
    rp.write_page(os.path.join(out, "report.html"), "damsph validate 3d", html)
    for w in summary["warnings"]:
        print("validate_3d_report: warning: " + w, file=sys.stderr)
    print(f"validate 3d report: {len(rows)} runs, {len(problems)} problems")
    for r in rows:
        if "peak_N" in r:
            print(f"  {r['run']:<34} dx {r['dx_m']:<7} peak {r['peak_N']:6.1f} N at {r['t_peak_s']:.3f} s "
                  f"(raw {r['raw_peak_N']:.1f}), RMS {r['rms_N']:.2f} N, onset {r.get('onset_s', float('nan')):.3f} s, "
                  f"after impact {r.get('post_peak_N', float('nan')):.1f} N at {r.get('post_time_s', float('nan')):.3f} s, "
                  f"mean {r.get('mean_N', float('nan')):.1f} N")
    print("  experiment: " + ", ".join(f"{k} {v:.3f}" for k, v in experiment_measures().items()))
    return 0 if not problems else 1


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: validate_3d_report.py DIR")
    sys.exit(main(sys.argv[1]))
