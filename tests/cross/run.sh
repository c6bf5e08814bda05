#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The cross-compilation check (docs/cross-compilation.md):
#   1. installs what is missing: the cross toolchains (toolchains/setup.sh) and the host
#      packages (tests/install-deps.sh; the loopback needs the host acs_sim);
#   2. for each cross preset configures, builds and runs its tests with ctest (aarch64: core,
#      task and unit tests under qemu-aarch64; cortex-m7: the shared Controller::step vectors
#      and the fault probe under qemu-system-arm -M mps2-an500);
#   3. the cross-architecture loopback (tests/cross/loopback.sh): Example 1 with the aarch64
#      acs_task under qemu-aarch64 against the host acs_sim over DDS, compared with the native
#      acs_task (Ψ0 and final Ψ within 1e-6 deg);
#   4. the same on the network test bed (tests/network/case.sh cross_lockstep_unicast,
#      docs/network.md): the aarch64 acs_task under qemu-aarch64 in the namespace board, the
#      host acs_sim in ground, over a veth with the unicast board XML; skipped (not failed)
#      where network namespaces cannot be made (not root), as the case says.
# Every step runs even when an earlier one failed (a preset's tests only when it built, the
# loopback only when the aarch64 preset built); prints the time of each step and exits
# non-zero if any failed. Re-running is incremental: installs and builds are no-ops when
# nothing changed, the tests run again.
# Usage: tests/cross/run.sh [preset...]    (default: aarch64 cortex-m7; the loopback runs when
#                                           the list has aarch64)
# Environment: ACS_CROSS_SKIP_SETUP=1 skips the installs; ACS_CROSS_SKIP_LOOPBACK=1 skips 3
#   and 4;
#   ACS_HOST_BUILD: host build directory for the loopback's acs_sim, relative to the project
#   root or absolute (default build/host, the host preset, configured and built when missing;
#   .ci/run passes the build tests/run.sh has just made).
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"

t_all=$(date +%s)
results=()
failed=0
# step NAME COMMAND...: runs the command, records its time and result.
step() {
  local name=$1 t rc=0
  shift
  echo "=== cross: $name"
  t=$(date +%s)
  "$@" || rc=$?
  if [ "$rc" -eq 0 ]; then
    results+=("$(printf '%-28s passed %5d s' "$name" $(( $(date +%s) - t )))")
  else
    results+=("$(printf '%-28s FAILED %5d s (exit %d)' "$name" $(( $(date +%s) - t )) "$rc")")
    failed=1
  fi
  return "$rc"
}

preset_build() {
  cmake --preset "$1" && cmake --build --preset "$1"
}

# The network bed's cross case with the host build HOST (net_tap and the programs built in it;
# build/host configured with its preset when it has none, as tests/cross/loopback.sh does).
netbed_cross() {
  local host
  host=$(realpath -m "$1")
  if [ ! -f "$host/CMakeCache.txt" ]; then
    [ "$host" = "$root/build/host" ] && cmake --preset host >/dev/null || return 1
  fi
  cmake --build "$host" -j 2 --target acs_task acs_sim net_tap >/dev/null || return 1
  tests/network/case.sh cross_lockstep_unicast --task "$host/src/task/acs_task" \
    --sim "$host/sim/app/acs_sim" --tap "$host/tests/network/net_tap" \
    --task-aarch64 "$root/build/aarch64/src/task/acs_task" --out "$root/out/cross-netbed"
}

presets=("$@")
if [ ${#presets[@]} -eq 0 ]; then
  presets=(aarch64 cortex-m7)
fi

setup_ok=1
if [ "${ACS_CROSS_SKIP_SETUP:-0}" != 1 ]; then
  step "setup (cross toolchains)" toolchains/setup.sh || setup_ok=0
  step "setup (host packages)" tests/install-deps.sh || setup_ok=0
fi

loopback=0
if [ "$setup_ok" -eq 1 ]; then
  for p in "${presets[@]}"; do
    if step "$p: configure + build" preset_build "$p"; then
      [ "$p" = aarch64 ] && loopback=1
      step "$p: ctest" ctest --preset "$p"
    else
      results+=("$(printf '%-28s not run (build failed)' "$p: ctest")")
    fi
  done
  if [ "${ACS_CROSS_SKIP_LOOPBACK:-0}" != 1 ]; then
    if [ "$loopback" -eq 1 ]; then
      step "cross loopback" tests/cross/loopback.sh "${ACS_HOST_BUILD:-$root/build/host}" \
        "$root/build/aarch64"
    elif [[ " ${presets[*]} " == *" aarch64 "* ]]; then
      results+=("$(printf '%-28s not run (aarch64 build failed)' "cross loopback")")
    fi
    if [ "$loopback" -eq 1 ]; then
      # Exit 77: the machine cannot make network namespaces; a skip, reported as one.
      failed_before=$failed rc=0
      step "cross on the network bed" netbed_cross "${ACS_HOST_BUILD:-$root/build/host}" || rc=$?
      if [ "$rc" -eq 77 ]; then
        unset 'results[-1]'
        results+=("$(printf '%-28s skipped (%s)' "cross on the network bed" \
          "$(sed -n 's/.*"message": "\(.*\)", "figures".*/\1/p' \
             "$root/out/cross-netbed/cross_lockstep_unicast/result.json")")")
        failed=$failed_before
      fi
    elif [[ " ${presets[*]} " == *" aarch64 "* ]]; then
      results+=("$(printf '%-28s not run (aarch64 build failed)' "cross on the network bed")")
    fi
  fi
fi

echo "=== cross: summary"
printf '  %s\n' "${results[@]}"
if [ "$failed" -ne 0 ]; then
  echo "=== cross: FAILED after $(( $(date +%s) - t_all )) s"
  exit 1
fi
echo "=== cross: all passed in $(( $(date +%s) - t_all )) s"
