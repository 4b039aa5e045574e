#!/usr/bin/env python3
"""Collects the results of `damsph sweep DIR`: the peak force on every
obstacle of every run (from each run's forces.csv), F* against the reference
run, tables in the study's layout (rows and columns are the two sweep axes
named in [sweep.report]) with population sigma per row and per column, the
study's own tables beside them, plots of F* along each axis, a speed-coloured
plan view of the flow near the bed for each run, DIR/report.html and
DIR/summary.json.

Exit code 0 when every run completed with force output, 1 when the report is
incomplete (it is still written, saying what is missing)."""
import html
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report_page as rp  # noqa: E402
import sweep_stats as st  # noqa: E402

FSTAR_LABEL = "F* = F_max / F_single,max (-)"


def axis_title(axis):
    return f"{axis['label']} ({axis['unit']})" if axis["unit"] else axis["label"]


def value_text(axis, v):
    return f"{v:g} {axis['unit']}".strip() if isinstance(v, (int, float)) else str(v)


def load_run(out, run, kind, problems, notes):
    """(forces {obstacle: series}, peaks {obstacle: (peak N, time s)}, status)
    of one run, or (None, None, status). A peak in the last sample is noted:
    the force may still have been growing."""
    folder = os.path.join(out, run["folder"])
    status = "missing"
    try:
        with open(os.path.join(folder, "summary.json")) as f:
            status = json.load(f).get("status", "?")
    except (OSError, ValueError):
        pass
    if status != "completed":
        problems.append(f"{run['folder']}: status {status} (not completed; run `damsph sweep` again to resume)")
        return None, None, status
    try:
        forces = st.read_forces(os.path.join(folder, "forces.csv"))
    except st.MissingForces as e:
        problems.append(str(e))
        return None, None, status
    peaks = {k: st.peak(v, kind) for k, v in forces.items()}
    for k, v in forces.items():
        if len(v["t"]) > 1 and peaks[k][1] >= v["t"][-1]:
            notes.append(f"{run['name']}: the force on {k} peaks at the end of the run ({v['t'][-1]:g} s); "
                         "it may still have been growing (a longer time.end would tell)")
    return forces, peaks, status


def flow_picture(out, run, peak_time, png):
    """Plan views of the flow around the obstacles: the fluid in a horizontal
    slice two particle layers thick on the bed, coloured by speed, at the
    frames nearest peak_time - 0.1 s, peak_time and peak_time + 0.1 s (peak_time:
    the first obstacle's force peak, else the middle of the run). One colour
    scale for every run, 0 to 2 sqrt(g H) (the front speed of a dam break of
    depth H), so that the pictures compare. Returns the middle frame's time."""
    import damsph_frames as dfr

    folder = os.path.join(out, run["folder"])
    if not os.path.exists(os.path.join(folder, "frames.pvd")):
        return None
    frames = dfr.frame_list(folder)
    if not frames:
        return None
    case = dfr.read_case(folder)
    if case["case"]["dimension"] != 3:
        return None
    target = peak_time if peak_time is not None else 0.5 * frames[-1][0]
    picks = []
    for tt in (target - 0.1, target, target + 0.1):
        f = min(frames, key=lambda fr_: abs(fr_[0] - tt))
        if f not in picks:
            picks.append(f)
    dx = case["particles"]["dx"]
    lo, hi = case["tank"]["min"], case["tank"]["max"]
    depth = max(f["max"][2] - f["min"][2] for f in case.get("fluid", [])) if case.get("fluid") else 0.3
    vmax = 2 * math.sqrt(9.81 * depth)
    panel_w = 4.2  # inches
    fig, axes = plt.subplots(1, len(picks), figsize=(panel_w * len(picks) + 1.0, 3.6), constrained_layout=True,
                             squeeze=False, dpi=100)
    for ax, (t, path) in zip(axes[0], picks):
        fr = dfr.read_frame(path)
        p = fr["points"]
        fluid = (fr["kind"] == 0) & (p[:, 2] < lo[2] + 2 * dx)
        if "body" in fr:
            solid = fr["body"] >= 2
        else:  # without body ids: boundary particles away from the tank walls
            solid = (fr["kind"] == 1) & (p[:, 0] > lo[0]) & (p[:, 0] < hi[0]) & (p[:, 1] > lo[1]) & \
                    (p[:, 1] < hi[1]) & (p[:, 2] > lo[2])
        # Around the obstacles: 0.3 m upstream, 0.35 m downstream, the full width.
        x0, x1 = lo[0], hi[0]
        if solid.any():
            x0 = max(lo[0], p[solid, 0].min() - 0.3)
            x1 = min(hi[0], p[solid, 0].max() + 0.35)
        speed = np.linalg.norm(fr["velocity"][fluid], axis=1)
        sc = ax.scatter(p[fluid, 0], p[fluid, 1], c=speed, s=4, cmap="viridis", vmin=0, vmax=vmax, linewidths=0)
        ax.scatter(p[solid, 0], p[solid, 1], c="0.3", s=4, marker="s", linewidths=0)
        ax.set_xlim(x0, x1)
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_title(f"t = {t:.3f} s", fontsize=9)
    axes[0, 0].set_ylabel("y (m)")
    fig.suptitle(f"{run['name']}: speed of the fluid within {2 * dx:g} m of the bed, seen from above (flow +x)",
                 fontsize=10)
    fig.colorbar(sc, ax=axes[0].tolist(), label="speed (m/s)", shrink=0.9)
    # Markers about one particle spacing across, once the layout is known.
    fig.canvas.draw()
    for ax in axes[0]:
        x0, x1 = ax.get_xlim()
        points_per_m = ax.get_window_extent().width * 72 / fig.dpi / (x1 - x0)
        for c in ax.collections:
            c.set_sizes([(0.85 * dx * points_per_m) ** 2])
    fig.savefig(png, dpi=fig.dpi)
    plt.close(fig)
    return min(frames, key=lambda fr_: abs(fr_[0] - target))[0]


