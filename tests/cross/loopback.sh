#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Cross-architecture loopback: Example 1 flown by the aarch64 acs_task (under qemu-aarch64)
# against the x86-64 host acs_sim over Cyclone DDS on loopback, in lockstep, and the same with
# the native (x86-64) acs_task; then the aarch64 acs_task again on the DDS Security profile
# (a test PKI made by config/security/make-pki.sh in the output folder; both programs with
# --security; config/security/cyclonedds-secure-loopback.xml), when the aarch64 build has it
# (OpenSSL: toolchains/setup.sh installs libssl-dev:arm64). Prints Ψ0 and final Ψ of the runs
# and their difference and exits non-zero unless every run completed (status ok, no missing
# replies), all have the same number of steps, and Ψ agrees within 1e-6 deg at every step
# (Ψ0 and final Ψ alone are too weak a check: final Ψ is 2e-6 deg).
# Usage: tests/cross/loopback.sh [HOST_BUILD] [AARCH64_BUILD]
#   HOST_BUILD     host build with acs_sim and acs_task (default build/host: the host preset)
#   AARCH64_BUILD  aarch64 cross build with acs_task (default build/aarch64: the aarch64 preset)
#   A default directory is configured with its preset when it has no CMakeCache.txt; the two
#   programs are (re)built in whichever directory is used (a no-op when up to date).
# Environment: ACS_DOMAIN (default: from the process id, 200..229; the native run uses
#   ACS_DOMAIN + 1), ACS_DDS_TAG (discovery tag, default random per run), ACS_CROSS_OUT (default out/cross-loopback), ACS_CROSS_TIMEOUT (seconds
#   per run before the task is killed, default 900).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd -P)
# Directories given on the command line are relative to the caller's directory.
host_build=$(realpath -m "${1:-$root/build/host}")
a64_build=$(realpath -m "${2:-$root/build/aarch64}")
cd "$root"

scenario=config/scenarios/example1.toml
config=config/acs.toml
tol_deg=1e-6
run_timeout=${ACS_CROSS_TIMEOUT:-900}
out=${ACS_CROSS_OUT:-$root/out/cross-loopback}
domain=${ACS_DOMAIN:-$(( 200 + $$ % 30 ))}
# A discovery tag of this run's own (Cyclone DDS <Discovery><Tag>): no other run on this
# machine sees its traffic, whatever domain it uses (sim/loopback.sh does the same).
tag=${ACS_DDS_TAG:-acs-cross-$(id -u)-$$-$(od -An -N8 -tx1 /dev/urandom | tr -d ' \n')}
export CYCLONEDDS_URI="file://$root/config/cyclonedds-loopback.xml,<Discovery><Tag>$tag</Tag></Discovery>"

t_all=$(date +%s.%N)
elapsed() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }

# build DIR PRESET TARGET...: configure DIR with PRESET if it is the default and unconfigured,
# then build the targets.
build() {
  local dir=$1 preset=$2
  shift 2
  if [ ! -f "$dir/CMakeCache.txt" ]; then
    if [ "$dir" = "$root/build/$preset" ]; then
      cmake --preset "$preset" >/dev/null
    else
      echo "cross-loopback: $dir is not a configured build directory" >&2
      exit 2
    fi
  fi
  cmake --build "$dir" -j 2 --target "$@" >/dev/null
}
t=$(date +%s.%N)
build "$host_build" host acs_sim acs_task
build "$a64_build" aarch64 acs_task
echo "cross-loopback: builds up to date in $(elapsed "$t") s"

sim=$host_build/sim/app/acs_sim
native_task=$host_build/src/task/acs_task
a64_task=$a64_build/src/task/acs_task
if ! readelf -h "$a64_task" 2>/dev/null | grep -q 'Machine: *AArch64'; then
  echo "cross-loopback: $a64_task is not an aarch64 program" >&2
  exit 2
fi
qemu=$(command -v qemu-aarch64) || { echo "cross-loopback: qemu-aarch64 not found" >&2; exit 2; }
# The same emulator prefix rule as toolchains/aarch64-linux-gnu.cmake.
if [ -e /lib/ld-linux-aarch64.so.1 ]; then
  qemu_prefix=/
else
  qemu_prefix=/usr/aarch64-linux-gnu
fi

task_pid=
cleanup() {
  if [ -n "$task_pid" ] && kill -0 "$task_pid" 2>/dev/null; then
    kill -TERM "$task_pid" 2>/dev/null || true
    for _ in $(seq 100); do kill -0 "$task_pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$task_pid" 2>/dev/null || true
  fi
}
trap cleanup EXIT

# fly NAME DOMAIN TASK_COMMAND...: starts the task, runs acs_sim against it into $out/NAME,
# stops the task. The task runs under timeout -s KILL (a hung qemu ignores SIGTERM): after
# run_timeout seconds it is killed; a SIGTERM to timeout is passed on to the task, and -k
# kills it 10 s later if it has not stopped.
fly() {
  local name=$1 dom=$2
  shift 2
  local sim_extra=()
  if [ -n "${FLY_SIM_ARGS:-}" ]; then
    read -r -a sim_extra <<<"$FLY_SIM_ARGS"
  fi
  local dir=$out/$name rc=0 task_rc=0 t
  rm -rf "$dir"
  mkdir -p "$dir"
  t=$(date +%s.%N)
  timeout -k 10 -s KILL "$run_timeout" "$@" --config "$config" --lockstep --domain "$dom" \
    >"$dir/task.log" 2>&1 &
  task_pid=$!
  timeout -s KILL "$run_timeout" "$sim" --scenario "$scenario" --controller dds-lockstep \
    --domain "$dom" --no-plots --quiet --out "$dir" --reply-timeout 10 --connect-timeout 60 \
    "${sim_extra[@]}" >"$dir/sim.log" 2>&1 || rc=$?
  kill -TERM "$task_pid" 2>/dev/null || true
  wait "$task_pid" || task_rc=$?
  task_pid=
  echo "cross-loopback: $name run (domain $dom) in $(elapsed "$t") s;" \
    "acs_sim exit $rc, acs_task exit $task_rc"
  if [ "$rc" -ne 0 ] || [ "$task_rc" -ne 0 ]; then
    echo "cross-loopback: $name run failed; logs:" >&2
    tail -n 5 "$dir/sim.log" "$dir/task.log" >&2 || true
    return 1
  fi
}

