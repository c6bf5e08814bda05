#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# A campaign on a real Slurm (issue 16 item 6): starts a single-node Slurm of its own on this
# machine — munged, slurmctld and slurmd with a minimal slurm.conf for localhost in a
# temporary directory (its own ports, state and spool directories, munge key and socket;
# nothing system-wide is read or changed) —, submits a campaign with sim/slurm/submit.sh (a
# job array of one shard per task and the merge job after it, --dependency=afterok), waits
# for the merge (bounded), and compares campaign.json and campaign.csv byte for byte with the
# single-process run of the same campaign. Stops the daemons and removes the directory on
# every exit (trap).
#
#   tests/slurm/run.sh ACS_SIM [CASES [SHARDS]]     (default 40 cases in 4 shards)
#
# Exit 0: equal; 1: a failure (what differed, the logs); 77: skipped, with the reason (the
# slurm-wlm or munge packages missing — tests/install-deps.sh slurm-wlm munge —, or a daemon
# that cannot start here). ctest label "slurm" (tests/CMakeLists.txt). ACS_SLURM_KEEP=1 keeps
# the directory; ACS_SLURM_KEEP=fail keeps it after a failure. ACS_SLURM_SCENARIO and
# ACS_SLURM_KIND choose another campaign (default: pass-medium.toml, passes);
# ACS_SLURM_TIMEOUT_S bounds the wait for the merge (default 300 s).
#
# Configuration (the one that runs in an unprivileged-cgroup container as well as on a host):
# ProctrackType=proctrack/linuxproc (processes tracked through /proc parentage: no cgroup
# mount or delegation needed), TaskPlugin=task/none (no affinity or cgroup confinement),
# JobAcctGatherType=jobacct_gather/none, AccountingStorageType=accounting_storage/none (no
# slurmdbd), SelectType=select/cons_tres with CR_Core, SlurmUser=root and the node's real
# CPU count and memory.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
acs_sim=${1:?usage: tests/slurm/run.sh ACS_SIM [CASES [SHARDS]]}
cases=${2:-40}
shards=${3:-4}
scenario=${ACS_SLURM_SCENARIO:-$root/config/scenarios/pass-medium.toml}
campaign=(--scenario "$scenario" --campaign-kind "${ACS_SLURM_KIND:-passes}" --campaign "$cases")
# ACS_SLURM_REFERENCE_EXTRA: options added to the single-process run only (e.g.
# "--campaign-seed 7": another campaign, to see the comparison fail).
read -r -a reference_extra <<<"${ACS_SLURM_REFERENCE_EXTRA:-}"

skip() { echo "slurm: SKIPPED: $*" >&2; exit 77; }
fail() { echo "slurm: FAIL: $*" >&2; exit 1; }

for b in munged mungekey slurmctld slurmd sbatch scontrol squeue; do
  command -v "$b" >/dev/null 2>&1 || [ -x "/usr/sbin/$b" ] ||
    skip "$b not found: install the packages with tests/install-deps.sh slurm-wlm munge"
