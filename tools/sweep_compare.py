#!/usr/bin/env python3
"""How much a sweep's F* tables move between resolutions: compares two or
more finished `damsph sweep` folders of the same table (the same rows and
columns, e.g. the column-array study run at two particle spacings) cell by
cell.

    tools/sweep_compare.py --out DIR SWEEP_1 SWEEP_2 [SWEEP_3 ...]

Each sweep folder must hold the summary.json that tools/sweep_report.py
writes. The sweeps are labelled by the particle spacing of their runs
(runs/*/case.toml). Writes DIR/compare.html (per obstacle: the F* of every
sweep, the change from the first to the last, the distance to the study's
values; the single-obstacle peak forces; the verdict of each sweep; the
same for the running-mean F* of [sweep.report] smooth when every sweep has
them),
DIR/compare.json (the same numbers) and DIR/compare_fstar.png (the last
sweep's F* against the first's, one panel per obstacle).

Exit code 0 on success, 2 when the sweeps cannot be compared (another
table layout, a missing summary.json), 1 when a sweep's report is incomplete
(the comparison is still written, with the gaps marked)."""
import argparse
import glob
import html
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report_page as rp  # noqa: E402
import sweep_stats as st  # noqa: E402


class CompareError(Exception):
    pass


def finite(v):
    return v is not None and isinstance(v, (int, float)) and math.isfinite(v)


def fmt(v, digits=3, sign=False):
    if not finite(v):
        return "–"
    return f"{v:+.{digits}f}" if sign else f"{v:.{digits}f}"


def particle_spacing(folder):
    """dx of the sweep's runs (all the same), from their resolved case files; None if unknown or mixed."""
    found = set()
    for path in glob.glob(os.path.join(folder, "runs", "*", "case.toml")):
        section = None
        with open(path) as f:
            for line in f:
                s = line.strip()
                if s.startswith("["):
                    section = s
                m = re.match(r"dx\s*=\s*([0-9.eE+-]+)", s)
                if m and section == "[particles]":
                    found.add(float(m.group(1)))
    return found.pop() if len(found) == 1 else None


def load_sweep(folder):
    paths = {k: os.path.join(folder, k + ".json") for k in ("summary", "sweep")}
    for k, p in paths.items():
        if not os.path.exists(p):
            raise CompareError(f"{p}: no such file (run `damsph sweep` into {folder} first)")
    with open(paths["summary"]) as f:
        summary = json.load(f)
    with open(paths["sweep"]) as f:
        sweep = json.load(f)
    if len(summary.get("groups", [])) != 1:
        raise CompareError(f"{paths['summary']}: {len(summary.get('groups', []))} table sets; "
                           "compare sweeps with one table (two axes or one)")
    axes = {a["key"]: a["values"] for a in sweep["axes"]}
    dx = particle_spacing(folder)
    refs = [r for r in summary["runs"] if r["group"] == "reference" and r.get("peak_force_N")]
    ref_peak = None
    if len(refs) == 1:
        p = refs[0]["peak_force_N"]
        ref_peak = p[sorted(p, key=st.natural_key)[0]]
    sm = summary.get("smoothed")
    tables = {"peak": {ob: v["fstar"] for ob, v in summary["groups"][0]["obstacles"].items()}}
    verdict = {"peak": summary.get("verdict")}
    if sm:
        tables["smoothed"] = {ob: v["fstar"] for ob, v in sm["groups"][0]["obstacles"].items()}
        verdict["smoothed"] = sm.get("verdict")
    return {"folder": folder, "summary": summary, "rows": summary["rows"], "columns": summary["columns"],
            "row_values": axes.get(summary["rows"]), "column_values": axes.get(summary["columns"], [None]),
            "axes": sweep["axes"], "dx": dx, "label": f"dx = {dx:g} m" if dx else os.path.basename(folder.rstrip("/")),
            "tables": tables, "study": {ob: v.get("study_fstar") for ob, v in summary["groups"][0]["obstacles"].items()},
            "verdict": verdict, "window_s": sm["window_s"] if sm else None,
            "complete": bool(summary.get("complete")), "reference_peak_N": ref_peak}


def cells(table):
    return [v for row in table for v in row]


