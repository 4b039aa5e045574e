#!/usr/bin/env bash
# Weak scaling over MPI ranks: the 2D dam break (bench/cases/val2d_130k.toml)
# and the 3D one with a building (dambreak3d.toml), each at the spacing that
# gives PER_RANK particles per rank (defaults 20000 in 2D, 25000 in 3D), on
# 1, 2, 4 and 8 ranks of one thread each (RANKS), STEPS time steps (default
# 20), frames off. More ranks than cores run oversubscribed.
#
#   bench/weak_scaling.sh [BINARY]
#
# Printed per run: ranks, particles, the wall time per step of the steps
# (summary.json step_seconds / steps) and its split: the rate pass (each
# rank's own blocks, the ranks' mean), the rate exchange (all-gather and
# waiting) and the rest, which every rank does for the whole store in
# stage 1 (docs/mpi.md); with more than one rank the pass is the ranks'
# mean and the exchange rank 0's, so the rest can read below zero by the
# imbalance. Then the efficiency, the one-rank time per fluid particle over
# this run's time per fluid particle a rank holds, scaled by the cores the ranks share
# (ideal: 1), and what stage 1's model of the compute alone
# predicts from the one-rank run (docs/mpi.md, "Weak scaling"). CASES (2d,
# 3d) picks one; DECOMPOSITION=space runs the ranks decomposed (stage 2:
# each its region and a halo; "rest" is then each rank's own part's).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="${1:-$here/../build/damsph}"
steps="${STEPS:-20}"
ranks_list="${RANKS:-1 2 4 8}"
cases="${CASES:-2d 3d}"
cores="$(nproc)"
# damsph's own waiting (apps/damsph.cpp), for every binary, unless the caller chose.
[ -n "${OMP_WAIT_POLICY:-}${GOMP_SPINCOUNT:-}" ] || export GOMP_SPINCOUNT=300
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mpi=(mpirun --oversubscribe --bind-to none --mca mpi_yield_when_idle 1)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)

declare -A file=([2d]=val2d_130k [3d]=dambreak3d)
declare -A per_rank=([2d]="${PER_RANK_2D:-20000}" [3d]="${PER_RANK_3D:-25000}")
# The case's own spacing and particle count, to scale dx by (N_case / N)^(1/dim).
declare -A dx0=([2d]=0.004 [3d]=0.0085) n0=([2d]=127505 [3d]=173062) dim=([2d]=2 [3d]=3)

printf '%-4s %5s %9s %12s %9s %9s %9s %10s %10s\n' case ranks particles "step ms" "pass" "exchange" "rest" efficiency model
for c in $cases; do
  rows="$work/$c.rows"
  : >"$rows"
  for r in $ranks_list; do
    dx="$(python3 -c "print(f'{${dx0[$c]} * (${n0[$c]} / ($r * ${per_rank[$c]})) ** (1 / ${dim[$c]}):.6g}')")"
    out="$work/run"
    rm -rf "$out"
    "${mpi[@]}" -np "$r" "$bin" run "$here/cases/${file[$c]}.toml" --out "$out" --threads 1 --quiet \
      --decomposition "${DECOMPOSITION:-replicated}" \
      --set particles.dx="$dx" --set particles.fill=nearest --set time.max_steps="$steps" --set time.end=10 \
      --set output.frame_interval=0 >/dev/null 2>"$work/err" || { cat "$work/err" >&2; exit 1; }
    python3 - "$out/summary.json" "$r" >>"$rows" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
n = s["fluid_particles"] + s["boundary_particles"]
k = s["steps"]
step, rate, ex = s["step_seconds"] / k, s["rate_pass_seconds"] / k, s["rate_exchange_seconds"] / k
print(sys.argv[2], n, s["fluid_particles"], step, rate, ex, step - rate - ex)
PY
  done
  python3 - "$rows" "$c" "$cores" "${DECOMPOSITION:-replicated}" <<'PY'
import sys
rows = [l.split() for l in open(sys.argv[1])]
c, cores = sys.argv[2], int(sys.argv[3])
stage2 = len(sys.argv) > 4 and sys.argv[4] == "space"  # stage 1's model does not apply
r1, n1, f1, t1, p1, e1, o1 = (float(v) for v in rows[0])
for row in rows:
    r, n, f, t, p, e, o = (float(v) for v in row)
    share = max(1.0, r / cores)  # the ranks share the cores: a rank gets 1/share of one
    # Per fluid particle a rank holds: the pass's cost is the fluid's (a wall
    # particle costs about an eighth), and the fluid's share of the particles
    # grows as the spacing shrinks (3D: 61 % at 1 rank, 76 % at 8).
    eff = (t1 / (f1 / r1)) * share / (t / (f / r))
    # Stage 1's model of the compute alone: the rest (every rank, the whole
    # store) grows with all the particles, the pass with a rank's share of
    # the fluid. What the run loses beyond it is the exchange: the transfer,
    # and the waiting for the slowest rank.
    model_t = share * (o1 * n / n1 + p1 * (f / r) / (f1 / r1))
    model = (t1 / (f1 / r1)) * share / (model_t / (f / r)) if not stage2 else float("nan")
    print(f"{c:<4} {int(r):>5} {int(n):>9} {1e3 * t:>12.2f} {1e3 * p:>9.2f} {1e3 * e:>9.2f} {1e3 * o:>9.2f}"
          f" {eff:>10.3f} {model:>10.3f}")
PY
done
