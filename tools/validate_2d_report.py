#!/usr/bin/env python3
"""Report of `damsph validate 2d`: reads DIR/suite.json and the run folders
DIR/runs/<name>/, then writes DIR/report.html, DIR/summary.json and PNG plots:

- water-depth profiles of runs 1a / 1b against Ritter / Stoker at
  t = 0.25, 0.5, 0.75, 1.0 s, and the resolution study of run 1a at 0.44 s
  and 0.8 s with the error against dx (convergence);
- the surge front of run 2's column before the obstacle against Martin &
  Moyce (1952) and Koshizuka & Oka (1996);
- the gauge series of every run;
- snapshots coloured by speed at the study's times for runs 2 and 5;
- runs 2-5, whose experimental numbers are not public: the profiles of each
  resolution series and their differences from the finest run;
- the table of run, spacing, eq. 4-1, RMS and the study's own error;
- the Lobovsky et al. (2014) wall-impact runs: sensor peaks, plateau, the
  reservoir level and arrival times against the experiment, with the
  targets as flags (tools/lobovsky_report.py).

Errors (tools/profile_errors.py) are taken over the wave region behind the
analytic front: model profile points with x0 - c0 t <= x <= x_front(t)
(c0 = sqrt(g h0), x_front = x0 + 2 c0 t for Ritter, x0 + S t, the bore, for
Stoker) where the reference depth exceeds 5 % of h0. The still water
upstream of the rarefaction is left out (it would dilute the error with
exact points) and so is the thin tip of the dry-bed wave, where the
shallow-water solution tends to zero depth and a relative error has no
meaning. `eq41_flume` in summary.json takes the same points from the
upstream wall instead.

Exit code 0 when every run of the suite completed and was reported, 1 when
something is missing (the report is still written and says what)."""
import csv
import html
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

TOOLS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, TOOLS)
import comparison_checks as cc  # noqa: E402
import dam_break_refs as refs  # noqa: E402
import lobovsky_report as lr  # noqa: E402
import profile_errors as pe  # noqa: E402
import report_page as rp  # noqa: E402

STUDY_ERRORS = os.path.join(TOOLS, "..", "data", "study", "study_errors_2d.csv")
PROFILE_TIMES = [0.25, 0.5, 0.75, 1.0]   # s, the profiles compared in the report
RESOLUTION_TIMES = [0.44, 0.8]           # s, the study's resolution and kernel studies
SNAPSHOT_TIMES = {"2": [0.1, 0.2, 0.3, 0.4, 0.5, 1.0], "5": [0.25, 0.55, 0.92, 1.14]}  # s
WET_FRACTION = 0.05                      # reference depth above this fraction of h0 counts as wetted
TIME_MATCH = 0.02                        # s, a profile within this of a target time stands for it


