#!/usr/bin/env bash
# Checks the C++ sources against .clang-format (clang-format, Debian's
# clang-format package): lists the files that differ and exits 1 if any do.
# With --fix, formats them in place. Files may be given; default: every
# tracked .cpp/.hpp file.
set -euo pipefail
cd "$(dirname "$0")/.."
fix=0
if [ "${1:-}" = "--fix" ]; then fix=1; shift; fi
if [ $# -gt 0 ]; then files=("$@"); else mapfile -t files < <(git ls-files '*.cpp' '*.hpp'); fi
command -v clang-format > /dev/null || { echo "check-format: clang-format not found (apt-get install clang-format)" >&2; exit 2; }
if [ $fix -eq 1 ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
bad=0
for f in "${files[@]}"; do
  if ! clang-format --dry-run --Werror "$f" > /dev/null 2>&1; then
    echo "needs formatting: $f"
    bad=$((bad + 1))
  fi
done
echo "check-format: $bad of ${#files[@]} files differ from .clang-format"
[ $bad -eq 0 ]
