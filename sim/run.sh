#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs one scenario in-process (the flight controller linked into the simulator).
#   sim/run.sh [SCENARIO] [acs_sim options...]     default: config/scenarios/example1.toml
# Installs what is missing, builds acs_sim, runs it from the project root.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
scenario=${1:-config/scenarios/example1.toml}
[ $# -gt 0 ] && shift
build=${BUILD_DIR:-$root/build}
"$root/tests/install-deps.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-RelWithDebInfo}" >/dev/null
cmake --build "$build" -j "$(nproc)" --target acs_sim >/dev/null
cd "$root"
exec "$build/sim/app/acs_sim" --scenario "$scenario" "$@"