def read_csv_columns(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    return {k: np.array([float(r[k]) if r[k] not in ("", "null") else math.nan for r in rows]) for k in rows[0]}


def read_toml(path):
    import tomllib

    with open(path, "rb") as f:
        return tomllib.load(f)


# --- a run folder ------------------------------------------------------------

def load_run(out, entry, problems):
    """dict with the run's name, meta, case, summary and profiles; None values where missing."""
    folder = os.path.join(out, entry.get("dir", os.path.join("runs", entry["name"])))
    run = {"name": entry["name"], "meta": entry.get("meta", {}), "folder": folder, "case": None,
           "summary": None, "profiles": [], "status": "missing"}
    try:
        with open(os.path.join(folder, "summary.json")) as f:
            run["summary"] = json.load(f)
        run["status"] = run["summary"].get("status", "?")
    except (OSError, ValueError):
        problems.append(f"{entry['name']}: no summary.json (not run yet; run `damsph validate` again to resume)")
        return run
    if run["status"] != "completed":
        problems.append(f"{entry['name']}: status {run['status']} ({run['summary'].get('reason', '')})")
    try:
        run["case"] = read_toml(os.path.join(folder, "case.toml"))
    except (OSError, ValueError) as e:
        problems.append(f"{entry['name']}: cannot read case.toml ({e})")
        return run
    pdir = os.path.join(folder, "profiles")
    if os.path.isdir(pdir):
        for fn in sorted(os.listdir(pdir)):
            if fn.startswith("profile_") and fn.endswith(".csv"):
                try:
                    run["profiles"].append(pe.read_profile(os.path.join(pdir, fn)))
                except (OSError, ValueError) as e:
                    problems.append(f"{entry['name']}: {e}")
    return run


def dx_of(run):
    return run["case"]["particles"]["dx"] if run["case"] else math.nan


def particles_of(run):
    s = run["summary"] or {}
    return (s.get("fluid_particles") or 0) + (s.get("boundary_particles") or 0)


def profile_at(run, t):
    """(t, x, depth) of the run's profile nearest t, or None if none is within TIME_MATCH."""
    best = min(run["profiles"], key=lambda p: abs(p[0] - t), default=None)
    return best if best is not None and abs(best[0] - t) <= TIME_MATCH else None


# --- dam-break references ----------------------------------------------------

def dam_break_setup(case):
    """(x0, h0, h1, g): gate position, upstream depth, downstream bed depth, gravity."""
    blk = case["fluid"][0]
    x0, h0 = blk["max"][0], blk["max"][-1] - blk["min"][-1]
    h1 = (case.get("wet_bed") or {}).get("depth", 0.0) or 0.0
    g = case["physics"].get("gravity", 9.81)
    if isinstance(g, list):
        g = abs(g[-1])
    return x0, h0, h1, abs(g)


def reference_profile(x, t, setup):
    x0, h0, h1, g = setup
    return refs.dam_break_reference(x, t, x0, h0, h1, g)


def wave_region(t, setup):
    """[x_start, x_front] of the wave at t: the rarefaction head to the analytic front."""
    x0, h0, h1, g = setup
    c0 = math.sqrt(g * h0)
    front = x0 + 2 * c0 * t if h1 <= 0 else x0 + refs.stoker_state(h0, h1, g)[2] * t
    return x0 - c0 * t, front


def profile_errors_vs_reference(prof, setup, tank_start=0.0):
    """Errors of one profile against the analytic solution at the profile's own time."""
    t, x, h = prof
    ref = reference_profile(x, t, setup)
    lo, hi = wave_region(t, setup)
    thr = WET_FRACTION * setup[1]
    e = pe.errors(x, h, x, ref, x_range=(lo, hi), threshold=thr)
    ef = pe.errors(x, h, x, ref, x_range=(tank_start, hi), threshold=thr)
    e["eq41_flume"] = ef["eq41"]
    e["t"] = t
    e["x_range"] = [lo, hi]
    return e


# --- surge front of the column collapse --------------------------------------

def front_position(points_x, x_start, dx):
    """Leading edge of the water connected to the column: walking x bins of
    width dx from the back wall, the right edge of the last non-empty bin
    before the first empty one (a droplet thrown ahead does not count)."""
    if len(points_x) == 0:
        return math.nan
    edges = np.arange(x_start, points_x.max() + 2 * dx, dx)
    counts, _ = np.histogram(points_x, bins=edges)
    empty = np.nonzero(counts == 0)[0]
    last = (empty[0] - 1) if len(empty) else len(counts) - 1
    return float(edges[last + 1]) if last >= 0 else math.nan


def front_series(run):
    """(t, front x) from the run's frames, while the front is short of the first obstacle."""
    import damsph_frames as dfr

    if not os.path.exists(os.path.join(run["folder"], "frames.pvd")):
        return np.array([]), np.array([])
    case = run["case"]
    dx = case["particles"]["dx"]
    x_start = case["tank"]["min"][0]
    stop = min([o["min"][0] for o in case.get("obstacle", []) if "min" in o] or [case["tank"]["max"][0]])
    ts, xs = [], []
    for t, path in dfr.frame_list(run["folder"]):
        fr = dfr.read_frame(path, blocks=("fluid",))
        xf = front_position(fr["points"][fr["kind"] == 0, 0], x_start, dx)
        if xf >= stop - dx:
            break
        ts.append(t)
        xs.append(xf)
    return np.array(ts), np.array(xs)


def front_errors(T, Z, data):
    """eq. 4-1 and RMS of the model front Z(T) against each data set, at the data's T inside the model's range."""
    out = {}
    for label, (Td, Zd) in data.items():
        keep = (Td >= T.min()) & (Td <= T.max()) if len(T) > 1 else np.zeros(len(Td), bool)
        if not keep.any():
            continue
        zm = np.interp(Td[keep], T, Z)
        out[label] = {"eq41": float(np.mean(np.abs(zm - Zd[keep]) / Zd[keep]) * 100),
                      "rms": float(np.sqrt(np.mean((zm - Zd[keep]) ** 2))), "n": int(keep.sum())}
    return out


# --- plots -------------------------------------------------------------------

def label_of(run):
    v = run["meta"].get("variant", "study")
    return f"{run['name']} (dx = {dx_of(run):g} m{', modern' if v == 'modern' else ''})"


def plot_profiles_vs_reference(runs, times, setup, title, ref_name, png):
    n = len(times)
    fig, axes = plt.subplots(n, 1, figsize=(9, 2.6 * n), constrained_layout=True, squeeze=False)
    x0, h0, _, _ = setup
    for ax, target in zip(axes[:, 0], times):
        xr = np.linspace(x0 - 3.0, x0 + 4.0, 1401)
        ax.plot(xr, reference_profile(xr, target, setup), "k--", lw=1.5, label=f"{ref_name} (t = {target:g} s)")
        for r in runs:
            p = profile_at(r, target)
            if p is not None:
                ax.plot(p[1], p[2], lw=1.1, label=f"{label_of(r)}, t = {p[0]:.3f} s")
        ax.set_xlim(xr[0], xr[-1])
        ax.set_ylim(0, 1.15 * h0)
        ax.set_xlabel("x along the flume (m)")
        ax.set_ylabel("water depth (m)")
        ax.set_title(f"{title}, t = {target:g} s")
        ax.legend(fontsize=7, loc="upper right")
    fig.savefig(png, dpi=100)
    plt.close(fig)


def observed_order(dx, err):
    """Least-squares slope of log(error) against log(dx); None with fewer than two spacings."""
    ok = [(d, e) for d, e in zip(dx, err) if d > 0 and e is not None and e > 0 and math.isfinite(e)]
    if len(set(d for d, _ in ok)) < 2:
        return None
    return float(np.polyfit(np.log([d for d, _ in ok]), np.log([e for _, e in ok]), 1)[0])


def plot_convergence(series_rows, png):
    """series_rows: {label: [(dx, eq41, rms)]}."""
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullLocator

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.8), constrained_layout=True)
    all_dx = set()
    for label, rows in series_rows.items():
        rows = sorted(r for r in rows if not math.isnan(r[1]))
        if not rows:
            continue
        d = [r[0] for r in rows]
        all_dx.update(d)
        p = observed_order(d, [r[1] for r in rows])
        a1.plot(d, [r[1] for r in rows], "o-", label=label + (f" (order {p:.2f})" if p is not None else ""))
        a2.plot(d, [r[2] for r in rows], "o-", label=label)
    for ax, yl in ((a1, "eq. 4-1 mean relative error (%)"), (a2, "RMS depth error (m)")):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_major_locator(FixedLocator(sorted(all_dx)))
        ax.xaxis.set_minor_locator(NullLocator())
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        ax.yaxis.set_minor_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        ax.set_xlabel("particle spacing dx (m)")
        ax.set_ylabel(yl)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    a1.set_title("error against the analytic solution vs dx")
    a2.set_title("RMS error vs dx")
    fig.savefig(png, dpi=100)
    plt.close(fig)


