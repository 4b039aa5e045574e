#!/usr/bin/env bash
# Checks C++ sources against .clang-format (clang-format 14, Debian 12's
# clang-format package): lists the files that differ and exits 1 if any do,
# 2 when clang-format is missing or cannot read .clang-format.
#
#   scripts/check-format.sh                  every tracked .cpp/.hpp file
#   scripts/check-format.sh --base REV       only those changed since REV
#                                            (committed or not), e.g. main
#   scripts/check-format.sh FILE...          the files given
#   --fix                                    format them in place instead
set -euo pipefail
cd "$(dirname "$0")/.."
fix=0 base=""
while [ $# -gt 0 ]; do
  case "$1" in
    --fix) fix=1; shift ;;
    --base)
      [ $# -ge 2 ] || { echo "check-format: --base needs a revision" >&2; exit 2; }
      base="$2"; shift 2 ;;
    --base=*) base="${1#--base=}"; shift ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    --) shift; break ;;
    -*) echo "check-format: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
command -v clang-format > /dev/null || { echo "check-format: clang-format not found (apt-get install clang-format)" >&2; exit 2; }

if [ -n "$base" ]; then
  [ $# -eq 0 ] || { echo "check-format: give files or --base, not both" >&2; exit 2; }
  git rev-parse --verify --quiet "$base^{commit}" > /dev/null || { echo "check-format: unknown revision '$base'" >&2; exit 2; }
  # Changed since the merge base with REV, in the work tree; deleted files drop out.
  mapfile -t files < <(git diff --name-only --diff-filter=d "$(git merge-base "$base" HEAD)" -- '*.cpp' '*.hpp')
elif [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
fi
# New files not yet added count as changed too.
if [ -n "$base" ]; then
  while IFS= read -r f; do files+=("$f"); done < <(git ls-files --others --exclude-standard -- '*.cpp' '*.hpp')
fi
if [ ${#files[@]} -eq 0 ]; then
  echo "check-format: no C++ files to check"
  exit 0
fi

# A .clang-format this clang-format cannot read is an error of its own, not
# a file that "needs formatting".
if ! err=$(clang-format --dump-config "${files[0]}" 2>&1 > /dev/null) || [ -n "$err" ]; then
  echo "check-format: $(clang-format --version | head -n 1) cannot use .clang-format:" >&2
  echo "$err" >&2
  exit 2
fi

if [ $fix -eq 1 ]; then
  clang-format -i "${files[@]}"
  echo "check-format: formatted ${#files[@]} files"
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
