#!/usr/bin/env python3
"""Frames of a run on several MPI ranks read back with VTK's parallel XML
reader (as ParaView opens a .pvtu): each part of a frame is one parallel set
whose pieces, one per rank, join to the particles of the plain run's file,
array for array and bit for bit, every particle once: in the same order on
replicated ranks, particle by particle (by id) on decomposed ones, whose
pieces hold each rank's region."""
import os
import subprocess
import sys
import tempfile

import numpy as np
import vtk

exe, src, mpiexec = sys.argv[1], sys.argv[2], sys.argv[3]
sys.path.insert(0, os.path.join(src, "tools"))
import damsph_frames as dfr  # noqa: E402
from checks import check, column_case, finish  # noqa: E402

MPI = [mpiexec, "--oversubscribe", "--allow-run-as-root", "--bind-to", "none"]

def by_id(frame):
    order = np.argsort(frame["id"], kind="stable")
    return {k: v[order] for k, v in frame.items()}


for dim, lo, hi, fhi, dx, ranks, mode in [
        (2, [0.0, 0.0], [0.4, 0.2], [0.1, 0.1], 0.01, 3, "replicated"),
        (3, [0.0, 0.0, 0.0], [0.2, 0.1, 0.1], [0.05, 0.1, 0.06], 0.01, 2, "replicated"),
        (2, [0.0, 0.0], [0.4, 0.2], [0.1, 0.1], 0.01, 3, "space"),
        (3, [0.0, 0.0, 0.0], [0.2, 0.1, 0.1], [0.05, 0.1, 0.06], 0.01, 4, "space")]:
    tag = f"{dim}D {mode}"
    with tempfile.TemporaryDirectory() as d:
        case = os.path.join(d, "c.toml")
        with open(case, "w") as f:
            f.write(column_case("pvtu", dim, lo, hi, fhi, dx, 0.02))
        plain, par = os.path.join(d, "plain"), os.path.join(d, "par")
        subprocess.run([exe, "run", case, "--out", plain, "--quiet", "--threads", "1"], check=True)
        subprocess.run(MPI + ["-np", str(ranks), exe, "run", case, "--out", par, "--quiet", "--threads", "1",
                              "--decomposition", mode], check=True)
        a, b = dfr.frame_list(plain), dfr.frame_list(par)
        check([t for t, _ in a] == [t for t, _ in b] and len(b) == 3, f"{tag}: the same 3 frame times")
        for (t, pa), (_, pb) in zip(a, b):
            for block in ("fluid", "walls"):
                path = pb[block]
                check(path.endswith(".pvtu"), f"{tag} t={t:.2f} {block}: a parallel set ({os.path.basename(path)})")
                r = vtk.vtkXMLPUnstructuredGridReader()
                r.SetFileName(path)
                r.UpdateInformation()
                check(r.GetNumberOfPieces() == ranks, f"{tag} t={t:.2f} {block}: {ranks} pieces, one a rank")
                one, joined = dfr.read_frame(pa, [block]), dfr.read_frame(pb, [block])
                n = len(one["points"])
                check(n > 0 and len(joined["points"]) == n, f"{tag} t={t:.2f} {block}: {n} points in both")
                check(len(np.unique(joined["id"])) == n, f"{tag} t={t:.2f} {block}: every particle once")
                if mode == "space":
                    one, joined = by_id(one), by_id(joined)
                how = "in the same order" if mode == "replicated" else "particle by particle"
                check(sorted(one) == sorted(joined) and all(np.array_equal(one[k], joined[k]) for k in one),
                      f"{tag} t={t:.2f} {block}: every array equal to the plain run's, {how}")
finish()
