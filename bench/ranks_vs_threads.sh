#!/usr/bin/env bash
# 2 MPI ranks of 1 thread against the plain run (no mpirun) on 2 threads, on the bench cases
# (bench/cases/), alternating, REPEATS times (default 3), STEPS time steps
# (defaults 200 / 100 / 20 for val2d_21k / val2d_130k / dambreak3d), frames
# off.
#
#   bench/ranks_vs_threads.sh [BINARY]
#
# Printed per repeat and case: the ratio of 2 ranks' speed to 2 threads',
# over the whole run (summary.json particle_force_evaluations_per_second:
# start-up, MPI's included) and over the steps alone (step_seconds: what a
# long run sees), then the medians. CASES picks a subset; DECOMPOSITION=space
# runs the ranks decomposed (each its region and a halo) instead of replicated.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="${1:-$here/../build/damsph}"
repeats="${REPEATS:-3}"
cases="${CASES:-val2d_21k val2d_130k dambreak3d}"
declare -A steps=([val2d_21k]=200 [val2d_130k]=100 [dambreak3d]=20)
# damsph's own waiting (apps/damsph.cpp), for every binary, unless the caller chose.
[ -n "${OMP_WAIT_POLICY:-}${GOMP_SPINCOUNT:-}" ] || export GOMP_SPINCOUNT=300
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mpi=(mpirun --oversubscribe --bind-to none --mca mpi_yield_when_idle 1)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)

# One run: prints "whole_run_rate steps_rate".
run_one() {
  local ranks="$1" threads="$2" c="$3" out="$work/run"
  rm -rf "$out"
  local launch=("${mpi[@]}" -np "$ranks")
  local extra=(--decomposition "${DECOMPOSITION:-replicated}")
  [ "$ranks" -eq 1 ] && launch=() && extra=()  # the plain run: no mpirun
  "${launch[@]}" "$bin" run "$here/cases/$c.toml" --out "$out" --threads "$threads" --quiet "${extra[@]}" \
    --set time.end=1 --set time.max_steps="${STEPS:-${steps[$c]:-50}}" --set output.frames=false >/dev/null \
    2>"$work/err" || { cat "$work/err" >&2; return 1; }
  python3 - "$out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
n = s["fluid_particles"] + s["boundary_particles"]
print(s["particle_force_evaluations_per_second"], s["steps"] * n / s["step_seconds"])
PY
}

printf '%-11s %6s %12s %12s\n' case repeat "whole run" "steps only"
for c in $cases; do
  rows="$work/$c.rows"
  : >"$rows"
  for ((k = 1; k <= repeats; ++k)); do
    read -r tw ts < <(run_one 1 2 "$c")
    read -r rw rs < <(run_one 2 1 "$c")
    python3 -c "print(f'{\"$c\":<11} {$k:>6} {$rw / $tw:>12.3f} {$rs / $ts:>12.3f}')" | tee -a "$rows"
  done
  python3 - "$rows" "$c" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
w = statistics.median(float(r[2]) for r in rows)
s = statistics.median(float(r[3]) for r in rows)
print(f"{sys.argv[2]:<11} {'median':>6} {w:>12.3f} {s:>12.3f}")
PY
done
