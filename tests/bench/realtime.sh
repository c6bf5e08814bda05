#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Wake-up lateness of acs_task at 100 Hz against acs_sim in real time, four cases: normal
# scheduling and the flight configuration, each unloaded and with the other core busy.
#   tests/bench/realtime.sh BUILD_DIR OUT_DIR
# Environment: RT_SECONDS (30 per case), RT_PRIORITY (80), RT_LOAD_MAX (0.5 per core),
# RT_SETTLE_S (90), DOMAIN_BASE (domains base..base+3; default 190 + PID % 6).
#   normal: realtime_priority = 0, mlockall = false (SCHED_OTHER, memory not locked);
#   flight: realtime_priority = RT_PRIORITY (SCHED_FIFO) and mlockall = true, with the
#           packaged unit's 1 MiB thread stacks (LimitSTACK=1M), as a board runs it
#           (docs/operations.md). In effect only where permitted (root, or RLIMIT_RTPRIO and
#           RLIMIT_MEMLOCK): the task's policy and locked memory are read back from /proc.
# Before each case tests/bench/machine_state.py waits up to RT_SETTLE_S for the load to
# settle and records it; a case that starts busy is "not comparable", not met or missed.
# Writes OUT_DIR/realtime.json and prints a line per case. Exit 1 when a case did not run or
# when, as root, the flight configuration did not take effect (SCHED_FIFO and locked memory:
# a functional check); the lateness figures themselves never fail it (a timing is not a test).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=$(realpath "$1")
out=$(realpath -m "$2")
rt_seconds=${RT_SECONDS:-30}
rt_priority=${RT_PRIORITY:-80}
load_max=${RT_LOAD_MAX:-$(python3 -c "import os; print(0.5 * os.cpu_count())")}
settle_s=${RT_SETTLE_S:-90}
base=${DOMAIN_BASE:-$(( 190 + $$ % 6 ))}
mkdir -p "$out"
cd "$root"
tag=acs-rt-$(id -u)-$$-$(od -An -N8 -tx1 /dev/urandom | tr -d ' \n')
export CYCLONEDDS_URI="file://$root/config/cyclonedds-loopback.xml,<Discovery><Tag>$tag</Tag></Discovery>"
pids=()
trap 'for p in "${pids[@]:-}"; do [ -n "$p" ] && kill -TERM "$p" 2>/dev/null || true; done' EXIT

for cfgname in normal flight; do
  if [ "$cfgname" = normal ]; then prio=0 lock=false; else prio=$rt_priority lock=true; fi
  sed -e 's/^rate_hz = 10.0 .*/rate_hz = 100.0/' \
    -e "s/^realtime_priority = 0 .*/realtime_priority = $prio/" \
    -e "s/^mlockall = true .*/mlockall = $lock/" config/acs.toml >"$out/acs-100hz-$cfgname.toml"
  grep -q '^rate_hz = 100.0' "$out/acs-100hz-$cfgname.toml"
  grep -q "^realtime_priority = $prio\$" "$out/acs-100hz-$cfgname.toml"
  grep -q "^mlockall = $lock\$" "$out/acs-100hz-$cfgname.toml"
  sed -e "s|^controller_config = .*|controller_config = \"$out/acs-100hz-$cfgname.toml\"|" \
    -e "s/^name = .*/name = \"example1-100hz-$cfgname\"/" config/scenarios/example1.toml \
    >"$out/example1-100hz-$cfgname.toml"
done
pin_task=() pin_other=()
if command -v taskset >/dev/null && [ "$(nproc)" -ge 2 ]; then
  pin_task=(taskset -c 0) pin_other=(taskset -c 1)
fi