def finite_or_null(x):
    """JSON has no NaN: missing numbers become null."""
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: finite_or_null(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [finite_or_null(v) for v in x]
    return x


def fmt(v, digits=3):
    return "–" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.{digits}f}"


def html_table(title, row_axis, col_axis, row_vals, col_vals, table, change_row=False):
    """A table in the study's layout: rows, columns, sigma per row (last
    column) and per column (last row). With change_row, a last row with the
    change from the first row to the last (for a resolution study)."""
    sig_rows, sig_cols = st.table_sigmas(table)
    h = [f"<div><h4>{html.escape(title)}</h4><table><tr><th>{html.escape(row_axis['label'])} \\ "
         f"{html.escape(col_axis['label'] if col_axis else '')}</th>"]
    h += [f"<th>{html.escape(value_text(col_axis, c) if col_axis else 'F*')}</th>" for c in col_vals]
    h.append("<th>σ</th></tr>" if col_axis else "</tr>")
    for i, rv in enumerate(row_vals):
        h.append(f"<tr><th>{html.escape(value_text(row_axis, rv))}</th>")
        h += [f"<td>{fmt(table[i][j])}</td>" for j in range(len(col_vals))]
        h.append(f"<td>{fmt(sig_rows[i])}</td></tr>" if col_axis else "</tr>")
    if len(row_vals) > 1:
        h.append("<tr><th>σ</th>" + "".join(f"<td>{fmt(v)}</td>" for v in sig_cols) + ("<td></td>" if col_axis else "")
                 + "</tr>")
    if change_row and len(row_vals) > 1:
        h.append(f"<tr><th>change {html.escape(value_text(row_axis, row_vals[0]))} → "
                 f"{html.escape(value_text(row_axis, row_vals[-1]))}</th>")
        for j in range(len(col_vals)):
            a, b = table[0][j], table[-1][j]
            ok = a is not None and b is not None and math.isfinite(a) and math.isfinite(b)
            h.append(f"<td>{f'{b - a:+.3f} ({100 * (b - a) / a:+.0f} %)' if ok and a else '–'}</td>")
        h.append("<td></td></tr>" if col_axis else "</tr>")
    h.append("</table></div>")
    return "".join(h)


