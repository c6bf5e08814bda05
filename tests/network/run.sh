#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The network test bed, every case (docs/network.md): installs what is missing, builds acs_task,
# acs_sim and net_tap, runs the cases (tests/network/case.sh; the round-trip case alone first,
# then the others JOBS at a time: each has namespaces, a veth, a domain and a discovery tag of
# its own), removes everything it made, prints a table of cases, figures and verdicts and the
# time it took. Exits 1 if a case failed, 0 otherwise (skipped cases are reported as such).
#
#   tests/network/run.sh [CASE...]        (default: every case of tests/network/CMakeLists.txt)
#
# Environment: BUILD_DIR (default build), BUILD_TYPE (RelWithDebInfo), BUILD_JOBS (nproc),
# JOBS (cases at a time, default 3; the realtime cases are 10 Hz loops and use little CPU),
# OUT (default BUILD_DIR/network-cases), ACS_NET_NO_BUILD=1 (use the programs as built),
# AARCH64_BUILD (the aarch64 build of cross_lockstep_unicast, default build/aarch64: configured
# with the aarch64 preset when it has no CMakeCache.txt, the cross toolchain installed by
# toolchains/setup.sh when missing, acs_task built in it; without it the case is skipped).
# Also as ctest: ctest -L network (one test per case; skipped without network namespaces).
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${BUILD_DIR:-$root/build}
case "$build" in /*) ;; *) build=$root/$build ;; esac
out=${OUT:-$build/network-cases}
a64_build=${AARCH64_BUILD:-$root/build/aarch64}
case "$a64_build" in /*) ;; *) a64_build=$root/$a64_build ;; esac
jobs=${JOBS:-3}

all_cases=(rtt_veth_vs_loopback lockstep_loss10_both
  loss1_board_to_ground loss1_ground_to_board loss10_board_to_ground loss10_ground_to_board
  burst_both partition2_both partition10_both asymmetric_torques_blocked
  rate_limit_torques iface_restart_board delay_jitter_netem cross_lockstep_unicast secure_link)
cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=("${all_cases[@]}")

t0=$EPOCHREALTIME
if [ "${ACS_NET_NO_BUILD:-0}" != 1 ]; then
  "$root/tests/install-deps.sh" || exit 1                    # the project's set (the build)
  "$root/tests/install-deps.sh" nftables iproute2 python3 || exit 1  # the bed: nft, ip, tc; checks
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-RelWithDebInfo}" >/dev/null || exit 1
  cmake --build "$build" -j "${BUILD_JOBS:-$(nproc)}" --target acs_task acs_sim net_tap acs_ctl >/dev/null || exit 1
  if [[ " ${cases[*]} " == *" cross_lockstep_unicast "* ]]; then
    # The board build (the aarch64 preset): a failure here leaves the case to skip and say so.
    if [ ! -f "$a64_build/CMakeCache.txt" ] && [ "$a64_build" = "$root/build/aarch64" ]; then
      if ! { { "$root/toolchains/setup.sh" --check >/dev/null || "$root/toolchains/setup.sh"; } &&
             (cd "$root" && cmake --preset aarch64 >/dev/null); }; then
        echo "network: the aarch64 preset could not be configured; cross_lockstep_unicast will be skipped" >&2
      fi
    fi
    if [ -f "$a64_build/CMakeCache.txt" ]; then
      cmake --build "$a64_build" -j "${BUILD_JOBS:-$(nproc)}" --target acs_task >/dev/null ||
        echo "network: the aarch64 acs_task did not build; cross_lockstep_unicast will be skipped or fail" >&2
    fi
  fi
fi
t_built=$EPOCHREALTIME
# The program at its place in the build tree; else the first one found (but never one of a
# preset's build nested in it, e.g. build/aarch64's acs_task when BUILD_DIR is build).
exe() {
  if [ -x "$build/$2/$1" ]; then echo "$build/$2/$1"; return; fi
  find "$build" -type f -name "$1" -perm -u+x -path "*/$2/*" -not -path "$build/aarch64/*" \
    -not -path "$build/cortex-m7*/*" | head -n 1
}
task=$(exe acs_task src/task) sim=$(exe acs_sim sim/app) tap=$(exe net_tap tests/network)
ctl=$(exe acs_ctl src/ctl)
if [ -z "$task" ] || [ -z "$sim" ] || [ -z "$tap" ]; then
  echo "network: acs_task, acs_sim or net_tap not built in $build" >&2
  exit 1
