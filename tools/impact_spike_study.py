#!/usr/bin/python3
"""Impact-pressure spike study on a Lobovsky et al. (2014) 2D dam break.

Writes the case (probes dx/2 off the far wall at the sensor heights), runs
each variant one at a time and tabulates sensor 1 and 2: raw peak p*, its t*,
the fluid fraction at that sample, the peak with the probe's wet flag set,
the peaks of 1 ms and 5 ms running means, the plateau (mean p* over
t* 3.9-4.1) and, for sensor 2, the peak over the water hammer of the
Ritter front speed, p*_wh = 2 c0 / sqrt(gH). --table prints the markdown
table of every completed run in --out.
p* = p / (rho g H), t* = t sqrt(g / H).
"""
import argparse, csv, json, math, os, subprocess, sys

H, G, RHO = 0.3, 9.81, 1000.0
SENSORS = {"s1": 0.003, "s2": 0.015, "s3": 0.030, "s4": 0.080}

CASE = """[case]
name = "lobovsky_spikes"
dimension = 2
[tank]
min = [0.0, 0.0]
max = [1.61, 0.6]
open = ["z+"]
[[fluid]]
min = [0.0, 0.0]
max = [0.6, 0.3]
[particles]
dx = {dx}
lattice = "cartesian"
h_over_dx = 1.3
fill = "nearest"
[boundary]
model = "mdbc"
[physics]
c0 = 22.0
kernel = "wendland"
viscosity = {{ model = "artificial", alpha = 0.02 }}
density_diffusion = {{ model = "fourtakas", delta = 0.1 }}
xsph = 0.0
[time]
end = 0.75
cfl = 0.2
integrator = "symplectic"
[output]
frame_interval = 0
series_interval = 0.01
probe_interval = 0.0001
force_interval = 0.01
checkpoint_wall = 0
"""

C = math.sqrt(G * H)
VARIANTS = {
    "baseline": [],
    "shifting": ["physics.shifting.model=fickian"],
    "shifting_c0.1": ["physics.shifting.model=fickian", "physics.shifting.coefficient=0.1"],
    "shifting_taylor": ["physics.shifting.model=fickian", "physics.shifting.correct_fields=true"],
    "delta_0.2": ["physics.density_diffusion.delta=0.2"],
    "molteni_0.1": ["physics.density_diffusion.model=molteni_colagrossi"],
    "no_diffusion": ["physics.density_diffusion.model=none"],
    "c0_10": [f"physics.c0={10 * C:.4f}"],
    "c0_15": [f"physics.c0={15 * C:.4f}"],
    "c0_20": [f"physics.c0={20 * C:.4f}"],
    "dynamic": ["boundary.model=dynamic"],
}


def write_case(path, dx):
    text = CASE.format(dx=dx)
    for name, z in SENSORS.items():
        text += f'[[probe]]\nname = "{name}"\nat = [{1.61 - dx / 2:.6f}, {z}]\n'
    with open(path, "w") as f:
        f.write(text)


