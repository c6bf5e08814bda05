#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs a command beside a private iceoryx RouDi daemon, for Cyclone DDS's shared-memory
# transport (config/cyclonedds-shm.xml, [dds] shared_memory = true):
#   sim/with-roudi.sh COMMAND [ARG...]
# iceoryx 2.0 allows one RouDi per machine: it lives in /dev/shm and in fixed paths under /tmp
# (its sockets and locks), and its topics carry no DDS domain. So that no other run on this
# machine shares it, the command runs in mount and IPC namespaces of its own, with a private
# /dev/shm and a private /tmp (where the current directory, this repository or a path in
# ACS_KEEP_PATHS lies under /tmp, it stays visible at the same place). The daemon is started
# before the command and stopped after it; the exit status is the command's.
# Needs the iceoryx package (iox-roudi; tests/install-deps.sh installs it) and root, or
# unprivileged user namespaces (then the command runs as a mapped root).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ $# -eq 0 ]; then
  echo "usage: sim/with-roudi.sh COMMAND [ARG...]" >&2
  exit 2
fi
if ! command -v iox-roudi >/dev/null; then
  echo "with-roudi: iox-roudi not found (Debian package iceoryx; tests/install-deps.sh iceoryx)" >&2
  exit 2
fi

if [ "${ACS_ROUDI_INNER:-}" != 1 ]; then
  ns=(--mount --ipc --fork)
  if [ "$(id -u)" -ne 0 ]; then
    ns=(--user --map-root-user "${ns[@]}")
  fi
  if ! why=$(unshare "${ns[@]}" true 2>&1); then
    echo "with-roudi: cannot create mount and IPC namespaces (needs root or unprivileged user" \
      "namespaces): $why" >&2
    exit 2
  fi
  rc=0
  ACS_ROUDI_INNER=1 ACS_ROUDI_CWD=$PWD unshare "${ns[@]}" bash "${BASH_SOURCE[0]}" "$@" || rc=$?
  exit "$rc"
fi

# --- inside the namespaces ---
mount --make-rprivate /
exec 9</tmp  # the original /tmp, still reachable through /proc/self/fd/9 once covered
mount -t tmpfs -o size=1g,mode=1777 acs-roudi-shm /dev/shm
mount -t tmpfs -o mode=1777 acs-roudi-tmp /tmp
keep() {  # a path under the original /tmp: its top directory made visible again in place
  local p first
  p=$(realpath -m "$1")
  case $p in
    /tmp/?*)
      first=${p#/tmp/}
      first=${first%%/*}
      if [ -e "/proc/self/fd/9/$first" ] && ! mountpoint -q "/tmp/$first"; then
        if [ -d "/proc/self/fd/9/$first" ]; then mkdir -p "/tmp/$first"; else : >"/tmp/$first"; fi
        mount --no-canonicalize --bind "/proc/self/fd/9/$first" "/tmp/$first"
      fi ;;
  esac
}
keep "$root"
keep "$ACS_ROUDI_CWD"
for p in ${ACS_KEEP_PATHS:-}; do keep "$p"; done
exec 9<&-
cd "$ACS_ROUDI_CWD"

log=$(mktemp /tmp/roudi.XXXXXX.log)
iox-roudi >"$log" 2>&1 &
roudi=$!
stop_roudi() {
  kill -TERM "$roudi" 2>/dev/null || true
  wait "$roudi" 2>/dev/null || true
}
trap stop_roudi EXIT
for _ in $(seq 1 200); do
  grep -q "RouDi is ready for clients" "$log" && break
  if ! kill -0 "$roudi" 2>/dev/null; then
    echo "with-roudi: iox-roudi stopped at start-up:" >&2
    cat "$log" >&2
    exit 1
  fi
  sleep 0.05
done
if ! grep -q "RouDi is ready for clients" "$log"; then
  echo "with-roudi: iox-roudi not ready within 10 s:" >&2
  cat "$log" >&2
  exit 1
fi
rc=0
"$@" || rc=$?
stop_roudi
trap - EXIT
exit "$rc"