done
PATH=$PATH:/usr/sbin
[ "$(id -u)" -eq 0 ] || skip "slurmd must run as root (it starts each job as its user); run as root"
acs_sim=$(realpath "$acs_sim")
[ -x "$acs_sim" ] || fail "$acs_sim: not an executable"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/acs-slurm.XXXXXX")
chmod 700 "$tmp"
pids=()
cleanup() {
  local rc=$?
  # Our own jobs, then our own daemons (by the pids we started), then the directory.
  if [ -f "$tmp/slurm.conf" ] && [ ${#pids[@]} -gt 0 ]; then
    SLURM_CONF=$tmp/slurm.conf timeout 10 scancel --quiet --user "$(id -un)" >/dev/null 2>&1 || true
  fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    kill -TERM "${pids[i]}" 2>/dev/null || true
  done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2>/dev/null || true
  done
  if [ "${ACS_SLURM_KEEP:-0}" = 1 ] || { [ "$rc" -ne 0 ] && [ "$rc" -ne 77 ] && [ "${ACS_SLURM_KEEP:-0}" = fail ]; }; then
    echo "slurm: kept $tmp" >&2
  else
    rm -rf "$tmp"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

show_logs() {
  for f in "$tmp"/log/*.log "$tmp"/out/slurm-*.out; do
    [ -f "$f" ] || continue
    echo "---- $f (last 30 lines)" >&2
    tail -n 30 "$f" >&2
  done
}

# Free TCP ports for slurmctld and slurmd (the kernel's choice: bind to port 0).
free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
ctld_port=$(free_port) && slurmd_port=$(free_port) || skip "no python3 to pick free ports"
[ "$ctld_port" != "$slurmd_port" ] || slurmd_port=$((ctld_port + 1))

mkdir -p "$tmp"/{munge,state,spool,log,out,single}
# munge: a key of its own, its own socket, pid, seed and log files.
mungekey --create --keyfile="$tmp/munge/munge.key" --bits=1024 >/dev/null 2>&1 ||
  dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
sock=$tmp/munge/munge.socket
munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$sock" \
  --pid-file="$tmp/munge/munged.pid" --seed-file="$tmp/munge/munged.seed" \
  --log-file="$tmp/log/munged.log" >"$tmp/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$sock" ] && break; sleep 0.1; done
[ -S "$sock" ] || { cat "$tmp/log/munged.out" "$tmp/log/munged.log" >&2 2>/dev/null; skip "munged did not start"; }
if ! munge --socket="$sock" -n | unmunge --socket="$sock" >/dev/null 2>&1; then
  skip "munge credentials do not round-trip on $sock"
fi

host=$(hostname -s)
cpus=$(nproc)
mem_mb=$(awk '/MemTotal/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
user=$(id -un)
: >"$tmp/plugstack.conf"
cat >"$tmp/slurm.conf" <<EOF
# tests/slurm/run.sh: a single-node Slurm of its own, nothing system-wide.
ClusterName=acstest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$tmp/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
MinJobAge=600
MailProg=/bin/true
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=acsnode NodeHostname=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=acs Nodes=acsnode Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$tmp/slurm.conf

slurmctld -D -i -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N acsnode >"$tmp/log/slurmd.out" 2>&1 &
pids+=($!)

# The node idle (bounded: 60 s).
state=""
for _ in $(seq 120); do
  for p in "${pids[@]}"; do
    kill -0 "$p" 2>/dev/null || { show_logs; cat "$tmp"/log/*.out >&2; skip "a Slurm daemon exited at start (logs above)"; }
  done
  state=$(sinfo --noheader --nodes=acsnode --format=%t 2>/dev/null | tr -d ' *')
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || { show_logs; skip "the node did not come up idle (state '${state:-none}', logs above)"; }
echo "slurm: single-node Slurm up: slurmctld :$ctld_port, slurmd :$slurmd_port, node acsnode ($cpus CPUs), $tmp"

# The single-process reference.
t0=$(date +%s.%N)
"$acs_sim" "${campaign[@]}" "${reference_extra[@]}" --jobs "$cpus" --out "$tmp/single" --no-plots --quiet >"$tmp/log/single.out" 2>&1
single_rc=$?
t1=$(date +%s.%N)
[ "$single_rc" -le 1 ] || { cat "$tmp/log/single.out" >&2; fail "the single-process run exited $single_rc"; }

# The array and the merge.
ids=$("$root/sim/slurm/submit.sh" --shards "$shards" --out "$tmp/out" --acs-sim "$acs_sim" \
        --time 00:10:00 --merge-time 00:10:00 -- "${campaign[@]}" 2>"$tmp/log/submit.err") ||
  { cat "$tmp/log/submit.err" >&2; show_logs; fail "submit.sh failed"; }
read -r _ array _ merge <<<"$ids"
echo "slurm: submitted array $array (1-$shards) and merge $merge (afterok:$array)"
job_state() { scontrol show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -1 | cut -d= -f2; }
merge_state=""
deadline=$((SECONDS + ${ACS_SLURM_TIMEOUT_S:-300}))
while [ $SECONDS -lt $deadline ]; do
  merge_state=$(job_state "$merge")
  case "$merge_state" in
    COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE) break ;;
  esac
  sleep 1
done
t2=$(date +%s.%N)
scontrol show job "$merge" | grep -E 'JobState|ExitCode|Dependency' | sed 's/^ */slurm:   merge: /'
for k in $(seq "$shards"); do
  printf 'slurm:   shard %s: %s\n' "$k" "$(scontrol show job "${array}_$k" 2>/dev/null | grep -oE '(JobState|ExitCode|RunTime)=[^ ]*' | tr '\n' ' ')"
done
case "$merge_state" in
  COMPLETED|FAILED) ;;
  *) show_logs; fail "the merge job did not finish in ${ACS_SLURM_TIMEOUT_S:-300} s (state '${merge_state:-unknown}')" ;;
esac
merge_exit=$(scontrol show job "$merge" | grep -o ' ExitCode=[0-9]*' | cut -d= -f2)
[ "${merge_exit:-x}" = "$single_rc" ] ||
  { show_logs; fail "the merge job exited ${merge_exit:-?}, the single-process run $single_rc"; }
for f in campaign.json campaign.csv; do
  [ -s "$tmp/out/$f" ] || { show_logs; fail "no $f from the merge job"; }
  if ! cmp "$tmp/single/$f" "$tmp/out/$f"; then
    diff "$tmp/single/$f" "$tmp/out/$f" | head -20 >&2
    fail "$f of the merged shards differs from the single-process run's"
  fi
done
n_files=$(find "$tmp/out" -maxdepth 1 -name 'campaign-shard-*-of-*.jsonl' | wc -l)
[ "$n_files" -eq "$shards" ] || fail "$n_files shard files, expected $shards"
printf 'slurm: OK: %s cases in %s shards on Slurm: campaign.json and campaign.csv equal to the single-process run'"'"'s (%s bytes, %s bytes); single run %.1f s, Slurm submit to merge done %.1f s\n' \
  "$cases" "$shards" "$(stat -c %s "$tmp/out/campaign.json")" "$(stat -c %s "$tmp/out/campaign.csv")" \
  "$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')" "$(awk -v a="$t1" -v b="$t2" 'BEGIN { print b - a }')"
exit 0
