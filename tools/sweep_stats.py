"""Peak forces, normalised peak forces F* and their spread, for `damsph sweep`.

F*_i = F_i,max / F_single,max: the peak force on obstacle i of a run over the
peak force on the single obstacle of the matching reference run. The spread
of a table row (or column) is the population standard deviation, as in the
reference study's tables. Pure functions on plain data, so that they can be
tested against the study's own numbers.
"""
import csv
import math
import os
import re


class MissingForces(Exception):
    """A run folder has no forces.csv (or an unreadable one)."""


def natural_key(name):
    """'column_10' after 'column_2'."""
    return [int(p) if p.isdigit() else p for p in re.split(r"(\d+)", name)]


def unit_column(fieldnames, name):
    """The header of quantity `name` with its unit: "Fx" finds "Fx_N" or
    "Fx_N_per_m" (2D); a bare "Fx" (older run folders) is taken as well."""
    for f in fieldnames or []:
        if f == name or f.startswith(name + "_"):
            return f
    return None


def read_forces(path):
    """{obstacle: {"t": [...], "Fx": [...], "Fy": [...], "Fz": [...]}} from a run's forces.csv
    (header time_s,obstacle,Fx_N,Fy_N,Fz_N,Mx_N_m,...; per metre in 2D; one row per body per
    sample). The first row of every sample is the tank (all its walls, named
    "tank"): it is not an obstacle, so it is left out. Taken by position, not by
    name, so that an obstacle the case happens to call "tank" is kept."""
    if not os.path.exists(path):
        raise MissingForces(f"{path}: no such file (the run wrote no force output)")
    out = {}
    with open(path, newline="") as f:
        rows = csv.DictReader(f)
        col = {k: unit_column(rows.fieldnames, k) for k in ("time", "obstacle", "Fx", "Fy", "Fz")}
        if None in col.values():
            raise MissingForces(f"{path}: expected the columns time_s,obstacle,Fx_N,Fy_N,Fz_N,... (got {rows.fieldnames})")
        sample_time = None
        for r in rows:
            if r[col["time"]] != sample_time:  # a new sample: its first body is the tank
                sample_time = r[col["time"]]
                continue
            d = out.setdefault(r["obstacle"], {"t": [], "Fx": [], "Fy": [], "Fz": []})
            d["t"].append(float(r[col["time"]]))
            for k in ("Fx", "Fy", "Fz"):
                d[k].append(float(r[col[k]]))
    if not out:
        raise MissingForces(f"{path}: no obstacle rows (only the tank, or none)")
    return out


def running_mean(t, y, window):
    """Centred running mean of y over `window` seconds (n = round(window / dt)
    samples of the median spacing, the ends padded with the end values);
    y itself when the window spans at most one sample."""
    if window <= 0 or len(t) < 3:
        return list(y)
    dts = sorted(b - a for a, b in zip(t, t[1:]))
    n = int(round(window / dts[len(dts) // 2]))
    if n <= 1:
        return list(y)
    pad = n // 2
    yp = [y[0]] * pad + list(y) + [y[-1]] * (n - 1 - pad)
    out, acc = [], sum(yp[:n])
    for i in range(len(y)):
        out.append(acc / n)
        if i + n < len(yp):
            acc += yp[i + n] - yp[i]
    return out


def peak(series, kind="Fx", window=0.0):
    """(peak, time of peak) of one obstacle's force history: the largest
    streamwise force Fx, or the largest magnitude |F|; with a window (s), of
    its centred running mean (the sustained load, without the short impact
    spike that a dam-break front gives on a wall)."""
    if kind == "Fx":
        vals = series["Fx"]
    elif kind == "magnitude":
        vals = [math.sqrt(x * x + y * y + z * z) for x, y, z in zip(series["Fx"], series["Fy"], series["Fz"])]
    else:
        raise ValueError(f"unknown peak kind {kind!r}")
    vals = running_mean(series["t"], vals, window)
    i = max(range(len(vals)), key=lambda k: vals[k])
    return vals[i], series["t"][i]


def fstar(peaks, reference_peak):
    """F* of each obstacle: {name: peak / reference_peak}."""
    if not reference_peak > 0:
        raise ValueError(f"the reference peak force is {reference_peak} N; F* needs a positive one")
    return {k: v / reference_peak for k, v in peaks.items()}


def population_sigma(values):
    """Population standard deviation (divides by n); nan if a value is missing."""
    vals = [v for v in values]
    if not vals or any(v is None or not math.isfinite(v) for v in vals):
        return math.nan
    m = sum(vals) / len(vals)
    return math.sqrt(sum((v - m) ** 2 for v in vals) / len(vals))


def table_sigmas(table):
    """table[i][j] (rows i, columns j) -> (sigma of each row over the columns,
    sigma of each column over the rows)."""
    rows = [population_sigma(r) for r in table]
    cols = [population_sigma([r[j] for r in table]) for j in range(len(table[0]))] if table else []
    return rows, cols


def mean_finite(values):
    vals = [v for v in values if v is not None and math.isfinite(v)]
    return sum(vals) / len(vals) if vals else math.nan


def spread_verdict(row_sigmas, column_sigmas, row_label, column_label):
    """The study's question: does F* change more across the columns (e.g.
    angles) than across the rows (e.g. spacings)? Compares the mean sigma of
    the rows (over the columns) with the mean sigma of the columns (over the
    rows), pooled over all tables. Returns (mean_row_sigma, mean_column_sigma,
    sentence)."""
    a, b = mean_finite(row_sigmas), mean_finite(column_sigmas)
    if not (math.isfinite(a) and math.isfinite(b)):
        return a, b, "No verdict: the tables are incomplete."
    more = a > b
    return a, b, (
        f"The mean σ over {column_label} ({a:.3f}) is {'larger' if more else 'not larger'} than the mean σ over "
        f"{row_label} ({b:.3f}): {column_label} {'change' if more else 'do not change'} the peak forces more than "
        f"{row_label}" + (", as the study concluded." if more else ", unlike the study's conclusion."))


def read_study(path, column_field="column"):
    """The study's F* table: {column index: {(row value, column value): F*}}
    keyed by the CSV's row and column fields, returned with those names."""
    out = {}
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        out.setdefault(int(r[column_field]), []).append(r)
    return out


def study_table(records, row_field, col_field, row_values, col_values):
    """table[i][j] of the study's F* at row_values[i], col_values[j] (None where
    the study has no value)."""
    def find(rv, cv):
        for r in records:
            if math.isclose(float(r[row_field]), rv) and (col_field is None or math.isclose(float(r[col_field]), cv)):
                return float(r["fstar"])
        return None
    return [[find(rv, cv) for cv in (col_values or [None])] for rv in row_values]
