#!/usr/bin/env bash
# CI checks beyond the test tiers (called by .ci/run before them):
#  0. Style: every C++ file as .clang-format has it, and clang-tidy (.clang-tidy)
#     finds nothing in src/ and apps/ (scripts/check-format.sh, check-tidy.sh).
#  1. AddressSanitizer + UBSan: the unit tests, in build-asan/ (DAMSPH_SANITIZE=ON,
#     only the targets needed); regression tests too when asked for (below).
#  2. libFuzzer (clang only): the case reader and the STL reader, each for
#     FUZZ_SECONDS (default 40; longer on demand, e.g. FUZZ_SECONDS=600) from the seed corpus in fuzz/corpus/, in build-fuzz/.
# Each step prints its wall time. A finding stops the script with its input
# saved under build-fuzz/findings/. Measured on a slow 2-core host: the
# sanitizer build of the unit tests about 10 min, the unit tests
# 34 s under the sanitizers; each fuzz target 40 s (+ a few s to load the corpus).
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_seconds=${FUZZ_SECONDS:-40}
# The regression tests under the sanitizers, on demand (on a slow 2-core host
# the sanitizer build of all three targets took 16 min and these runs 11.5
# min, taking CI past its time budget): the command line (every subcommand and error path through the
# binary), the restart round trips (the checkpoint reader), read-only
# sampling (the sampling index), and the moving and floating bodies:
#   ASAN_REGRESSION_FILTER='Cli.*:Version.*:Forces.*:Floating.*:MovingObstacle.*:Restart.*:EveryIntegrator/SamplingReadsOnly.*' bash scripts/ci-extra.sh
# or the whole regression tier: ASAN_REGRESSION_FILTER='*'. CI runs none.
asan_regression_filter=${ASAN_REGRESSION_FILTER:-}
asan_targets=(unit_tests)  # regression_tests brings damsph (the command line it runs)
if [ -n "$asan_regression_filter" ]; then
  asan_targets+=(regression_tests)
fi

# The Debian packages (and the plain build of damsph that test.sh reuses).
bash scripts/setup.sh damsph

step() { echo; echo "=== ci-extra: $* ==="; }
timed() {
  local t0=$SECONDS
  "$@"
  echo "--- took $((SECONDS - t0)) s: $*"
}

step "format and clang-tidy"
timed bash scripts/check-format.sh
timed bash scripts/check-tidy.sh

step "AddressSanitizer + UBSan build (build-asan)"
# -O1 with line tables only: the level the sanitizers recommend, and it
# compiles faster than -O2 -g (the build is most of this step).
timed cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DDAMSPH_SANITIZE=ON -DDAMSPH_BUILD_BENCH=OFF -DDAMSPH_MPI=OFF -DDAMSPH_SIMD_CLONES=OFF ${DAMSPH_CMAKE_ARGS:-}
timed cmake --build build-asan --target "${asan_targets[@]}"
# Leaks are reported too; UBSan stops at the first finding (-fno-sanitize-recover).
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
step "unit tests under ASan + UBSan"
timed build-asan/tests/unit_tests --gtest_brief=1
if [ -n "$asan_regression_filter" ]; then
  step "regression tests under ASan + UBSan ($asan_regression_filter)"
  timed build-asan/tests/regression_tests --gtest_brief=1 --gtest_filter="$asan_regression_filter"
fi

if ! command -v clang++ > /dev/null; then
  echo "ci-extra: clang++ not found, fuzzing skipped (apt-get install clang libomp-dev)" >&2
  exit 1
fi
step "libFuzzer build (clang, build-fuzz)"
timed cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DDAMSPH_FUZZ=ON -DDAMSPH_BUILD_TESTS=OFF -DDAMSPH_BUILD_BENCH=OFF -DDAMSPH_MPI=OFF ${DAMSPH_CMAKE_ARGS:-}
timed cmake --build build-fuzz --target fuzz_case_reader fuzz_stl_reader
mkdir -p build-fuzz/findings
for target in case_reader stl_reader; do
  corpus=fuzz/corpus/${target%_reader}
  work=build-fuzz/corpus-$target  # new inputs go here, the shipped seeds stay as they are
  mkdir -p "$work"
  step "fuzz_$target for $fuzz_seconds s (seeds: $corpus)"
  log=build-fuzz/fuzz_$target.log
  # Leaks are the sanitizer step's job: here a leak would stop the run far from its input.
  t0=$SECONDS
  rc=0
  build-fuzz/fuzz/fuzz_$target -max_total_time="$fuzz_seconds" -detect_leaks=0 -print_final_stats=1 \
    -artifact_prefix=build-fuzz/findings/$target- "$work" "$corpus" > "$log" 2>&1 || rc=$?
  grep -E "DONE|stat::number_of_executed_units|stat::average_exec_per_sec|ERROR|SUMMARY" "$log" || true
  echo "--- took $((SECONDS - t0)) s: fuzz_$target (log: $log)"
  if [ $rc -ne 0 ] || compgen -G "build-fuzz/findings/$target-*" > /dev/null; then
    tail -40 "$log" >&2
    echo "ci-extra: fuzz_$target failed (exit $rc); inputs: $(ls build-fuzz/findings/$target-* 2>/dev/null)" >&2
    exit 1
  fi
done
echo; echo "ci-extra: sanitizers and fuzzing passed"
