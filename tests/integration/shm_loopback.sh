#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# sim/loopback.sh --shm end to end (issue 16 item 3): Example 1 in lockstep over Cyclone's
# shared-memory transport, with a private iox-roudi (sim/with-roudi.sh), flies exactly the
# flight of the UDP loopback (lockstep is deterministic: telemetry.csv byte for byte), and
# the samples and torques did go through iceoryx (Cyclone's shm trace names the iceoryx
# topic of each writer).
#   tests/integration/shm_loopback.sh BUILD_DIR DOMAIN   (uses DOMAIN and DOMAIN + 1)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=$(realpath "$1")
domain=$2
work=$build/tests/integration/shm_loopback
rm -rf "$work"
mkdir -p "$work"
export ACS_LOOPBACK_NO_BUILD=1 ACS_TASK_EXE=$build/src/task/acs_task ACS_SIM_EXE=$build/sim/app/acs_sim
fail() { echo "shm_loopback: FAIL: $*" >&2; exit 1; }

trace() { echo "<Tracing><Category>shm</Category><OutputFile>$work/$1/cdds.\${CYCLONEDDS_PID}.log</OutputFile></Tracing>"; }
mkdir -p "$work/udp" "$work/shm"
ACS_DOMAIN=$domain ACS_LOOPBACK_OUT=$work/udp ACS_CYCLONEDDS_FRAGMENT=$(trace udp) \
  "$root/sim/loopback.sh" --duration 300 --no-plots --quiet
ACS_DOMAIN=$((domain + 1)) ACS_LOOPBACK_OUT=$work/shm ACS_CYCLONEDDS_FRAGMENT=$(trace shm) \
  "$root/sim/loopback.sh" --shm --duration 300 --no-plots --quiet

for f in udp shm; do
  [ -s "$work/$f/telemetry.csv" ] || fail "no telemetry from the $f run"
done
n=$(($(wc -l <"$work/shm/telemetry.csv") - 1))
[ "$n" -eq 3001 ] || fail "shared-memory run: $n telemetry rows, expected 3001"
cmp "$work/udp/telemetry.csv" "$work/shm/telemetry.csv" ||
  fail "the shared-memory flight differs from the UDP flight"
python3 - "$work/shm/summary.json" <<'PY' || fail "shared-memory run: summary"
import json, sys
d = json.load(open(sys.argv[1]))["dds"]
assert d["replies"] == 3001 and d["reply_timeouts"] == 0, d
assert d["round_trip_stages"]["controller"]["p50_s"] > 0, d["round_trip_stages"]
PY
grep -q "Writer's topic name will be DDS:Cyclone:acs_SensorSample" "$work"/shm/cdds.*.log ||
  fail "acs_sim's SensorSample writer did not use shared memory"
grep -q "Writer's topic name will be DDS:Cyclone:acs_TorqueCommand" "$work"/shm/cdds.*.log ||
  fail "acs_task's TorqueCommand writer did not use shared memory"
ls "$work"/udp/cdds.*.log >/dev/null || fail "the UDP run wrote no Cyclone trace"
if grep -q "topic name will be DDS:Cyclone" "$work"/udp/cdds.*.log; then
  fail "the UDP run used shared memory"
fi
echo "shm_loopback: 3001 lockstep cycles over shared memory, the same flight as over UDP"