def plot_front(fronts, data, a, png):
    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    marks = ["o", "s", "^", "v"]
    for k, (label, (Td, Zd)) in enumerate(data.items()):
        ax.plot(Td, Zd, marks[k % len(marks)], mfc="none", label=label)
    for label, (T, Z) in fronts.items():
        ax.plot(T, Z, "-", lw=1.5, label=label)
    ax.axhline(0.292 / a, color="grey", ls=":", lw=1)
    ax.text(0.05, 0.292 / a + 0.05, "obstacle's upstream face", fontsize=7, color="grey")
    tmax = max([T.max() for T, _ in fronts.values()] + [1.0])
    ax.set_xlim(0, 2 * tmax)  # the data beyond, where the obstacle has stopped the model's front, is off
    ax.set_ylim(0.8, 2.4 * 0.292 / a)
    ax.set_xlabel("T = t sqrt(2 g / a) (-)")
    ax.set_ylabel("Z = x_front / a (-)")
    ax.set_title(f"surge front of the column (a = {a:g} m) before the obstacle")
    ax.legend(fontsize=7)
    fig.savefig(png, dpi=100)
    plt.close(fig)


def plot_gauges(runs, title, png, setup=None, ref_name=""):
    """Depth at each gauge over time for every run; with `setup`, the analytic solution dashed."""
    series = []
    for r in runs:
        path = os.path.join(r["folder"], "gauges.csv")
        if os.path.exists(path):
            cols = read_csv_columns(path)
            # Headers carry units (time_s, NAME_m); older folders have none.
            cols = {("time" if k == "time_s" else k[:-2] if k.endswith("_m") else k): v for k, v in cols.items()}
            if cols:
                series.append((r, cols))
    if not series:
        return False
    names = [k for k in series[0][1] if k != "time"]
    fig, axes = plt.subplots(len(names), 1, figsize=(8, 1.9 * len(names) + 0.6), sharex=True,
                             constrained_layout=True, squeeze=False)
    gx = {g["name"]: g.get("x", g.get("at", [math.nan])) for g in (series[0][0]["case"] or {}).get("gauge", [])}
    for ax, name in zip(axes[:, 0], names):
        for r, cols in series:
            if name in cols:
                ax.plot(cols["time"], cols[name], lw=1, label=label_of(r))
        x = gx.get(name)
        x = x[0] if isinstance(x, list) else x
        if setup is not None and isinstance(x, (int, float)):
            tt = series[0][1]["time"]
            ax.plot(tt, [float(reference_profile([x], t, setup)[0]) if t > 0 else math.nan for t in tt], "k--",
                    lw=1, label=ref_name)
        ax.set_ylabel("depth (m)")
        ax.set_title(f"gauge {name}" + (f" at x = {x:g} m" if isinstance(x, (int, float)) else ""), fontsize=9)
        ax.legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("time (s)")
    fig.suptitle(title, fontsize=10)
    fig.savefig(png, dpi=100)
    plt.close(fig)
    return True