def compare_measure(sweeps, measure):
    """Cell-by-cell comparison of one F* measure ("peak" or "smoothed")."""
    study = sweeps[0]["study"]
    obstacles = sorted(set.intersection(*(set(s["tables"][measure]) for s in sweeps)), key=st.natural_key)
    if not obstacles:
        raise CompareError("the sweeps have no obstacle in common")
    res, all_changes = {"obstacles": {}}, []
    for ob in obstacles:
        tabs = [s["tables"][measure][ob] for s in sweeps]
        change = [[(y - x) if finite(x) and finite(y) else None for x, y in zip(ra, rb)]
                  for ra, rb in zip(tabs[0], tabs[-1])]
        dist = []
        for t in tabs:  # mean |F* - study| over the cells: does refining move towards the study?
            d = [abs(x - y) for x, y in zip(cells(t), cells(study[ob]))
                 if finite(x) and finite(y)] if study.get(ob) else []
            dist.append(sum(d) / len(d) if d else None)
        ch = [abs(c) for c in cells(change) if finite(c)]
        all_changes += ch
        res["obstacles"][ob] = {"fstar": tabs, "change_first_to_last": change,
                                "mean_abs_change": sum(ch) / len(ch) if ch else None,
                                "max_abs_change": max(ch) if ch else None, "study_fstar": study.get(ob),
                                "mean_abs_difference_to_study": dist}
    res["mean_abs_change"] = sum(all_changes) / len(all_changes) if all_changes else None
    res["max_abs_change"] = max(all_changes) if all_changes else None
    res["verdicts"] = [s["verdict"].get(measure) for s in sweeps]
    return res


def compare(sweeps):
    """The numbers of the comparison (a plain dict, written as compare.json):
    the raw-peak F* (top level) and, when every sweep has them, the F* of the
    running-mean peaks ("smoothed")."""
    first = sweeps[0]
    for s in sweeps[1:]:
        if (s["rows"], s["columns"], s["row_values"], s["column_values"]) != (
                first["rows"], first["columns"], first["row_values"], first["column_values"]):
            raise CompareError(f"{s['folder']}: another table than {first['folder']} (rows {s['rows']} = "
                               f"{s['row_values']}, columns {s['columns']} = {s['column_values']} against "
                               f"{first['row_values']}, {first['column_values']})")
    out = {"sweeps": [{"folder": s["folder"], "label": s["label"], "dx": s["dx"], "complete": s["complete"],
                       "reference_peak_N": s["reference_peak_N"], "verdict": s["verdict"]["peak"]} for s in sweeps],
           "rows": first["rows"], "columns": first["columns"], "row_values": first["row_values"],
           "column_values": first["column_values"]}
    out.update(compare_measure(sweeps, "peak"))
    windows = {s["window_s"] for s in sweeps}
    if len(windows) == 1 and None not in windows:
        out["smoothed"] = dict(compare_measure(sweeps, "smoothed"), window_s=windows.pop())
    return out


def value_text(axes, key, v):
    a = next((x for x in axes if x["key"] == key), None)
    if v is None or a is None:
        return "F*"
    return f"{v:g} {a['unit']}".strip() if isinstance(v, (int, float)) else str(v)


def label_of(axes, key):
    a = next((x for x in axes if x["key"] == key), None)
    return a["label"] if a else ""


def measure_html(m, title, axes, rk, ck, row_values, column_values, labels):
    """One measure's section: the overall change, the verdicts, a table per obstacle."""
    h = [f"<h2>{html.escape(title)}</h2>",
         f"<p>Over all obstacles and cells: mean |ΔF*| {fmt(m['mean_abs_change'])}, "
         f"largest {fmt(m['max_abs_change'])}.</p>",
         f"<table><tr><th>sweep</th><th>mean σ over {html.escape(label_of(axes, ck))}s</th>"
         f"<th>mean σ over {html.escape(label_of(axes, rk))}s</th><th>study's conclusion</th></tr>"]
    for lab, v in zip(labels, m["verdicts"]):
        v = v or {}
        holds = {True: "holds", False: "does not hold"}.get(v.get("holds"), "–")
        h.append(f"<tr><td>{html.escape(lab)}</td><td>{fmt(v.get('mean_sigma_over_columns'))}</td>"
                 f"<td>{fmt(v.get('mean_sigma_over_rows'))}</td><td>{holds}</td></tr>")
    h.append("</table>")
    for ob, o in m["obstacles"].items():
        h.append(f"<h3>{html.escape(ob)}</h3><table><tr><th>{html.escape(label_of(axes, rk))} \\ "
                 f"{html.escape(label_of(axes, ck))}</th>")
        h += [f"<th>{html.escape(value_text(axes, ck, c))}</th>" for c in column_values]
        h.append("</tr>")
        for i, rv in enumerate(row_values):
            h.append(f"<tr><th>{html.escape(value_text(axes, rk, rv))}</th>")
            for j in range(len(column_values)):
                vals = " → ".join(fmt(t[i][j]) for t in o["fstar"])
                st_v = o["study_fstar"][i][j] if o["study_fstar"] else None
                h.append(f"<td>{vals} ({fmt(o['change_first_to_last'][i][j], sign=True)})"
                         + (f"<br><small>study {fmt(st_v)}</small>" if finite(st_v) else "") + "</td>")
            h.append("</tr>")
        h.append("</table><p>mean |ΔF*| " + fmt(o["mean_abs_change"]) + ", largest " + fmt(o["max_abs_change"])
                 + "; mean |F* − study|: " + ", ".join(f"{html.escape(x)} {fmt(d)}" for x, d in
                                                        zip(labels, o["mean_abs_difference_to_study"])) + "</p>")
    return h


