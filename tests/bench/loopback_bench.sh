#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Lockstep round trip of acs_task beside the raw Cyclone DDS baseline (dds_echo: the same
# types, QoS and DDS adapter answering without executive or controller), in the same run.
#   tests/bench/loopback_bench.sh [BUILD_DIR] [DURATION_S] [JSON_OUT]
#   (default build, 1500 s = 15 001 cycles; JSON_OUT: also write the figures there)
# Prints p50/p99 of sample→torque and lockstep cycles per second for both, and the ratios.
# DDS domains: $DOMAIN_BASE and +1 (default 150 + PID % 40; keep within 150..199), with a
# random discovery tag per run (isolation from any other run on the machine).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${1:-$root/build}
duration=${2:-1500}
json_out=${3:-}
# A discovery tag of this run's own (Cyclone DDS <Discovery><Tag>): no other run on this
# machine sees its traffic, whatever domain it uses (ACS_DDS_TAG overrides it).
tag=${ACS_DDS_TAG:-acs-bench-$(id -u)-$$-$(od -An -N8 -tx1 /dev/urandom | tr -d ' \n')}
export CYCLONEDDS_URI="file://$root/config/cyclonedds-loopback.xml,<Discovery><Tag>$tag</Tag></Discovery>"
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT
cd "$root"
run() {  # $1 label, $2... peer command; prints "label p50_us p99_us cycles_per_s"
  local label=$1 domain=$2
  shift 2
  "$@" --domain "$domain" >"$tmp/$label.peer.log" 2>&1 &
  local pid=$!
  "$build/sim/app/acs_sim" --scenario config/scenarios/example1.toml --controller dds-lockstep \
    --domain "$domain" --duration "$duration" --out "$tmp/$label" --no-plots --quiet
  kill -TERM "$pid"; wait "$pid" || true
  python3 - "$tmp/$label/summary.json" "$label" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))["dds"]
print(sys.argv[2], d["round_trip_p50_s"] * 1e6, d["round_trip_p99_s"] * 1e6, d["cycles_per_s"])
PY
}
base=${DOMAIN_BASE:-$(( 150 + $$ % 40 ))}
raw=$(run raw_dds $base "$build/tests/bench/dds_echo")
task=$(run acs_task $((base + 1)) "$build/src/task/acs_task" --config config/acs.toml --lockstep)
python3 - "$raw" "$task" "$json_out" <<'PY'
import json, sys
r = sys.argv[1].split(); t = sys.argv[2].split()
rp50, rp99, rcps = map(float, r[1:]); tp50, tp99, tcps = map(float, t[1:])
print(f"{'':10s} {'p50 (us)':>10s} {'p99 (us)':>10s} {'cycles/s':>10s}")
print(f"{'raw DDS':10s} {rp50:10.1f} {rp99:10.1f} {rcps:10.0f}")
print(f"{'acs_task':10s} {tp50:10.1f} {tp99:10.1f} {tcps:10.0f}")
print(f"ratio p50 {tp50 / rp50:.3f}, p99 {tp99 / rp99:.3f}")
if sys.argv[3]:
    json.dump({"raw_dds_p50_us": rp50, "raw_dds_p99_us": rp99, "raw_dds_cycles_per_s": rcps,
               "acs_task_p50_us": tp50, "acs_task_p99_us": tp99, "acs_task_cycles_per_s": tcps,
               "ratio_p50": tp50 / rp50, "ratio_p99": tp99 / rp99}, open(sys.argv[3], "w"), indent=1)
PY
