#!/usr/bin/env bash
# Sets up, then runs the default case (the reference study's run 1a, the
# dry-bed dam break in the 9 m flume) into runs/dam_break_1a and plots it.
set -euo pipefail
cd "$(dirname "$0")/.."
# Only the executable: the tests and benchmarks are not needed to run a case.
bash scripts/setup.sh damsph
./build/damsph run cases/2d/dam_break_1a.toml --out runs/dam_break_1a --force "$@"
/usr/bin/python3 tools/plot_run.py runs/dam_break_1a --ritter --times 0.25 0.5 0.75 1.0