def page(res, sweeps):
    axes = sweeps[0]["axes"]
    rk, ck = res["rows"], res["columns"]
    labels = [s["label"] for s in sweeps]
    h = ["<h1>F* at " + " and ".join(html.escape(x) for x in labels) + "</h1>",
         "<p>Each cell: F* of every sweep (" + ", then ".join(html.escape(x) for x in labels) +
         "), then the change from the first to the last. The mean |F* − study| is over the cells the study gives.</p>"]
    bad = [s for s in sweeps if not s["complete"]]
    if bad:
        h.append("<p class=warn>Incomplete sweep reports (their gaps show as –): "
                 + ", ".join(html.escape(s["folder"]) for s in bad) + "</p>")
    h.append("<table><tr><th>sweep</th><th>single-obstacle peak (N)</th></tr>" + "".join(
        f"<tr><td>{html.escape(s['label'])}</td><td>{fmt(s['reference_peak_N'], 1)}</td></tr>" for s in res["sweeps"])
             + "</table>")
    args = (axes, rk, ck, res["row_values"], res["column_values"], labels)
    h += measure_html(res, "F* of the peak force", *args)
    if "smoothed" in res:
        h += measure_html(res["smoothed"], f"F* of the peak of the {1000 * res['smoothed']['window_s']:g} ms "
                                           "running mean", *args)
    h.append("<p><img src='compare_fstar.png' alt='F* of the last sweep against the first'></p>")
    return rp.page("damsph sweep comparison", h)


def plot(png, res, sweeps):
    """The last sweep's F* against the first's: a row of panels per measure, one panel per obstacle."""
    measures = [("peak", res)] + ([(f"{1000 * res['smoothed']['window_s']:g} ms mean", res["smoothed"])]
                                  if "smoothed" in res else [])
    obs = list(res["obstacles"])
    fig, axes = plt.subplots(len(measures), len(obs), figsize=(4 * len(obs), 3.8 * len(measures)),
                             constrained_layout=True, squeeze=False)
    for row, (name, m) in enumerate(measures):
        top = 0.1
        for ax, ob in zip(axes[row], obs):
            o = m["obstacles"].get(ob)
            if not o:
                continue
            xs, ys = cells(o["fstar"][0]), cells(o["fstar"][-1])
            pts = [(x, y) for x, y in zip(xs, ys) if finite(x) and finite(y)]
            if o["study_fstar"]:
                sp = [(x, v) for x, v in zip(xs, cells(o["study_fstar"])) if finite(x) and finite(v)]
                ax.plot([p[0] for p in sp], [p[1] for p in sp], "x", color="0.6", label="the study's F*")
                top = max([top] + [p[1] for p in sp])
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o", label=f"F* at {sweeps[-1]['label']}")
            top = max([top] + [v for p in pts for v in p])
            ax.set_title(f"{ob}: F* of the {name}", fontsize=10)
            ax.set_xlabel(f"F* at {sweeps[0]['label']}")
            ax.set_ylabel("F*")
            ax.grid(alpha=0.3)
        for ax in axes[row]:
            ax.plot([0, 1.1 * top], [0, 1.1 * top], "k-", lw=0.8, label="no change")
            ax.set_xlim(0, 1.1 * top)
            ax.set_ylim(0, 1.1 * top)
        axes[row][0].legend(fontsize=7)
    fig.savefig(png, dpi=110)
    plt.close(fig)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, help="folder for compare.html, compare.json, compare_fstar.png")
    ap.add_argument("sweeps", nargs="+", help="sweep folders, coarsest first")
    args = ap.parse_args(argv)
    if len(args.sweeps) < 2:
        print("sweep_compare: give at least two sweep folders", file=sys.stderr)
        return 2
    try:
        sweeps = [load_sweep(f) for f in args.sweeps]
        res = compare(sweeps)
    except (CompareError, KeyError, ValueError, json.JSONDecodeError) as e:
        print(f"sweep_compare: {e}", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    plot(os.path.join(args.out, "compare_fstar.png"), res, sweeps)
    tmp = os.path.join(args.out, "compare.json.tmp")
    with open(tmp, "w") as f:
        json.dump(res, f, indent=1)
    os.replace(tmp, os.path.join(args.out, "compare.json"))
    with open(os.path.join(args.out, "compare.html"), "w") as f:
        f.write(page(res, sweeps))
    print(f"F* change {sweeps[0]['label']} → {sweeps[-1]['label']}: mean |ΔF*| {fmt(res['mean_abs_change'])}, "
          f"largest {fmt(res['max_abs_change'])} ({args.out}/compare.html)")
    return 0 if all(s["complete"] for s in sweeps) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
