"""Error measures between a model profile and a reference profile.

eq41 is the reference study's eq. 4-1, the mean relative error in %:
    (1/N) sum_i |phi_i - phi'_i| / phi'_i x 100,
with phi the model and phi' the reference at the same N points. rms and max
are the root-mean-square and largest absolute differences (m). The points
are the reference's x values inside `x_range` where the reference exceeds
`threshold` (the wetted region; relative errors are meaningless where the
reference is near zero, e.g. at a dry-bed front). The model is interpolated
linearly onto those points.
"""
import csv

import numpy as np


def read_profile(path):
    """(t, x, depth) from a damsph profiles/profile_NN.csv file: the header
    time_s,x_m,depth_m,surface_m,bed_m, or that of older run folders, a
    '# t = T s' line and then x,depth,surface,bed."""
    with open(path) as f:
        first = f.readline()
        if first.startswith("# t ="):
            t = float(first.split("=")[1].split()[0])
            rows = list(csv.DictReader(f))
            return t, np.array([float(r["x"]) for r in rows]), np.array([float(r["depth"]) for r in rows])
        f.seek(0)
        rows = list(csv.DictReader(f))
    if not rows or not {"time_s", "x_m", "depth_m"} <= set(rows[0]):
        raise ValueError(f"{path}: expected the header time_s,x_m,depth_m,... and at least one row")
    return (float(rows[0]["time_s"]), np.array([float(r["x_m"]) for r in rows]),
            np.array([float(r["depth_m"]) for r in rows]))


def errors(x_model, h_model, x_ref, h_ref, x_range=None, threshold=0.0):
    """dict(eq41 %, rms m, max m, n points). n = 0 (and NaN errors) if no point qualifies."""
    x_ref = np.asarray(x_ref, dtype=float)
    h_ref = np.asarray(h_ref, dtype=float)
    keep = h_ref > threshold
    if x_range is not None:
        keep &= (x_ref >= x_range[0]) & (x_ref <= x_range[1])
    if not keep.any():
        return {"eq41": float("nan"), "rms": float("nan"), "max": float("nan"), "n": 0}
    xm = np.asarray(x_model, dtype=float)
    order = np.argsort(xm)
    model = np.interp(x_ref[keep], xm[order], np.asarray(h_model, dtype=float)[order])
    ref = h_ref[keep]
    diff = model - ref
    return {"eq41": float(np.mean(np.abs(diff) / ref) * 100), "rms": float(np.sqrt(np.mean(diff ** 2))),
            "max": float(np.max(np.abs(diff))), "n": int(keep.sum())}