fi
python=/usr/bin/python3
[ -x "$python" ] || python=$(command -v python3)
mkdir -p "$out"

declare -A running=()
stop_all() {
  local c
  for c in "${!running[@]}"; do kill -TERM "${running[$c]}" 2>/dev/null || true; done
  for c in "${!running[@]}"; do wait "${running[$c]}" 2>/dev/null || true; done
  running=()
}
trap 'echo "network: interrupted; stopping the cases (each removes its own namespaces)" >&2; stop_all; exit 130' INT
trap 'stop_all; exit 143' TERM HUP

launch() {  # CASE: case.sh in the background, its output in OUT/CASE.log
  bash "$root/tests/network/case.sh" "$1" --task "$task" --sim "$sim" --tap "$tap" \
    --python "$python" --out "$out" --task-aarch64 "$a64_build/src/task/acs_task" ${ctl:+--ctl "$ctl"} \
    >"$out/$1.log" 2>&1 &
  running[$1]=$!
  echo "network: started $1"
}
reap() {  # waits until fewer than $1 cases run
  local c
  while [ ${#running[@]} -ge "$1" ]; do
    for c in "${!running[@]}"; do
      if ! kill -0 "${running[$c]}" 2>/dev/null; then
        wait "${running[$c]}"
        echo "network: $c finished (exit $?)"
        unset "running[$c]"
      fi
    done
    if [ ${#running[@]} -ge "$1" ]; then sleep 0.5 & wait $!; fi  # (a trapped signal ends the wait)
  done
}

for c in "${cases[@]}"; do
  case "$c" in  # alone: round trips (lockstep, both cores busy)
    rtt_veth_vs_loopback|lockstep_loss10_both|cross_lockstep_unicast|secure_link) alone=1 ;;
    *) alone=0 ;;
  esac
  if [ "$alone" = 1 ]; then
    reap 1
    launch "$c"
    reap 1
  else
    reap "$jobs"
    launch "$c"
  fi
done
reap 1
t_end=$EPOCHREALTIME

# The namespaces these cases made (each case's notes name them) must all be gone.
left=0
for c in "${cases[@]}"; do
  for ns in $(sed -n 's/^namespaces \([^ ]*\) \([^ ]*\),.*/\1 \2/p' "$out/$c/notes" 2>/dev/null); do
    if ip netns list 2>/dev/null | grep -qw -- "$ns"; then
      echo "network: namespace $ns of $c still exists" >&2
      left=$((left + 1))
    fi
  done
done
"$python" - "$out" "$t0" "$t_built" "$t_end" "$left" "${cases[@]}" <<'EOF'
import json, os, sys
out, t0, tb, te, left = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5])
cases = sys.argv[6:]
rows, bad = [], 0
for c in cases:
    p = os.path.join(out, c, "result.json")
    r = json.load(open(p)) if os.path.exists(p) else {"verdict": "failed", "summary": "no result (see log)"}
    v = r["verdict"]
    bad += v == "failed"
    text = r.get("summary") or r.get("message", "")
    if v == "failed":
        text += " | failed: " + "; ".join(r.get("failures", []))[:300]
    rows.append((c, v.upper(), f"{r.get('figures', {}).get('wall_s', 0):.0f}", text))
w = max(len(x[0]) for x in rows)
print()
print(f"{'case':<{w}}  {'verdict':<7}  {'wall s':>6}  figures")
print(f"{'-' * w}  -------  ------  -------")
for c, v, t, text in rows:
    print(f"{c:<{w}}  {v:<7}  {t:>6}  {text}")
print()
print(f"network: {len(rows)} cases, {sum(r[1] == 'PASSED' for r in rows)} passed, {bad} failed, "
      f"{sum(r[1] == 'SKIPPED' for r in rows)} skipped; build/installs {tb - t0:.0f} s, cases {te - tb:.0f} s "
      f"(wall); namespaces left behind: {left}; logs and records in {out}")
sys.exit(1 if bad or left else 0)
EOF
