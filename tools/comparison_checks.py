"""What makes a validation comparison say little, shared by the 2D and 3D
reports (validate_2d_report.py, validate_3d_report.py): two runs of one
resolution series at the same dx, and water too thin for the spacing."""

MIN_WATER_ROWS = 2  # particle rows below which a layer of water is not resolved


def comparison_warnings(runs, compared_with="the reference"):
    """One sentence per finding. `runs`: dicts with `name`, `series` (runs of
    one resolution series share it; None or "" for none) and `case` (the
    resolved case.toml as a dict; None for a run without one).

    - Two runs of a series at the same dx: an override such as `--set
      particles.dx=...` made the spacings equal, so the series compares a
      run with itself.
    - A wet bed, or a fluid block in its thinnest direction, under
      MIN_WATER_ROWS particle rows: the spacing cannot resolve that water."""
    warnings = []
    series = {}
    for r in runs:
        if r["case"] and r.get("series"):
            series.setdefault(r["series"], []).append(r)
    for name, rs in sorted(series.items()):
        by_dx = {}
        for r in rs:
            by_dx.setdefault(r["case"]["particles"]["dx"], []).append(r["name"])
        for dx, names in sorted(by_dx.items()):
            if len(names) > 1:
                warnings.append(f"series {name}: {', '.join(names)} all have dx = {dx:g} m (an override made "
                                "the spacings equal?): comparing them compares a run with itself, and the "
                                "errors against dx show no convergence")
    for r in runs:
        case = r["case"]
        if not case:
            continue
        dx = case["particles"]["dx"]
        layers = []
        depth = (case.get("wet_bed") or {}).get("depth", 0.0) or 0.0
        if depth > 0:
            layers.append((f"the wet bed ({depth:g} m)", depth))
        for k, b in enumerate(case.get("fluid") or []):
            thin = min(hi - lo for lo, hi in zip(b["min"], b["max"]))
            layers.append((f"fluid block {k + 1} ({thin:g} m in its thinnest direction)", thin))
        for what, size in layers:
            rows = size / dx
            if dx > 0 and rows < MIN_WATER_ROWS - 1e-9:
                plural = "" if rows == 1 else "s"
                warnings.append(f"{r['name']}: {what} is {rows:.2g} particle row{plural} at dx = {dx:g} m, "
                                f"fewer than {MIN_WATER_ROWS}: the spacing cannot resolve it, so its comparison "
                                f"with {compared_with} says little")
    return warnings
