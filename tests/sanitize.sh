#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (-fno-sanitize-recover:
# any report fails its test). Usage: tests/sanitize.sh [ctest arguments...]
# Builds in build-asan (BUILD_DIR to change). The heap-counting tests skip themselves there
# (ASan owns malloc); they run in the ordinary build (tests/run.sh).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build-asan}
jobs=${JOBS:-$(nproc)}
"$root/tests/install-deps.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DACS_SANITIZE=ON -DACS_BUILD_BENCH=OFF
cmake --build "$build" -j "$jobs"
if [ $# -eq 0 ]; then
  set -- -LE long
fi
ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1} \
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
  ctest --test-dir "$build" --output-on-failure -j "$jobs" "$@"
