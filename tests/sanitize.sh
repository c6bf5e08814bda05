#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (-fno-sanitize-recover:
# any report fails its test). Usage: tests/sanitize.sh [ctest arguments...]
# Builds in build-asan (BUILD_DIR to change). The heap-counting tests skip themselves there
# (ASan owns malloc); they run in the ordinary build (tests/run.sh).
# SANITIZE_SCOPE=unit (what CI runs): the core, task configuration and gate, simulator and
# scenario tests only — a build without DDS, ctest -L 'unit|scenario' — in about half the
# time of the whole suite. Default (all): every test but the long ones.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
scope=${SANITIZE_SCOPE:-all}
case "$scope" in
  all) build=${BUILD_DIR:-$root/build-asan}; extra=() ;;
  unit) build=${BUILD_DIR:-$root/build-asan-unit}; extra=(-DACS_WITH_DDS=OFF) ;;
  *) echo "sanitize.sh: SANITIZE_SCOPE must be all or unit, got '$scope'" >&2; exit 2 ;;
esac
jobs=${JOBS:-$(nproc)}
"$root/tests/install-deps.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DACS_SANITIZE=ON -DACS_BUILD_BENCH=OFF "${extra[@]}"
cmake --build "$build" -j "$jobs"
if [ $# -eq 0 ]; then
  if [ "$scope" = unit ]; then
    set -- -L 'unit|scenario'
  else
    set -- -LE long
  fi
fi
ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1} \
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
  ctest --test-dir "$build" --output-on-failure -j "$jobs" "$@"
