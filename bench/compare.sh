#!/usr/bin/env bash
# Side-by-side throughput of two damsph binaries on the cases in bench/cases/.
#
#   bench/compare.sh OLD_BINARY [NEW_BINARY]
#
# NEW_BINARY defaults to build/damsph. Each case runs with 1 and 2
# threads, REPEATS times (default 3), old and new alternating, so both see the
# same machine load. Printed per case: particles, best force-evals/s of each
# binary with 1 / 2 threads, peak RSS in bytes per particle (new binary,
# 2 threads, over the whole run including frame writes, less the RSS of
# `damsph --help`: the executable and its libraries), the same per added
# particle (the marginal cost: the case against itself at twice the spacing,
# both peaks over the whole run, so the code pages a run touches and other
# fixed costs cancel), each binary's
# 1 -> 2 thread speed-up (median over the repeats of the 2-thread run over
# the 1-thread run of the same repeat), and new/old as the median of the
# alternating pairs.
# CASES (space separated names from bench/cases/) picks a subset.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
old="${1:?usage: bench/compare.sh OLD_BINARY [NEW_BINARY]}"
new="${2:-$here/../build/damsph}"
repeats="${REPEATS:-3}"
cases="${CASES:-val2d_21k val2d_130k dambreak3d}"
# Both binaries wait as damsph does by default (apps/damsph.cpp: a short
# spin; old builds spun for milliseconds, which measures the machine's load,
# not the code), unless the caller set a policy.
[ -n "${OMP_WAIT_POLICY:-}${GOMP_SPINCOUNT:-}" ] || export GOMP_SPINCOUNT=300
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# One run: prints "force_evals_per_s particles peak_rss_kib".
# Extra arguments go to `damsph run`.
run_one() {
  local bin="$1" case_file="$2" threads="$3" out="$work/run"
  shift 3
  rm -rf "$out"
  OMP_NUM_THREADS="$threads" /usr/bin/time -f '%M' -o "$work/rss" "$bin" run "$case_file" --out "$out" --threads "$threads" \
    --quiet "$@" >/dev/null 2>"$work/err" || { cat "$work/err" >&2; return 1; }
  python3 - "$out/summary.json" "$work/rss" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
rss = open(sys.argv[2]).read().split()[-1]
print(s["particle_force_evaluations_per_second"], s["fluid_particles"] + s["boundary_particles"], rss)
EOF
}

base_kib=$(/usr/bin/time -f '%M' -o "$work/rss" "$new" --help >/dev/null 2>&1; tail -n1 "$work/rss")
printf '%-11s %9s %21s %21s %9s %9s %13s %13s\n' case particles "old M evals/s 1/2thr" "new M evals/s 1/2thr" "new B/pt" \
  "marginal" \
  "1->2 old/new" "new/old 1/2"
for name in $cases; do
  case_file="$here/cases/$name.toml"
  coarse_dx=$(python3 -c 'import sys, tomllib; print(2 * tomllib.load(open(sys.argv[1], "rb"))["particles"]["dx"])' "$case_file")
  rows="$work/$name.rows"
  : >"$rows"
  for ((r = 0; r < repeats; ++r)); do
    for t in 1 2; do
      o=$(run_one "$old" "$case_file" "$t")
      n=$(run_one "$new" "$case_file" "$t")
      echo "$t $o $n" >>"$rows"
    done
    # The water need not fit the coarse lattice exactly: only the memory counts.
    echo "c $(run_one "$new" "$case_file" 2 --set particles.dx="$coarse_dx" --set particles.fill=nearest)" >>"$rows"
  done
  python3 - "$rows" "$name" "$base_kib" <<'EOF'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
coarse = [r for r in rows if r[0] == "c"]
rows = [r for r in rows if r[0] != "c"]
best = lambda t, k: max(float(r[k]) for r in rows if r[0] == t)
ratio = lambda t: statistics.median(float(r[4]) / float(r[1]) for r in rows if r[0] == t)
# 1 -> 2 threads: the median over the repeats of each binary's 2-thread run
# over its 1-thread run of the same repeat (seconds apart, so the host's
# state, which drifts by tens of per cent, is nearly the same for both).
one, two = [r for r in rows if r[0] == "1"], [r for r in rows if r[0] == "2"]
scaling = lambda k: statistics.median(float(b[k]) / float(a[k]) for a, b in zip(one, two))
parts = int(rows[0][2])
peak = max(int(r[6]) for r in rows if r[0] == "2")
rss = (peak - int(sys.argv[3])) * 1024 / parts
marginal = (peak - max(int(r[3]) for r in coarse)) * 1024 / (parts - int(coarse[0][2]))
print(f"{sys.argv[2]:<11} {parts:>9} {best('1',1)/1e6:>10.3f} / {best('2',1)/1e6:<8.3f} "
      f"{best('1',4)/1e6:>10.3f} / {best('2',4)/1e6:<8.3f} {rss:>9.0f} {marginal:>9.0f} {scaling(1):>6.2f} / {scaling(4):<4.2f} "
      f"{ratio('1'):>6.2f} / {ratio('2'):<5.2f}")
EOF
done
