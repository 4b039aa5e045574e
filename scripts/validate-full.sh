#!/usr/bin/env bash
# Full validation at finer resolutions (on demand; not part of CI).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cd build
ctest -L validation_full --output-on-failure --timeout 7200 "$@"