def metrics(run_dir):
    series = {k: ([], [], [], []) for k in SENSORS}
    with open(os.path.join(run_dir, "probes.csv")) as f:
        for row in csv.DictReader(f):
            t, p = float(row["time_s"]), float(row["p_Pa"])
            # The corner probes sit where the kernel sum over fluid is about
            # 0.5 even in full water (the wet flag's threshold): only air,
            # a fraction below 0.1, counts as no load.
            if float(row["fraction"]) < 0.1:
                p = 0.0
            series[row["probe"]][0].append(t * math.sqrt(G / H))
            series[row["probe"]][1].append(p / (RHO * G * H))
            series[row["probe"]][2].append(float(row["fraction"]))
            series[row["probe"]][3].append(row["wet"] == "1")
    out = {}
    for k in ("s1", "s2"):
        ts, ps, fr, wet = series[k]
        i = max(range(len(ps)), key=lambda j: ps[j])
        iw = max(range(len(ps)), key=lambda j: ps[j] if wet[j] else -1e9)
        # Running means (centred windows of the samples within +-w/2).
        means = {}
        for name, width in (("mean1ms", 0.001), ("mean5ms", 0.005)):
            half = 0.5 * width * math.sqrt(G / H)
            best, best_t, lo, hi, s = -1e9, 0.0, 0, 0, 0.0
            for j in range(len(ts)):
                while hi < len(ts) and ts[hi] <= ts[j] + half:
                    s += ps[hi]
                    hi += 1
                while ts[lo] < ts[j] - half:
                    s -= ps[lo]
                    lo += 1
                if s / (hi - lo) > best:
                    best, best_t = s / (hi - lo), ts[j]
            means[name], means["t_" + name] = best, best_t
        plateau = [p for t, p in zip(ts, ps) if 3.9 <= t <= 4.1]
        out[k] = {"peak": ps[i], "t_peak": ts[i], "fraction_at_peak": fr[i],
                  "peak_wet": ps[iw],
                  "t_peak_wet": ts[iw], **means,
                  "plateau": sum(plateau) / max(1, len(plateau))}
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", default="build/damsph")
    ap.add_argument("--out", required=True)
    ap.add_argument("--dx", type=float, nargs="+", default=[0.01, 0.005])
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS))
    ap.add_argument("--table", action="store_true", help="print the markdown table of the runs in --out")
    a = ap.parse_args()
    if a.table:
        import tomllib
        results, c0s = {}, {}
        for d in sorted(os.listdir(a.out), key=lambda n: (-float(n[2:].split("mm")[0]) if n.startswith("dx") else 0, n)):
            run = os.path.join(a.out, d)
            if not d.startswith("dx") or not os.path.exists(os.path.join(run, "summary.json")):
                continue
            with open(os.path.join(run, "summary.json")) as f:
                if json.load(f).get("status") != "completed":
                    continue
            dx, v = d[2:].split("_", 1)
            key = f"{dx}/{v}"
            results[key] = metrics(run)
            with open(os.path.join(run, "case.toml"), "rb") as f:
                c0s[key] = tomllib.load(f)["physics"]["c0"]
        print(table(results, c0s))
        return
    os.makedirs(a.out, exist_ok=True)
    results_path = os.path.join(a.out, "results.json")
    results = json.load(open(results_path)) if os.path.exists(results_path) else {}
    for dx in a.dx:
        case = os.path.join(a.out, f"lobovsky_dx{dx * 1000:g}mm.toml")
        write_case(case, dx)
        for v in a.variants:
            key = f"{dx * 1000:g}mm/{v}"
            run = os.path.join(a.out, f"dx{dx * 1000:g}mm_{v}")
            if not os.path.exists(os.path.join(run, "summary.json")):
                cmd = [a.exe, "run", case, "--out", run, "--force", "--threads", "1"]
                for s in VARIANTS[v]:
                    cmd += ["--set", s]
                print(" ".join(cmd), flush=True)
                r = subprocess.run(cmd, capture_output=True, text=True)
                if r.returncode != 0:
                    print(r.stdout[-2000:], r.stderr[-2000:], flush=True)
                    results[key] = {"error": r.returncode}
                    json.dump(results, open(results_path, "w"), indent=1)
                    continue
            results[key] = metrics(run)
            json.dump(results, open(results_path, "w"), indent=1)
            m = results[key]
            print(key, " ".join(f"{k}: peak {m[k]['peak']:.2f} @ {m[k]['t_peak']:.3f}, 1ms {m[k]['mean1ms']:.2f}, "
                                f"plateau {m[k]['plateau']:.2f}" for k in ("s1", "s2")), flush=True)


def table(results, case_c0):
    """Markdown table of the results, one row per run."""
    rows = ["| dx | variant | c0 m/s | s2 peak p* (t*) | fraction | s2 1 ms | s2 5 ms | s2 plateau | "
            "s2 peak / p*_wh | s1 peak p* (t*) | s1 1 ms | s1 5 ms | s1 plateau |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for key, m in results.items():
        dx, v = key.split("/")
        if "error" in m:
            rows.append(f"| {dx} | {v} | | run failed (exit {m['error']}) | | | | | | | | | |")
            continue
        c0 = case_c0[key]
        a, b = m["s2"], m["s1"]
        # Water hammer of the Ritter front speed 2 sqrt(gH): rho c0 U / (rho g H).
        ratio = f"{a['peak'] / (2 * c0 / math.sqrt(G * H)):.2f}"
        rows.append(f"| {dx} | {v} | {c0:.1f} | {a['peak']:.2f} ({a['t_peak']:.2f}) | {a['fraction_at_peak']:.2f} | "
                    f"{a['mean1ms']:.2f} | {a['mean5ms']:.2f} | {a['plateau']:.2f} | {ratio} | "
                    f"{b['peak']:.2f} ({b['t_peak']:.2f}) | {b['mean1ms']:.2f} | {b['mean5ms']:.2f} | {b['plateau']:.2f} |")
    return "\n".join(rows)


if __name__ == "__main__":
    main()
