#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Lockstep round trip of acs_task beside the raw Cyclone DDS baseline (dds_echo: the same
# types, QoS and DDS adapter answering without executive or controller), in the same run,
# over UDP on 127.0.0.1 and, where iceoryx is installed, over Cyclone's shared-memory
# transport (a private iox-roudi, sim/with-roudi.sh), with where each round trip goes.
#   tests/bench/loopback_bench.sh [BUILD_DIR] [DURATION_S] [JSON_OUT]
#   (default build, 1500 s = 15 001 cycles; JSON_OUT: also write the figures there)
# Environment: LOOPBACK_TRANSPORTS (default "udp shm"; shm is skipped, and said so, without
# iox-roudi), DOMAIN_BASE (domains base..base+3; default 150 + PID % 40, keep within
# 150..199). A random discovery tag per run (isolation from any other run on the machine).
# Stages (wall clock, the clock of Cyclone's source timestamps, so spans cross the two
# processes): the simulator's sample write; the controller's span, from the sample's write to
# the answer's write (for acs_task split by --stage-timing into the sample's delivery to the
# control thread, control, the hand-off to the output thread); the answer's delivery (its
# write included); the simulator's own step between an answer and the next sample.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=$(realpath -m "${1:-$root/build}")
duration=${2:-1500}
json_out=${3:+$(realpath -m "$3")}
transports=${LOOPBACK_TRANSPORTS:-udp shm}
# A discovery tag of this run's own (Cyclone DDS <Discovery><Tag>): no other run on this
# machine sees its traffic, whatever domain it uses (ACS_DDS_TAG overrides it).
tag=${ACS_DDS_TAG:-acs-bench-$(id -u)-$$-$(od -An -N8 -tx1 /dev/urandom | tr -d ' \n')}
tmp=$(mktemp -d "$build/loopback-bench.XXXXXX")
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT
cd "$root"
run() {  # label transport domain peer-command...: one lockstep flight, figures to $tmp/label.*
  local label=$1 transport=$2 domain=$3
  shift 3
  local xml=config/cyclonedds-loopback.xml shm=()
  if [ "$transport" = shm ]; then  # both sides as [dds] shared_memory = true
    xml=config/cyclonedds-shm.xml shm=(--shared-memory)
  fi
  CYCLONEDDS_URI="file://$root/$xml,<Discovery><Tag>$tag</Tag></Discovery>" \
    "$@" "${shm[@]}" --domain "$domain" >"$tmp/$label.peer.log" 2>&1 &
  local pid=$!
  CYCLONEDDS_URI="file://$root/$xml,<Discovery><Tag>$tag</Tag></Discovery>" \
    "$build/sim/app/acs_sim" --scenario config/scenarios/example1.toml --controller dds-lockstep \
    "${shm[@]}" --domain "$domain" --duration "$duration" --out "$tmp/$label" --no-plots --quiet
  kill -TERM "$pid"; wait "$pid" || true
}
base=${DOMAIN_BASE:-$(( 150 + $$ % 40 ))}
labels=()
for transport in $transports; do
  if [ "$transport" = shm ] && ! command -v iox-roudi >/dev/null; then
    echo "loopback_bench: shared memory skipped: iox-roudi not installed (tests/install-deps.sh iceoryx)" >&2
    continue
  fi
  d=$base
  [ "$transport" = shm ] && d=$((base + 2))
  body="$(declare -f run); tmp='$tmp' root='$root' build='$build' duration='$duration' tag='$tag'
    run raw_$transport $transport $d '$build/tests/bench/dds_echo'
    run task_$transport $transport $((d + 1)) '$build/src/task/acs_task' --config config/acs.toml --lockstep --stage-timing"
  if [ "$transport" = shm ]; then
    ACS_KEEP_PATHS="$build $tmp" "$root/sim/with-roudi.sh" bash -c "set -euo pipefail; $body"
  else
    bash -c "set -euo pipefail; $body"
  fi
  labels+=("raw_$transport" "task_$transport")
done
python3 - "$tmp" "$json_out" "${labels[@]}" <<'PY'
import json, re, sys
tmp, out, labels = sys.argv[1], sys.argv[2], sys.argv[3:]
res = {}
for lb in labels:
    d = json.load(open(f"{tmp}/{lb}/summary.json"))["dds"]
    r = {"p50_us": d["round_trip_p50_s"] * 1e6, "p99_us": d["round_trip_p99_s"] * 1e6,
         "cycles_per_s": d["cycles_per_s"],
         "stages_us": {k: {"p50": v["p50_s"] * 1e6, "p99": v["p99_s"] * 1e6}
                       for k, v in (d.get("round_trip_stages") or {}).items()}}
    m = re.search(r"round-trip stages \(ns, p50/p99/max\): (.*)", open(f"{tmp}/{lb}.peer.log").read())
    if m:
        for name, p50, p99 in re.findall(r"(\w+) (\d+)/(\d+)/\d+ over \d+", m.group(1)):
            r["stages_us"]["task_" + name] = {"p50": int(p50) / 1e3, "p99": int(p99) / 1e3}
    res[lb] = r
for t in ("udp", "shm"):
    if f"raw_{t}" in res and f"task_{t}" in res:
        res[f"ratio_p50_{t}"] = res[f"task_{t}"]["p50_us"] / res[f"raw_{t}"]["p50_us"]
        res[f"ratio_p99_{t}"] = res[f"task_{t}"]["p99_us"] / res[f"raw_{t}"]["p99_us"]
# The figures of the UDP runs under the names the bench has always used.
if "raw_udp" in res and "task_udp" in res:
    ru, tu = res["raw_udp"], res["task_udp"]
    res.update({"raw_dds_p50_us": ru["p50_us"], "raw_dds_p99_us": ru["p99_us"],
                "raw_dds_cycles_per_s": ru["cycles_per_s"], "acs_task_p50_us": tu["p50_us"],
                "acs_task_p99_us": tu["p99_us"], "acs_task_cycles_per_s": tu["cycles_per_s"],
                "ratio_p50": res["ratio_p50_udp"], "ratio_p99": res["ratio_p99_udp"]})
print(f"{'':10s} {'p50 (us)':>9s} {'p99 (us)':>9s} {'cycles/s':>9s}   stages p50 (p99), us")
for lb in labels:
    r = res[lb]
    st = ", ".join(f"{k} {v['p50']:.1f} ({v['p99']:.1f})" for k, v in r["stages_us"].items())
    print(f"{lb:10s} {r['p50_us']:9.1f} {r['p99_us']:9.1f} {r['cycles_per_s']:9.0f}   {st}")
for t in ("udp", "shm"):
    if f"ratio_p50_{t}" in res:
        print(f"acs_task / raw DDS over {t}: p50 {res[f'ratio_p50_{t}']:.3f}, p99 {res[f'ratio_p99_{t}']:.3f}")
if out:
    json.dump(res, open(out, "w"), indent=1)
PY