def plot_fstar(png, obstacles, x_axis, x_vals, line_axis, line_vals, get, get_study):
    """One panel per obstacle: F* against x_axis, one line per line_axis value
    (the study's values dashed)."""
    numeric = all(isinstance(v, (int, float)) for v in x_vals)
    xs = x_vals if numeric else list(range(len(x_vals)))
    fig, axes = plt.subplots(1, len(obstacles), figsize=(4.2 * len(obstacles), 3.6), constrained_layout=True,
                             squeeze=False)
    for k, (ax, ob) in enumerate(zip(axes[0], obstacles)):
        for j, lv in enumerate(line_vals):
            ys = [get(ob, i, j) for i in range(len(x_vals))]
            lab = value_text(line_axis, lv) if line_axis else "damsph"
            line = ax.plot(xs, [np.nan if y is None else y for y in ys], "o-", label=lab)[0]
            if get_study:
                ss = [get_study(k, i, j) for i in range(len(x_vals))]
                if any(s is not None for s in ss):
                    ax.plot(xs, [np.nan if s is None else s for s in ss], "x--", color=line.get_color(), alpha=0.7,
                            label=f"{lab} (study)")
        ax.set_xlabel(axis_title(x_axis))
        ax.set_ylabel(FSTAR_LABEL)
        ax.set_title(ob)
        if not numeric:
            ax.set_xticks(xs, [str(v) for v in x_vals])
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.savefig(png, dpi=110)
    plt.close(fig)