def plot_snapshots(run, times, png):
    """Fluid coloured by speed at the frames nearest `times`; walls and obstacles grey."""
    import damsph_frames as dfr

    if not os.path.exists(os.path.join(run["folder"], "frames.pvd")):
        return None
    frames = dfr.frame_list(run["folder"])
    if not frames:
        return None
    case = run["case"]
    lo, hi = case["tank"]["min"], case["tank"]["max"]
    picked = [min(frames, key=lambda f: abs(f[0] - t)) for t in times]
    data = [(t, dfr.read_frame(p)) for t, p in picked]
    # Colour scale to the 99.5th percentile: a lone fast droplet would wash out the rest.
    vmax = max(float(np.percentile(np.linalg.norm(fr["velocity"][fr["kind"] == 0], axis=1), 99.5)) for _, fr in data) or 1
    ncol = 3 if len(times) > 4 else 2
    nrow = math.ceil(len(times) / ncol)
    w = 4.2 * ncol
    aspect = (hi[-1] - lo[-1]) / (hi[0] - lo[0])
    fig, axes = plt.subplots(nrow, ncol, figsize=(w, nrow * 4.2 * aspect + 1.0), constrained_layout=True,
                             squeeze=False)
    dx = case["particles"]["dx"]
    size = max(0.3, (72 * 4.2 * dx / (hi[0] - lo[0])) ** 2)
    sc = None
    for ax, (t, fr) in zip(axes.flat, data):
        pts, kind = fr["points"], fr["kind"]
        wall = kind != 0
        ax.scatter(pts[wall, 0], pts[wall, 2], s=size, c="0.55", marker="s", linewidths=0)
        fl = ~wall
        speed = np.linalg.norm(fr["velocity"][fl], axis=1)
        sc = ax.scatter(pts[fl, 0], pts[fl, 2], s=size, c=np.minimum(speed, vmax), cmap="viridis", vmin=0, vmax=vmax,
                        linewidths=0)
        ax.set_aspect("equal")
        ax.set_xlim(lo[0] - 3 * dx, hi[0] + 3 * dx)
        ax.set_ylim(lo[-1] - 3 * dx, hi[-1] + 3 * dx)
        ax.set_title(f"t = {t:.3f} s", fontsize=9)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)")
    for ax in list(axes.flat)[len(data):]:
        ax.axis("off")
    if sc is not None:
        fig.colorbar(sc, ax=axes, shrink=0.8, label="speed |v| (m/s), capped at the 99.5th percentile")
    fig.suptitle(f"{label_of(run)}: snapshots coloured by speed", fontsize=10)
    fig.savefig(png, dpi=90)
    plt.close(fig)
    return [t for t, _ in picked]


