#!/usr/bin/env bash
# Cross-compilation check: installs the cross toolchains (toolchains/setup.sh), then for each
# cross preset configures, builds and runs its tests (aarch64: under qemu-aarch64; cortex-m7:
# under qemu-system-arm -M mps2-an500). Exits non-zero on the first failure.
# Usage: tests/cross/run.sh [preset...]    (default: aarch64 cortex-m7)
# Environment: ACS_CROSS_SKIP_SETUP=1 skips the install step.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"

if [ "${ACS_CROSS_SKIP_SETUP:-0}" != 1 ]; then
  toolchains/setup.sh
fi

presets=("$@")
if [ ${#presets[@]} -eq 0 ]; then
  presets=(aarch64 cortex-m7)
fi

for p in "${presets[@]}"; do
  echo "=== cross: $p"
  start=$(date +%s)
  cmake --preset "$p"
  cmake --build --preset "$p"
  ctest --preset "$p"
  echo "=== cross: $p passed in $(( $(date +%s) - start )) s"
done
