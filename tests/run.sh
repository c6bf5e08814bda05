#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The project's test command: installs what is missing, configures, builds and runs ctest.
# Exits non-zero on any failure. Usage: tests/run.sh [ctest arguments...]
# Environment: BUILD_DIR (default build), BUILD_TYPE (default RelWithDebInfo), JOBS (default nproc).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build}
jobs=${JOBS:-$(nproc)}

"$root/tests/install-deps.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-RelWithDebInfo}"
cmake --build "$build" -j "$jobs"
# Long campaigns carry the ctest label "long" and run only when asked: tests/run.sh -L long
if [ $# -eq 0 ]; then
  set -- -LE long
fi
ctest --test-dir "$build" --output-on-failure -j "$jobs" "$@"
