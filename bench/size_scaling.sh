#!/usr/bin/env bash
# Cost per particle-step against the particle count: the 2D dam break
# (bench/cases/val2d_130k.toml) at the spacings of about 1e4, 1e5 and 1e6
# particles, and the 3D dam break with a building (dambreak3d.toml) at about
# 1e5, 5e5 and 2e6, each for STEPS time steps (default 20) on THREADS
# threads (default 2), frames off.
#
#   bench/size_scaling.sh [BINARY]
#
# BINARY defaults to build/damsph. Printed per run: particles, the steps'
# own cost (summary.json step_ns_per_particle: rate passes, integration,
# reorder, health checks; no setup or output) and the whole run's wall time
# per particle-step; the same per fluid particle-step (a wall particle
# costs about an eighth of a fluid one, and the walls' share of the
# particles falls as the spacing shrinks: 3D 29 % at 1e5, 12 % at 2e6); per
# case, the spread max/min of the steps' cost (the goal is flat within 20 %:
# at most 1.2). CASES (2d, 3d) picks one.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="${1:-$here/../build/damsph}"
steps="${STEPS:-20}"
threads="${THREADS:-2}"
cases="${CASES:-2d 3d}"
# damsph's own waiting (apps/damsph.cpp), for every binary, unless the caller chose.
[ -n "${OMP_WAIT_POLICY:-}${GOMP_SPINCOUNT:-}" ] || export GOMP_SPINCOUNT=300
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# Spacings: the case's own dx scaled by (N_case / N)^(1/dim); the water is
# filled to the nearest whole number of layers (a cost figure, not a result).
declare -A file=([2d]=val2d_130k [3d]=dambreak3d)
declare -A spacings=([2d]="${SPACINGS_2D:-0.0143 0.00452 0.00143}" [3d]="${SPACINGS_3D:-0.0102 0.00595 0.00357}")

printf '%-4s %9s %10s %7s %16s %16s %18s\n' case dx particles fluid "steps ns/pt-step" "whole ns/pt-step" \
  "steps ns/fluid-step"
for c in $cases; do
  rows="$work/$c.rows"
  : >"$rows"
  for dx in ${spacings[$c]}; do
    out="$work/run"
    rm -rf "$out"
    OMP_NUM_THREADS="$threads" "$bin" run "$here/cases/${file[$c]}.toml" --out "$out" --threads "$threads" --quiet \
      --set particles.dx="$dx" --set particles.fill=nearest --set time.max_steps="$steps" --set output.frame_interval=0 >/dev/null 2>"$work/err" ||
      { cat "$work/err" >&2; exit 1; }
    python3 - "$out/summary.json" "$c" "$dx" <<'PY' | tee -a "$rows"
import json, sys
s = json.load(open(sys.argv[1]))
n = s["fluid_particles"] + s["boundary_particles"]
whole = 1e9 * s["wall_seconds"] / (s["steps"] * n)
fluid = s["fluid_particles"] / n
print(f"{sys.argv[2]:<4} {sys.argv[3]:>9} {n:>10} {fluid:>7.3f} {s['step_ns_per_particle']:>16.1f} {whole:>16.1f}"
      f" {s['step_ns_per_particle'] / fluid:>18.1f}")
PY
  done
  python3 - "$rows" "$c" <<'PY'
import sys
rows = [l.split() for l in open(sys.argv[1])]
v = [float(r[4]) for r in rows]
f = [float(r[6]) for r in rows]
print(f"{sys.argv[2]:<4} spread of the steps' cost (max/min): {max(v) / min(v):.3f} a particle,"
      f" {max(f) / min(f):.3f} a fluid particle")
PY
done