one_case() {  # label config(normal|flight) domain load(0|1)
  local label=$1 cfgname=$2 domain=$3 load=$4 loadpid=""
  python3 "$root/tests/bench/machine_state.py" "$load_max" "$settle_s" >"$out/rt.$label.before.json"
  local wrap=()
  if [ "$cfgname" = flight ]; then wrap=(bash -c 'ulimit -s 1024 && exec "$@"' stack-1MiB); fi
  "${pin_task[@]}" "${wrap[@]}" "$build/src/task/acs_task" --config "$out/acs-100hz-$cfgname.toml" \
    --domain "$domain" >"$out/rt.$label.task.log" 2>&1 &
  local tpid=$!
  pids+=("$tpid")
  if [ "$load" = 1 ]; then  # a bounded busy loop on the other core, stopped below
    "${pin_other[@]}" bash -c "end=\$((SECONDS + $rt_seconds + 15)); while [ \$SECONDS -lt \$end ]; do :; done" &
    loadpid=$!
    pids+=("$loadpid")
  fi
  sleep 2
  # The task's own state: resident set, locked memory, the scheduling policy and priority
  # of its main thread (which runs the control loop).
  awk '/^VmRSS/ {print $2}' "/proc/$tpid/status" >"$out/rt.$label.rss_kib"
  awk '/^VmLck/ {print $2}' "/proc/$tpid/status" >"$out/rt.$label.vmlck_kib"
  awk '{print $41, $18}' "/proc/$tpid/stat" >"$out/rt.$label.sched"
  "${pin_other[@]}" "$build/sim/app/acs_sim" --scenario "$out/example1-100hz-$cfgname.toml" \
    --controller dds-realtime --domain "$domain" --duration "$rt_seconds" \
    --out "$out/rt.$label" --quiet --no-plots >"$out/rt.$label.sim.log" 2>&1 || true
  kill -TERM "$tpid"; wait "$tpid" || true
  if [ -n "$loadpid" ]; then kill -TERM "$loadpid" 2>/dev/null || true; wait "$loadpid" 2>/dev/null || true; fi
}
n=0
for cfgname in normal flight; do
  for load in 0 1; do
    label=$cfgname.$([ "$load" = 1 ] && echo loaded || echo unloaded)
    echo "realtime: acs_task at 100 Hz for ${rt_seconds} s against acs_sim ($label)" >&2
    one_case "$label" "$cfgname" $((base + n)) "$load"
    n=$((n + 1))
  done
done

python3 - "$out" "$(id -u)" <<'PY'
import json, os, re, sys
out, uid = sys.argv[1], int(sys.argv[2])
rt, problems = {}, []
for label in ("normal.unloaded", "normal.loaded", "flight.unloaded", "flight.loaded"):
    rd = lambda suffix: open(os.path.join(out, f"rt.{label}.{suffix}")).read()
    text = rd("task.log")
    m = re.search(r"wake-up lateness over (\d+) ticks: p50 (\d+) ns, p99 (\d+) ns, max (\d+) ns", text)
    if not m:
        problems.append(f"{label}: no lateness line in rt.{label}.task.log")
        continue
    h = re.search(r"heap in use \(mallinfo2, all threads\): after init (\d+) bytes, at exit (\d+) bytes", text)
    try:
        s = json.load(open(os.path.join(out, f"rt.{label}", "summary.json"))).get("dds", {})
    except OSError:
        s = {}
        problems.append(f"{label}: acs_sim wrote no summary (rt.{label}.sim.log)")
    policy, prio = (rd("sched").split() + ["?", "?"])[:2]
    vmlck = int((rd("vmlck_kib").split() or ["0"])[0])
    flight = label.startswith("flight")
    in_effect = (policy == "1" and vmlck > 0) if flight else policy == "0"  # 1 = SCHED_FIFO
    if flight and uid == 0 and not in_effect:
        problems.append(f"{label}: the flight configuration did not take effect as root "
                        f"(policy {policy}, VmLck {vmlck} KiB)")
    before = json.load(open(os.path.join(out, f"rt.{label}.before.json")))
    rt[label] = {"ticks": int(m.group(1)), "p50_us": int(m.group(2)) / 1e3,
                 "p99_us": int(m.group(3)) / 1e3, "max_us": int(m.group(4)) / 1e3,
                 "cycle_slips": (s.get("task") or {}).get("cycle_slips"),
                 "sched_policy": {"0": "SCHED_OTHER", "1": "SCHED_FIFO", "2": "SCHED_RR"}.get(policy, policy),
                 "kernel_priority": prio, "vmlck_kib": vmlck, "configuration_in_effect": in_effect,
                 "machine_before": before, "comparable": before["comparable"] and in_effect,
                 "rss_kib_after_start": int((rd("rss_kib").split() or ["0"])[0]),
                 "heap_after_init_bytes": int(h.group(1)) if h else None,
                 "heap_at_exit_bytes": int(h.group(2)) if h else None}
json.dump({"cases": rt, "problems": problems}, open(os.path.join(out, "realtime.json"), "w"), indent=1)
for label, v in rt.items():
    b = v["machine_before"]
    note = "" if v["comparable"] else (" NOT COMPARABLE: " + ("the configuration was not in effect"
            if not v["configuration_in_effect"] else "busy machine before the case"))
    print(f"real time 100 Hz {label:16s}: wake-up lateness p50 {v['p50_us']:.0f} us, p99 {v['p99_us']:.0f} us, "
          f"max {v['max_us']:.0f} us ({v['ticks']} ticks, slips {v['cycle_slips']}; {v['sched_policy']}, "
          f"VmLck {v['vmlck_kib']} KiB, RSS {v['rss_kib_after_start']} KiB; load avg before "
          f"{b['load_avg_1min']:.2f}, busy {100 * b['busy_fraction_5s']:.0f} %){note}")
for p in problems:
    print(f"realtime: FAIL: {p}")
sys.exit(1 if problems else 0)
PY