# json FILE KEY: a top-level number or string of summary.json.
json() {
  sed -n "s/^  \"$2\": \"\{0,1\}\([^\",]*\)\"\{0,1\},\{0,1\}\$/\1/p" "$1" | head -n 1
}

echo "cross-loopback: $scenario, acs_task $config, lockstep over DDS on loopback"
echo "cross-loopback: aarch64 acs_task under $qemu -L $qemu_prefix; native acs_task; host acs_sim"
fail=0
fly aarch64 "$domain" "$qemu" -L "$qemu_prefix" "$a64_task" || fail=1
fly native $(( domain + 1 )) "$native_task" || fail=1
runs=(aarch64 native)
# The secure profile on the board build: only if it was built with OpenSSL (the task says
# "no support" otherwise, and that is reported, not hidden).
if grep -q "\[no_support\]" <("$qemu" -L "$qemu_prefix" "$a64_task" --config "$config" \
     --security /nonexistent --check-config 2>&1); then
  echo "cross-loopback: the aarch64 acs_task has no DDS Security support (no libcrypto in its" \
    "build): the secure run is not made (toolchains/setup.sh installs libssl-dev:arm64)" >&2
  fail=1
else
  pki=$out/pki
  "$root/config/security/make-pki.sh" "$pki" >/dev/null
  secure_uri="file://$root/config/security/cyclonedds-secure-loopback.xml,<Discovery><Tag>$tag-secure</Tag></Discovery>"
  CYCLONEDDS_URI=$secure_uri FLY_SIM_ARGS="--security $pki" \
    fly aarch64-secure $(( domain + 2 )) "$qemu" -L "$qemu_prefix" "$a64_task" --security "$pki" || fail=1
  runs+=(aarch64-secure)
  if ! grep -q "secure profile: identity" "$out/aarch64-secure/task.log"; then
    echo "cross-loopback: the aarch64-secure task did not report its secure profile" >&2
    fail=1
  fi
fi
[ "$fail" -eq 0 ] || exit 1

for name in "${runs[@]}"; do
  s=$out/$name/summary.json
  status=$(json "$s" status)
  missing=$(json "$s" replies_missing)
  steps=$(json "$s" steps)
  wall=$(json "$s" wall_s)
  echo "cross-loopback: $name: status $status, steps $steps, replies missing $missing," \
    "simulator wall time $wall s"
  if [ "$status" != ok ] || [ "$missing" != 0 ]; then
    echo "cross-loopback: $name run is not a clean lockstep run" >&2
    fail=1
  fi
done

a=$out/aarch64/summary.json
n=$out/native/summary.json
for other in "${runs[@]:2}"; do
  if [ "$(json "$out/$other/summary.json" steps)" != "$(json "$n" steps)" ]; then
    echo "cross-loopback: $other flew $(json "$out/$other/summary.json" steps) steps, native $(json "$n" steps)" >&2
    fail=1
  fi
done
if [ "$(json "$a" steps)" != "$(json "$n" steps)" ]; then
  echo "cross-loopback: aarch64 flew $(json "$a" steps) steps, native $(json "$n" steps)" >&2
  fail=1
fi
for key in psi0_deg psi_final_deg; do
  va=$(json "$a" $key)
  vn=$(json "$n" $key)
  if ! awk -v a="$va" -v n="$vn" -v k="$key" -v tol="$tol_deg" 'BEGIN {
      if (a == "" || n == "" || a == "null" || n == "null") { print "cross-loopback: " k " missing"; exit 1 }
      d = a - n; if (d < 0) d = -d
      printf "cross-loopback: %-13s native %.17g  aarch64 %.17g  |difference| %.3g deg\n", k, n, a, d
      exit !(d <= tol) }'; then
    echo "cross-loopback: $key differs by more than $tol_deg deg" >&2
    fail=1
  fi
done

# Every step: Ψ (telemetry column 3) of each run against the native run's, within tol_deg.
for name in "${runs[@]}"; do
  [ "$name" = native ] && continue
  if ! awk -F, -v tol="$tol_deg" -v who="$name" 'NR == FNR { if (FNR > 1) p[FNR] = $3; n = FNR; next }
      FNR > 1 { if (!(FNR in p)) { bad = 1; next } d = $3 - p[FNR]; if (d < 0) d = -d; if (d > m) { m = d; s = $1 } }
      END { printf "cross-loopback: %s: largest |Ψ difference| from native over the run %.3g deg (at step %s)\n", who, m, s
            exit !(m <= tol && !bad && FNR == n) }' \
      "$out/native/telemetry.csv" "$out/$name/telemetry.csv"; then
    echo "cross-loopback: $name: Ψ differs from the native run by more than $tol_deg deg at some step" >&2
    fail=1
  fi
done

if [ "$fail" -ne 0 ]; then
  echo "cross-loopback: FAILED ($(elapsed "$t_all") s)" >&2
  exit 1
fi
echo "cross-loopback: passed (${runs[*]}: Ψ agrees within $tol_deg deg at every step) in $(elapsed "$t_all") s"