def main():
    out = sys.argv[1]
    with open(os.path.join(out, "sweep.json")) as f:
        sweep = json.load(f)
    rep = sweep["report"]
    kind = rep.get("force", "Fx")
    axes = {a["key"]: a for a in sweep["axes"]}
    row_axis = axes[rep["rows"]]
    col_axis = axes.get(rep["columns"]) if rep["columns"] else None
    other = [a for a in sweep["axes"] if a["key"] not in (rep["rows"], rep["columns"])]
    problems = []
    notes = []  # worth knowing, but the report is complete

    forces, peaks, status = {}, {}, {}
    for r in sweep["runs"]:
        forces[r["name"]], peaks[r["name"]], status[r["name"]] = load_run(out, r, kind, problems, notes)
    refs = [r for r in sweep["runs"] if r["group"] == "reference"]
    runs = [r for r in sweep["runs"] if r["group"] == "sweep"]
    if not refs:
        problems.append("the sweep has no [sweep.reference] run: F* cannot be formed (peak forces are listed)")

    def reference_of(run):
        for ref in refs:
            if all(run["values"].get(k) == v for k, v in ref["values"].items()):
                return ref
        return None

    row_vals = row_axis["values"]
    col_vals = col_axis["values"] if col_axis else [None]

    def find_run(group_vals, rv, cv):
        for r in runs:
            v = r["values"]
            if v.get(row_axis["key"]) == rv and (col_axis is None or v.get(col_axis["key"]) == cv) and all(
                    v.get(k) == gv for k, gv in group_vals.items()):
                return r
        return None

    # One set of tables per combination of the axes that are neither rows nor columns.
    groups = [{}]
    for a in other:
        groups = [dict(g, **{a["key"]: v}) for g in groups for v in a["values"]]
    study = st.read_study(rep["study"]) if rep.get("study") else None

    def section(peaks, tag, what):
        """F* tables, sigmas, plots and verdict of one peak measure (peaks:
        {run: {obstacle: (peak, time)}}); tag names its plots, what heads it."""
        fstars, ref_peak = {}, {}
        for r in runs:
            ref = reference_of(r)
            if peaks[r["name"]] is None or ref is None or peaks[ref["name"]] is None:
                continue
            ref_peaks = peaks[ref["name"]]
            ref_name = sorted(ref_peaks, key=st.natural_key)[0]
            if len(ref_peaks) > 1 and not tag:
                problems.append(f"{ref['name']}: {len(ref_peaks)} obstacles; F* uses the first, '{ref_name}'")
            ref_peak[r["name"]] = (ref["name"], ref_peaks[ref_name][0])
            fstars[r["name"]] = st.fstar({k: v[0] for k, v in peaks[r["name"]].items()}, ref_peaks[ref_name][0])
        obstacles = sorted({ob for r in runs if peaks[r["name"]] for ob in peaks[r["name"]]}, key=st.natural_key)
        body, gsums = [f"<h2>{html.escape(what)}</h2>"], []
        all_row_sig, all_col_sig = [], []
        study_row_sig, study_col_sig = [], []  # the study's tables on the same cells
        for gi, g in enumerate(groups):
            gname = ", ".join(f"{axes[k]['label']} = {value_text(axes[k], v)}" for k, v in g.items())
            gsum = {"values": g, "obstacles": {}}
            if gname:
                body.append(f"<h3>{html.escape(gname)}</h3>")
            tabs = {}
            for k, ob in enumerate(obstacles):
                table = [[(fstars.get(r["name"], {}).get(ob) if (r := find_run(g, rv, cv)) else None)
                          for cv in col_vals] for rv in row_vals]
                sr, sc = st.table_sigmas(table)
                all_row_sig += sr
                all_col_sig += sc
                stab = None
                if study and (k + 1) in study:
                    stab = st.study_table(study[k + 1], rep["study_rows"], rep["study_columns"] or None, row_vals,
                                          col_vals if col_axis else None)
                tabs[ob] = (table, stab)
                if stab:
                    ssr, ssc = st.table_sigmas(stab)
                    study_row_sig += ssr
                    study_col_sig += ssc
                tables = html_table(f"F* of {ob} (damsph)", row_axis, col_axis, row_vals,
                                    col_vals if col_axis else ["F*"], table, change_row=col_axis is None)
                if stab:
                    tables += html_table(f"F* of column {k + 1} (the study)", row_axis, col_axis, row_vals,
                                         col_vals if col_axis else ["F*"], stab)
                body.append(f"<div class=pair>{tables}</div>")
                gsum["obstacles"][ob] = {"fstar": table, "sigma_rows": sr, "sigma_columns": sc, "study_fstar": stab}
                if len(row_vals) >= 2:
                    gsum["obstacles"][ob]["change_first_to_last_row"] = [
                        (table[-1][j] - table[0][j]) if table[-1][j] is not None and table[0][j] is not None
                        else None for j in range(len(col_vals))]
            gsums.append(gsum)
            if obstacles:
                def get(ob, i, j, tabs=tabs):
                    return tabs[ob][0][i][j]

                def get_t(ob, j, i, tabs=tabs):
                    return tabs[ob][0][i][j]

                def sget(k, i, j, tabs=tabs):
                    s = tabs[obstacles[k]][1]
                    return s[i][j] if s else None

                def sget_t(k, j, i, tabs=tabs):
                    s = tabs[obstacles[k]][1]
                    return s[i][j] if s else None

                png = f"fstar{tag}_vs_{row_axis['label']}_{gi}.png"
                plot_fstar(os.path.join(out, png), obstacles, row_axis, row_vals, col_axis, col_vals, get,
                           sget if study else None)
                body.append(f"<p><img src='{png}' alt='F* against {html.escape(row_axis['label'])}'></p>")
                if col_axis:
                    png = f"fstar{tag}_vs_{col_axis['label']}_{gi}.png"
                    plot_fstar(os.path.join(out, png), obstacles, col_axis, col_vals, row_axis, row_vals, get_t,
                               sget_t if study else None)
                    body.append(f"<p><img src='{png}' alt='F* against {html.escape(col_axis['label'])}'></p>")
        verdict = None
        if col_axis and obstacles:
            a, b, sentence = st.spread_verdict(all_row_sig, all_col_sig, row_axis["label"] + "s",
                                               col_axis["label"] + "s")
            verdict = {"mean_sigma_over_columns": a, "mean_sigma_over_rows": b, "sentence": "damsph: " + sentence,
                       "holds": bool(a > b)}
            if study_row_sig:
                sa, sb, ssent = st.spread_verdict(study_row_sig, study_col_sig, row_axis["label"] + "s",
                                                  col_axis["label"] + "s")
                verdict.update(study_mean_sigma_over_columns=sa, study_mean_sigma_over_rows=sb,
                               study_sentence="The study's own F* on the same cells: " + ssent)
        return body, gsums, verdict, fstars, ref_peak

    peak_name = "the maximum over time of the streamwise force Fx" if kind == "Fx" else "the maximum of |F| over time"
    body, gsums, verdict, fstars, ref_peak = section(peaks, "", f"F* of the peak force ({peak_name})")
    summary = {"force": kind, "rows": rep["rows"], "columns": rep["columns"], "groups": gsums, "runs": [],
               "problems": problems}
    if verdict:
        summary["verdict"] = verdict
    window = float(rep.get("smooth") or 0)
    smoothed_peaks, sm_fstars = {}, {}
    if window > 0:
        smoothed_peaks = {name: ({k: st.peak(v, kind, window) for k, v in f.items()} if f else None)
                          for name, f in forces.items()}
        sbody, sgsums, sverdict, sm_fstars, _ = section(
            smoothed_peaks, "_smoothed", f"F* of the peak of the {1000 * window:g} ms running mean "
                                         "(the sustained load, without the short impact spike)")
        summary["smoothed"] = {"window_s": window, "groups": sgsums, "verdict": sverdict}
        body += sbody
    # Per run: peaks, reference, status, flow picture.
    run_rows = []
    for r in sweep["runs"]:
        p = peaks[r["name"]]
        first = sorted(p, key=st.natural_key)[0] if p else None
        png = None
        try:
            t = flow_picture(out, r, p[first][1] if p else None, os.path.join(out, f"flow_{r['name']}.png"))
            png = f"flow_{r['name']}.png" if t is not None else None
        except Exception as e:  # a damaged frame must not lose the tables
            problems.append(f"{r['folder']}: no flow picture ({e})")
        summary["runs"].append({
            "name": r["name"], "group": r["group"], "status": status[r["name"]], "values": r["values"],
            "wall_seconds": r.get("wall_seconds"),
            "peak_force_N": {k: v[0] for k, v in p.items()} if p else None,
            "peak_time_s": {k: v[1] for k, v in p.items()} if p else None,
            "reference": ref_peak.get(r["name"], (None, None))[0], "fstar": fstars.get(r["name"]), "flow_png": png})
        peak_txt = ", ".join(f"{k} {v[0]:.3g} N at {v[1]:.3f} s" for k, v in sorted(p.items())) if p else "–"
        if window > 0:
            sp = smoothed_peaks.get(r["name"])
            summary["runs"][-1].update(
                peak_force_smoothed_N={k: v[0] for k, v in sp.items()} if sp else None,
                peak_time_smoothed_s={k: v[1] for k, v in sp.items()} if sp else None,
                fstar_smoothed=sm_fstars.get(r["name"]))
            if sp:
                peak_txt += "; running mean: " + ", ".join(f"{k} {v[0]:.3g} N at {v[1]:.3f} s"
                                                           for k, v in sorted(sp.items()))
        run_rows.append(f"<tr><td>{html.escape(r['name'])}</td><td>{status[r['name']]}</td>"
                        f"<td>{r.get('wall_seconds', 0):.1f}</td><td>{html.escape(peak_txt)}</td></tr>"
                        + (f"<tr><td colspan=4><img src='{png}' alt='flow near the bed'></td></tr>" if png else ""))

    summary["complete"] = not problems
    summary["notes"] = notes
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(finite_or_null(summary), f, indent=1, allow_nan=False)
    page = [f"<h1>Sweep of {html.escape(os.path.basename(sweep['case_file']))}"
            f"{' (quick)' if sweep['quick'] else ''}</h1>",
            f"<p>Peak force: {peak_name} on each obstacle. F* is the peak over the peak on the single obstacle "
            "of the reference run; σ is the population standard deviation of a row (over the columns) or a "
            "column (over the rows)."
            + (f" A second set of tables takes the peak of the force's centred {1000 * window:g} ms running mean: "
               "the load the flow sustains, without the impact spike of the first few milliseconds, which "
               "depends more on the particle spacing." if window > 0 else "") + "</p>"]
    if problems:
        page.append("<p class=warn><b>Incomplete:</b></p><ul class=warn>" +
                    "".join(f"<li>{html.escape(p)}</li>" for p in problems) + "</ul>")
    if notes:
        page.append("<p>Notes:</p><ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in notes) + "</ul>")
    if verdict:
        page.append(f"<p><b>{html.escape(verdict['sentence'])}</b></p>")
        if "study_sentence" in verdict:
            page.append(f"<p>{html.escape(verdict['study_sentence'])}</p>")
        sv = summary.get("smoothed", {}).get("verdict")
        if sv:
            sent = sv["sentence"].removeprefix("damsph: ")
            page.append(f"<p><b>With the {1000 * window:g} ms running-mean peaks, "
                        f"{html.escape(sent[0].lower() + sent[1:])}</b></p>")
        if sweep["quick"]:
            page.append("<p class=warn>A quick sweep: a subset of the table on a coarse lattice, to show that the "
                        "chain works. Its F* are not converged; compare the study with the full sweep.</p>")
    page += body
    page.append("<h2>Runs</h2><table><tr><th>run</th><th>status</th><th>wall (s)</th><th>peak force</th></tr>"
                + "".join(run_rows) + "</table>")
    rp.write_page(os.path.join(out, "report.html"), "damsph sweep", page,
                  ".pair{display:flex;gap:3em;align-items:flex-start}")
    if verdict:
        print(verdict["sentence"])
    if problems:
        print(f"sweep_report: the report in {out}/report.html is incomplete:", file=sys.stderr)
        for p in problems:
            print(f"  {p}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
