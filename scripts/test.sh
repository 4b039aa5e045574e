#!/usr/bin/env bash
# Sets up, then runs the CI tiers: unit, regression and quick validation.
# Full validation at the study's resolutions: scripts/validate-full.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
# The executable and every test program (damsph_tests), not the benchmarks.
bash scripts/setup.sh damsph_tests
cd build
ctest -L "unit|regression|validation_quick" --output-on-failure --timeout 1200 "$@"
