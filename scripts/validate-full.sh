#!/usr/bin/env bash
# Full validation at finer resolutions (on demand; not part of CI): the
# validation_full tests, then the full tiers of the 2D and 3D study suites
# into build/validate-2d and build/validate-3d (resumable: run again to
# continue an interrupted suite; reports in build/validate-*/report.html).
# Extra arguments go to ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh damsph_tests
(cd build && ctest -L validation_full --output-on-failure --timeout 7200 "$@")
build/damsph validate 2d --out build/validate-2d
build/damsph validate 3d --out build/validate-3d
