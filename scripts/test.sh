#!/usr/bin/env bash
# Sets up, then runs the CI tiers: unit, regression and quick validation.
# Full validation at the study's resolutions: scripts/validate-full.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
# The executable and every test program (damsph_tests), not the benchmarks.
bash scripts/setup.sh damsph_tests
cd build
# One test process per core, each on one OpenMP thread (tests that compare
# thread counts set their own): on 2 cores this finishes the tiers sooner
# than one test at a time on every core, whose serial parts leave a core idle.
# DAMSPH_TEST_JOBS and OMP_NUM_THREADS override. (nproc without them: it
# counts OMP_NUM_THREADS as the cores.)
jobs=${DAMSPH_TEST_JOBS:-$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)}
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
ctest -L "unit|regression|validation_quick" -j "$jobs" --output-on-failure --timeout 1200 "$@"
