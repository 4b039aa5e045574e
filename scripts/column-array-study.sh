#!/usr/bin/env bash
# The reference study's column-array result in full (on demand; not part of
# CI): the 3 x 3 sweep of cases/study/arrays/column_array.toml at the study's
# dx = 0.0225 m, the same sweep at dx = 0.015 m, and how much F* moves between
# the two. About 25 min and 2 h on two free cores. Resumable: run it again
# to continue. Reports: OUT/dx-0.0225/report.html, OUT/dx-0.015/report.html,
# OUT/compare.html (OUT defaults to build/column-arrays).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/column-arrays}
bash scripts/setup.sh damsph
case=cases/study/arrays/column_array.toml
build/damsph sweep "$case" --out "$out/dx-0.0225"
build/damsph sweep "$case" --set particles.dx=0.015 --out "$out/dx-0.015"
python3 tools/sweep_compare.py --out "$out" "$out/dx-0.0225" "$out/dx-0.015"