def plot_profiles_between(runs, times, title, png):
    n = len(times)
    fig, axes = plt.subplots(n, 1, figsize=(8, 2.3 * n), constrained_layout=True, squeeze=False)
    for ax, target in zip(axes[:, 0], times):
        for r in runs:
            p = profile_at(r, target)
            if p is not None:
                ax.plot(p[1], p[2], lw=1.1, label=f"{label_of(r)}")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("water depth (m)")
        ax.set_title(f"{title}, t = {target:g} s", fontsize=9)
        ax.legend(fontsize=7, loc="upper right")
    fig.savefig(png, dpi=100)
    plt.close(fig)


# --- the report --------------------------------------------------------------

def study_errors():
    out = {}
    if os.path.exists(STUDY_ERRORS):
        with open(STUDY_ERRORS) as f:
            for r in csv.DictReader(f):
                out[r["run"]] = {"dx": float(r["dx_m"]), "c0": float(r["c0_m_s"]), "particles": int(r["particles"]),
                                 "error_percent": float(r["study_error_percent"]) if r["study_error_percent"] else None,
                                 "reference": r["reference"], "compared_with": r["compared_with"]}
    return out


def fmt(v, spec):
    return "–" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, spec)


def nan_to_none(o):
    if isinstance(o, float) and not math.isfinite(o):
        return None
    if isinstance(o, dict):
        return {k: nan_to_none(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [nan_to_none(v) for v in o]
    return o


def comparison_warnings(runs):
    """Runs of one resolution series at the same dx, and water the spacing
    cannot resolve (comparison_checks.py, shared with the 3D report)."""
    return cc.comparison_warnings([{"name": r["name"], "series": r["meta"].get("series"), "case": r["case"]}
                                   for r in runs], "Stoker's solution")


def main():
    if len(sys.argv) != 2:
        print("usage: validate_2d_report.py DIR", file=sys.stderr)
        return 2
    out = sys.argv[1]
    with open(os.path.join(out, "suite.json")) as f:
        suite = json.load(f)
    problems = []
    runs = [load_run(out, e, problems) for e in suite["runs"]]
    by_study = {}
    for r in runs:
        by_study.setdefault(r["meta"].get("run", "?"), []).append(r)
    study = study_errors()
    summary = {"suite": suite.get("suite"), "quick": suite.get("quick"),
               "error_definition": {
                   "eq41": "(1/N) sum |h - h_ref| / h_ref x 100 %, N profile points with "
                           "x0 - c0 t <= x <= x_front(t) and h_ref > 5 % of h0",
                   "eq41_flume": "the same from the upstream wall (x >= tank start) to x_front(t)",
                   "rms": "sqrt((1/N) sum (h - h_ref)^2), m, same points",
                   "max": "max |h - h_ref|, m, same points",
                   "free_surface": "first crossing of the kernel-interpolated fluid fraction 0.5 going up from the "
                                   "bed (src/damsph/output/water_level.hpp)"},
               "runs": {}, "convergence": {}, "fronts": {}, "between_resolutions": {}, "study": study, "plots": [],
               "problems": problems, "warnings": comparison_warnings(runs)}
    html_parts = []

    def add_png(name, caption):
        summary["plots"].append(name)
        html_parts.append(f'<figure><img src="{html.escape(name)}" style="max-width:100%">'
                          f"<figcaption>{html.escape(caption)}</figcaption></figure>")

    for r in runs:
        summary["runs"][r["name"]] = {"run": r["meta"].get("run"), "variant": r["meta"].get("variant", "study"),
                                      "series": r["meta"].get("series"), "reference": r["meta"].get("reference"),
                                      "dx": dx_of(r), "status": r["status"], "particles": particles_of(r),
                                      "wall_seconds": (r["summary"] or {}).get("wall_seconds"), "profiles": []}

    # Runs 1a and 1b: against Ritter and Stoker.
    for key, ref_name, title in (("1a", "Ritter", "run 1a, dry bed"), ("1b", "Stoker", "run 1b, wet bed 0.025 m")):
        rs = [r for r in by_study.get(key, []) if r["case"] and r["profiles"]]
        if not rs:
            continue
        setup = dam_break_setup(rs[0]["case"])
        times = sorted(set(PROFILE_TIMES + (RESOLUTION_TIMES if key == "1a" else [])))
        for r in rs:
            s = summary["runs"][r["name"]]
            for target in times:
                p = profile_at(r, target)
                if p is None:
                    continue
                e = profile_errors_vs_reference(p, dam_break_setup(r["case"]), r["case"]["tank"]["min"][0])
                e["t_target"] = target
                e["reference"] = ref_name
                s["profiles"].append(e)
            main_errs = [e["eq41"] for e in s["profiles"] if e["t_target"] in PROFILE_TIMES]
            s["eq41_mean"] = float(np.nanmean(main_errs)) if main_errs else math.nan
            s["rms_mean"] = float(np.nanmean([e["rms"] for e in s["profiles"] if e["t_target"] in PROFILE_TIMES]
                                             or [math.nan]))
        png = f"profiles_run{key}.png"
        plot_profiles_vs_reference(rs, PROFILE_TIMES, setup, title, ref_name, os.path.join(out, png))
        add_png(png, f"Run {key}: water depth along the flume (fluid fraction 0.5) against {ref_name}'s "
                     "shallow-water solution.")
        series = [r for r in rs if r["meta"].get("series") == f"run{key}"]
        if key == "1a" and series:
            png = "resolution_run1a.png"
            plot_profiles_vs_reference(sorted(series, key=dx_of), RESOLUTION_TIMES, setup,
                                       "run 1a resolution study", ref_name, os.path.join(out, png))
            add_png(png, "Run 1a at each spacing at t = 0.44 s and 0.8 s (the study's resolution study).")
        if len(series) >= 1:
            rows = {}
            for target in (RESOLUTION_TIMES if key == "1a" else []) + PROFILE_TIMES[:2]:
                pts = []
                for r in series:
                    e = next((e for e in summary["runs"][r["name"]]["profiles"] if e["t_target"] == target), None)
                    if e:
                        pts.append((dx_of(r), e["eq41"], e["rms"]))
                if pts:
                    rows[f"run {key}, t = {target:g} s"] = pts
                    pts = sorted(pts)
                    summary["convergence"][f"run{key}_t{target:g}"] = {
                        "points": [{"dx": d, "eq41": q, "rms": m} for d, q, m in pts],
                        "order_eq41": observed_order([p[0] for p in pts], [p[1] for p in pts]),
                        "order_rms": observed_order([p[0] for p in pts], [p[2] for p in pts])}
            summary["_conv_" + key] = rows

    conv = {**summary.pop("_conv_1a", {}), **summary.pop("_conv_1b", {})}
    if conv:
        plot_convergence(conv, os.path.join(out, "convergence.png"))
        add_png("convergence.png", "Error against the analytic solution as the particle spacing falls "
                                   "(log-log; one line per run and time).")

    # Run 2: surge front against the column-collapse experiments.
    rs2 = [r for r in by_study.get("2", []) if r["case"]]
    data = refs.front_data()
    if rs2:
        fronts = {}
        a = rs2[0]["case"]["fluid"][0]["max"][0] - rs2[0]["case"]["fluid"][0]["min"][0]
        g = dam_break_setup(rs2[0]["case"])[3]
        for r in rs2:
            t, xf = front_series(r)
            if len(t) < 2:
                problems.append(f"{r['name']}: fewer than two frames before the front reaches the obstacle")
                continue
            T, Z = t * math.sqrt(2 * g / a), xf / a
            fronts[label_of(r)] = (T, Z)
            fe = front_errors(T, Z, data)
            summary["fronts"][r["name"]] = {"T": T.tolist(), "Z": Z.tolist(), "errors": fe}
        if fronts:
            plot_front(fronts, data, a, os.path.join(out, "front_run2.png"))
            add_png("front_run2.png", "Run 2: surge front (leading edge of the water connected to the column) "
                                      "until it meets the obstacle, against the collapse experiments (n² = 2).")

    # Gauges of every study run.
    for key in sorted(by_study):
        rs = [r for r in by_study[key] if r["case"]]
        ref = {"1a": "Ritter", "1b": "Stoker"}.get(key)
        setup = dam_break_setup(rs[0]["case"]) if rs and ref else None
        if rs and plot_gauges(rs, f"run {key}: water depth at the gauges", os.path.join(out, f"gauges_run{key}.png"),
                              setup, ref):
            add_png(f"gauges_run{key}.png", f"Run {key}: water depth (fluid fraction 0.5) at each gauge over time.")

    # Snapshots of runs 2 and 5.
    for key, times in SNAPSHOT_TIMES.items():
        for r in by_study.get(key, []):
            if not r["case"]:
                continue
            png = f"snapshots_{r['name']}.png"
            got = plot_snapshots(r, times, os.path.join(out, png))
            if got:
                summary["runs"][r["name"]]["snapshot_times"] = got
                add_png(png, f"{r['name']}: the frames nearest the study's snapshot times "
                             f"({', '.join(f'{t:g}' for t in times)} s).")

    # Runs 2-5: between resolutions.
    for key in ("2", "3", "4", "5"):
        series = sorted([r for r in by_study.get(key, []) if r["meta"].get("series") == f"run{key}" and r["profiles"]],
                        key=dx_of)
        if not series:
            continue
        times = [p[0] for p in series[0]["profiles"]]
        png = f"profiles_run{key}.png"
        plot_profiles_between(series + [r for r in by_study[key] if r["meta"].get("variant") == "modern"
                                        and r["profiles"]], times, f"run {key}", os.path.join(out, png))
        add_png(png, f"Run {key}: water-depth profiles at the study's times, each resolution (no public "
                     "experimental numbers: the runs are compared with each other).")
        finest = series[0]
        rows = []
        for r in series[1:]:
            for tf, xf, hf in finest["profiles"]:
                p = profile_at(r, tf)
                if p is None:
                    continue
                e = pe.errors(p[1], p[2], xf, hf, threshold=0.01 * max(hf.max(), 1e-12))
                rows.append({"run": r["name"], "dx": dx_of(r), "against": finest["name"], "against_dx": dx_of(finest),
                             "t": tf, **e})
        summary["between_resolutions"][key] = rows

    # Lobovsky et al. (2014): the wall sensors and gauges against the experiment.
    lobovsky_html = ""
    lob = [r for r in runs if r["meta"].get("run") == "lobovsky" and r["case"]]
    if lob:
        exp = lr.experiment()
        res = {}
        for r in lob:
            a = lr.analyse(r, exp, problems)
            if a is not None:
                res[r["name"]] = a
        conv = lr.flags(res)
        summary["lobovsky"] = {"definitions": lr.DEFINITIONS, "runs": res, "convergence": conv}
        lr.plot(sorted(lob, key=dx_of), res, exp, os.path.join(out, "lobovsky_sensors.png"))
        add_png("lobovsky_sensors.png", "Lobovsky et al. (2014): p* at the four wall sensors (1 ms running mean) "
                                        "and h/H at the gauges against the experiment's figures.")
        lobovsky_html = lr.html_section(res, conv)

    # The table.
    table = []
    for r in runs:
        s = summary["runs"][r["name"]]
        key = s["run"]
        st = study.get(key, {})
        errs = {e["t_target"]: e for e in s["profiles"]}
        cells = []
        for t in PROFILE_TIMES:
            e = errs.get(t)
            cells.append(f"{fmt(e['eq41'], '.1f')} / {fmt(e['rms'] * 1000, '.1f')}" if e else "–")
        notes = []
        if r["name"] in summary["fronts"]:
            fe = summary["fronts"][r["name"]]["errors"]
            notes += [f"front vs {k.split(' (')[0]} ({k.split('(')[-1].rstrip(')')}): eq. 4-1 {v['eq41']:.1f} %"
                      for k, v in fe.items()]
        if key in summary["between_resolutions"]:
            b = [x for x in summary["between_resolutions"][key] if x["run"] == r["name"]]
            if b:
                notes.append(f"profiles vs {b[0]['against']} (dx = {b[0]['against_dx']:g} m): mean eq. 4-1 "
                             f"{np.nanmean([x['eq41'] for x in b]):.1f} %, RMS "
                             f"{np.nanmean([x['rms'] for x in b]) * 1000:.1f} mm")
            elif s["series"] and s["variant"] == "study":
                notes.append("finest of its series (the coarser runs are compared with it)")
        extra = "; ".join(notes)
        table.append((r["name"], key, s["variant"], s["dx"], s["particles"], s["status"], s["wall_seconds"], cells,
                      s.get("eq41_mean"), st.get("error_percent"), st.get("dx"), st.get("compared_with", ""), extra))
    summary["table"] = [{"name": t[0], "run": t[1], "variant": t[2], "dx": t[3], "particles": t[4], "status": t[5],
                         "wall_seconds": t[6], "eq41_mean": t[8], "study_error_percent": t[9], "study_dx": t[10],
                         "note": t[12]} for t in table]

    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(nan_to_none(summary), f, indent=1)

    head = ("<tr><th>run folder</th><th>study run</th><th>numerics</th><th>dx (m)</th><th>particles</th>"
            "<th>status</th><th>wall (s)</th>"
            + "".join(f"<th>t = {t:g} s<br>eq. 4-1 (%) / RMS (mm)</th>" for t in PROFILE_TIMES)
            + "<th>mean eq. 4-1 (%)</th><th>study's error (%) at its dx</th><th>other comparisons</th></tr>")
    rows = []
    for t in table:
        study_cell = f"{fmt(t[9], '.1f')} (dx = {t[10]:g} m, vs {t[11]})" if t[10] else "–"
        rows.append("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in (
            t[0], t[1], t[2], fmt(t[3], 'g'), t[4], t[5], fmt(t[6], '.0f'), *t[7], fmt(t[8], '.1f'), study_cell,
            t[12])) + "</tr>")
    defs = summary["error_definition"]
    prob = "".join(f"<li>{html.escape(p)}</li>" for p in problems) or "<li>none</li>"
    warn = "".join(f"<li class=warn>{html.escape(w)}</li>" for w in summary["warnings"]) or "<li>none</li>"
    doc = f"""<h1>2D validation of the reference study's runs{' (quick tier)' if suite.get('quick') else ''}</h1>
<p>Suite <code>{html.escape(str(suite.get('suite')))}</code>, manifest <code>{html.escape(str(suite.get('manifest')))}</code>.
{'Quick tier: run 1a at the study&#39;s spacing and coarser, the other runs coarser than the study&#39;s, so their errors are larger than at its resolution. ' if suite.get('quick') else ''}</p>
<h2>What is compared</h2>
<ul>
<li>Runs 1a and 1b: the water-depth profiles against the analytic shallow-water dam-break solutions
(Ritter for the dry bed, Stoker for the wet bed h1 = 0.025 m). The study compared with the experiment of
Ozmen-Cagatay &amp; Kocaman (2010), whose profiles are not public, so its error and ours are against different
references: the study's numbers are shown beside ours, not as a target of the same measure.</li>
<li>Run 2: the surge front of the collapsing column before the obstacle against Martin &amp; Moyce (1952)
and Koshizuka &amp; Oka (1996) (dimensionless, n² = 2), and snapshots coloured by speed.</li>
<li><b>Runs 2–5 have no public experimental numbers</b> (run 5's level-set profiles are not public either):
they are compared between resolutions only, the coarser runs against the finest, which shows convergence,
not agreement with an experiment.</li>
</ul>
<h2>Definitions</h2>
<ul>
<li>Free surface: {html.escape(defs['free_surface'])}; depth = surface − bed, one point per profile spacing.</li>
<li>eq. 4-1 (the study's mean relative error): {html.escape(defs['eq41'])}; x0 is the gate,
c0 = sqrt(g h0), x_front = x0 + 2 c0 t (Ritter) or x0 + S t, the bore (Stoker). The still water upstream of the
rarefaction and the thin tip of the dry-bed wave, where the shallow-water depth tends to zero, are left out.</li>
<li>RMS: {html.escape(defs['rms'])}. summary.json also has max and eq41_flume ({html.escape(defs['eq41_flume'])}).</li>
<li>Between resolutions: eq. 4-1 and RMS of a coarser run's profile against the finest run's, where the finest
is wetter than 1 % of its highest depth.</li>
</ul>
<h2>Error table</h2>
<table>{head}{''.join(rows)}</table>
{lobovsky_html}
<h2>Problems</h2><ul>{prob}</ul>
<h2>Comparisons that say little</h2><ul>{warn}</ul>
<h2>Plots</h2>
{''.join(html_parts)}"""
    rp.write_page(os.path.join(out, "report.html"), "damsph validate 2d", [doc],
                  "table{font-size:13px}td,th{text-align:left}")
    for w in summary["warnings"]:
        print("validate_2d_report: warning: " + w, file=sys.stderr)
    for p in problems:
        print("validate_2d_report: " + p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
