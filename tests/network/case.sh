#!/usr/bin/env bash
# One case of the network test bed (tests/network/, docs/network.md): acs_task in a namespace
# "board", acs_sim in a namespace "ground", joined by a veth pair (netbed.sh), a fault put on
# the link at set times, then tests/network/check.py asserts the expected behaviour from what
# the two sides and the two taps recorded.
#
#   case.sh CASE --task EXE --sim EXE --tap EXE [--python PY] [--out DIR] [--config FILE]
#           [--loss-pct P] [--fault-s S] [--fault-at S] [--rate RATE]
#
#   CASE      one of the names in case_setup below (tests/network/CMakeLists.txt lists them)
#   --config  the controller configuration (default config/acs.toml); the scenario is Example 1
#             pointed at it (acs_task and acs_sim load the same file, as sim/loopback.sh does)
#   --out     results go to DIR/CASE (default build/network-cases/CASE): logs, telemetry, summary,
#             the taps' CSV files, the link's counters, events, result.json
#   --loss-pct, --fault-s, --fault-at, --rate  change the case's loss, fault length, fault
#             start (s after the first sample) or tbf rate (what-if
#             runs, e.g. to see a check fail); the checks use the values given
# Exit: 0 passed, 1 failed, 77 skipped (no network namespaces here; ctest SKIP_RETURN_CODE).
# Isolation: the namespaces, the veth and the discovery tag are unique to the run, the DDS
# domain is the case's own; everything is removed on exit, also on failure or SIGINT/SIGTERM.
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
# shellcheck source=netbed.sh
source "$here/netbed.sh"

usage() { sed -n '2,20p' "${BASH_SOURCE[0]}" >&2; exit 2; }
[ $# -ge 1 ] || usage
case_name=$1
shift
task_exe="" sim_exe="" tap_exe="" python=/usr/bin/python3 out_root=$root/build/network-cases
config=$root/config/acs.toml
ov_loss="" ov_fault_s="" ov_fault_at="" ov_rate=""
while [ $# -gt 0 ]; do
  case "$1" in
    --task) task_exe=$2; shift 2 ;;
    --sim) sim_exe=$2; shift 2 ;;
    --tap) tap_exe=$2; shift 2 ;;
    --python) python=$2; shift 2 ;;
    --out) out_root=$2; shift 2 ;;
    --config) config=$(cd "$(dirname "$2")" && pwd)/$(basename "$2"); shift 2 ;;
    --loss-pct) ov_loss=$2; shift 2 ;;
    --fault-s) ov_fault_s=$2; shift 2 ;;
    --fault-at) ov_fault_at=$2; shift 2 ;;
    --rate) ov_rate=$2; shift 2 ;;
    *) usage ;;
  esac
done
[ -x "$task_exe" ] && [ -x "$sim_exe" ] && [ -x "$tap_exe" ] || {
  echo "case.sh: --task, --sim and --tap must name the built programs" >&2; exit 2; }
[ -x "$python" ] || python=$(command -v python3 || true)

# ---- the cases ---------------------------------------------------------------------------
# kind: realtime | rtt | lockstep_loss | netem.  profile: unicast | multicast (board XML).
# realtime: acs_task on its own 10 Hz clock, acs_sim --controller dds-realtime (wall clock);
# times in seconds after the simulator's first sample (the ground tap's ready file).
kind=realtime profile=unicast duration=20 domain=0
fault=none fault_side=both fault_at=5 fault_s=0 loss_pct=0 rate=""
case_setup() {
  case "$case_name" in
    rtt_veth_vs_loopback) kind=rtt; domain=201 ;;
    lockstep_loss10_both) kind=lockstep_loss; loss_pct=10; domain=202 ;;
    loss1_board_to_ground) fault=loss; fault_side=board; loss_pct=1; fault_at=2; duration=40; domain=203 ;;
    loss1_ground_to_board) fault=loss; fault_side=ground; loss_pct=1; fault_at=2; duration=40; domain=204 ;;
    loss10_board_to_ground) fault=loss; fault_side=board; loss_pct=10; fault_at=2; duration=40; domain=205 ;;
    loss10_ground_to_board) fault=loss; fault_side=ground; loss_pct=10; fault_at=2; duration=40; domain=206 ;;
    burst_both) fault=burst; profile=multicast; fault_at=3; fault_s=0.4; duration=25; domain=207 ;;
    partition2_both) fault=partition; profile=multicast; fault_s=2; duration=20; domain=208 ;;
    partition10_both) fault=partition; fault_s=10; duration=30; domain=209 ;;
    asymmetric_torques_blocked) fault=partition; fault_side=board; fault_s=5; duration=20; domain=210 ;;
    rate_limit_torques) fault=rate; fault_side=board; rate=12kbit; fault_s=10; duration=25; domain=211 ;;
    iface_restart_board) fault=ifrestart; fault_side=board; profile=multicast; fault_s=2; duration=20; domain=212 ;;
    delay_jitter_netem) kind=netem; domain=213 ;;
    *) echo "case.sh: unknown case '$case_name'" >&2; exit 2 ;;
  esac
}
case_setup
loss_pct=${ov_loss:-$loss_pct} fault_s=${ov_fault_s:-$fault_s} rate=${ov_rate:-$rate}
fault_at=${ov_fault_at:-$fault_at}

dir=$out_root/$case_name
rm -rf "$dir"
mkdir -p "$dir"
result() {  # VERDICT MESSAGE: result.json for run.sh when check.py does not run
  printf '{"case": "%s", "verdict": "%s", "message": "%s", "figures": {}}\n' "$case_name" "$1" "$2" >"$dir/result.json"
}

reason=$(nb_unavailable_reason)
if [ -n "$reason" ]; then
  echo "skipped: no network namespaces ($reason)"
  result skipped "no network namespaces ($reason)"
  exit 77
fi
nb_sweep_orphans
for tool in nft tc; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "FAILED: '$tool' is missing: tests/install-deps.sh nftables iproute2" >&2
    result failed "$tool missing"
    exit 1
  fi
done
if [ -z "$python" ]; then
  echo "FAILED: no python3 for the checks: tests/install-deps.sh python3" >&2
  result failed "python3 missing"
  exit 1
fi

# ---- processes and clean-up ----------------------------------------------------------------
declare -A pids=()
cleanup() {
  local name
  for name in "${!pids[@]}"; do
    kill -TERM "${pids[$name]}" 2>/dev/null || true
  done
  for name in "${!pids[@]}"; do
    for _ in $(seq 50); do kill -0 "${pids[$name]}" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "${pids[$name]}" 2>/dev/null || true
    wait "${pids[$name]}" 2>/dev/null || true
  done
  pids=()
  nb_down
}
trap cleanup EXIT
trap 'echo "case.sh: interrupted" >&2; exit 130' INT
trap 'echo "case.sh: terminated" >&2; exit 143' TERM HUP

pause() { sleep "$1" & wait $! 2>/dev/null; }   # a signal interrupts the wait at once
event() { echo "$1 $EPOCHREALTIME" >>"$dir/events"; }
note() { echo "$*" >>"$dir/notes"; }

xml() { echo "$root/config/cyclonedds-board-$1.xml"; }
# The DDS environment of one side: the board XML with this side's interface and peer, the tag.
side_env() {  # SIDE PROFILE
  local side=$1 peer
  if [ "$side" = board ]; then peer=$NB_ADDR_GROUND; else peer=$NB_ADDR_BOARD; fi
  echo "CYCLONEDDS_URI=file://$(xml "$2"),<Discovery><Tag>$tag</Tag></Discovery>"
  echo "ACS_DDS_INTERFACE=$(nb_if "$side")"
  echo "ACS_DDS_SELF=$(nb_addr "$side")"
  echo "ACS_DDS_PEER=$peer"
}
# start NAME SIDE PROFILE LOG CMD...: CMD in SIDE's namespace with its DDS environment.
# PROFILE "loopback": config/cyclonedds-loopback.xml on the namespace's own 127.0.0.1.
start() {
  local name=$1 side=$2 prof=$3 log=$4
  shift 4
  local env_list=()
  if [ "$prof" = loopback ]; then
    env_list=("CYCLONEDDS_URI=file://$root/config/cyclonedds-loopback.xml,<Discovery><Tag>$tag</Tag></Discovery>")
  else
    mapfile -t env_list < <(side_env "$side" "$prof")
  fi
  ip netns exec "$(nb_ns "$side")" env "${env_list[@]}" "$@" >"$log" 2>&1 &
  pids[$name]=$!
}
# finish NAME TIMEOUT_S: waits for NAME; its exit code in RC (124 if it had to be killed).
# (Not in a $(...) subshell: only this shell can wait for its children.)
RC=0
finish() {
  local name=$1 t=$2 pid=${pids[$1]} n
  n=$(awk -v t="$t" 'BEGIN { printf "%d", t * 10 }')
  for _ in $(seq "$n"); do kill -0 "$pid" 2>/dev/null || break; pause 0.1; done
  if kill -0 "$pid" 2>/dev/null; then
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    RC=124
  else
    wait "$pid"
    RC=$?
  fi
  unset "pids[$name]"
}
stop() {  # NAME: SIGTERM, then finish (RC)
  kill -TERM "${pids[$1]}" 2>/dev/null || true
  finish "$1" 10
}

# The controller configuration's reliability decides the taps' (a reliable reader does not
# match a best-effort writer).
reliability=$(sed -n 's/^reliability *= *"\([a-z_]*\)".*/\1/p' "$config" | head -n 1)
reliability=${reliability:-reliable}

counters() {  # LABEL: the link's counters now, one line per side
  local side
  for side in board ground; do
    echo "$1 $side $(nb_counters "$side")" >>"$dir/counters"
  done
}

# ---- lockstep runs (round trips) -------------------------------------------------------------
# lockstep_run NAME PROFILE STEPS_S: acs_task --lockstep in board, acs_sim dds-lockstep in
# ground (loopback: both in board on its 127.0.0.1); outputs in DIR/NAME.
lockstep_run() {
  local name=$1 prof=$2 dur=$3 tside=board sside=ground rc_sim rc_task
  [ "$prof" = loopback ] && sside=board
  mkdir -p "$dir/$name"
  start task_$name "$tside" "$prof" "$dir/$name/task.log" "$task_exe" --config "$config" --domain "$domain" --lockstep
  start sim_$name "$sside" "$prof" "$dir/$name/sim.log" "$sim_exe" --scenario "$scenario" \
    --controller dds-lockstep --domain "$domain" --duration "$dur" --out "$dir/$name/out" --no-plots --quiet
  finish sim_$name 240; rc_sim=$RC
  stop task_$name; rc_task=$RC
  echo "$name sim_exit $rc_sim task_exit $rc_task" >>"$dir/exits"
}

run_rtt() {
  # The same lockstep run three times in a row: over the namespace's loopback (the
  # loopback XML, as sim/loopback.sh), over the veth with the unicast and with the multicast
  # board XML. 3001 round trips each.
  counters before
  lockstep_run loopback loopback 300
  lockstep_run veth_unicast unicast 300
  lockstep_run veth_multicast multicast 300
  counters after
}

run_lockstep_loss() {
  # Reference over the clean veth, then the same with loss_pct % loss in both directions:
  # reliability must deliver every sample and every torque, so the telemetry is the same.
  counters before
  lockstep_run clean unicast 100
  counters clean_done
  nb_loss board "$loss_pct"
  nb_loss ground "$loss_pct"
  event loss_on
  lockstep_run lossy unicast 100
  event loss_off
  counters after
  nb_clear board
  nb_clear ground
}

run_netem() {
  if ! nb_netem_probe; then
    echo "skipped: this kernel has no netem qdisc (CONFIG_NET_SCH_NETEM): $NB_NETEM_MESSAGE"
    note "netem: $NB_NETEM_MESSAGE"
    result skipped "no netem in this kernel: $NB_NETEM_MESSAGE"
    exit 77
  fi
  # 10 ms ± 2 ms each way: the lockstep round trip p50 must be about 20 ms; reliability and
  # the telemetry unchanged (compared with a run over the clean veth).
  counters before
  lockstep_run clean unicast 20
  nb_exec board tc qdisc add dev "$NB_IF_BOARD" root netem delay 10ms 2ms
  nb_exec ground tc qdisc add dev "$NB_IF_GROUND" root netem delay 10ms 2ms
  event delay_on
  lockstep_run delayed unicast 20
  event delay_off
  counters after
}

# ---- realtime runs with a fault --------------------------------------------------------------
fault_on() {
  case "$fault" in
    loss) nb_loss "$fault_side" "$loss_pct" ;;
    partition)
      if [ "$fault_side" = both ]; then nb_block board && nb_block ground; else nb_block "$fault_side"; fi ;;
    rate) nb_rate "$fault_side" "$rate" 1600 100ms ;;
    ifrestart) nb_link "$fault_side" down ;;
  esac
}
fault_off() {
  case "$fault" in
    loss|partition) nb_clear board; nb_clear ground ;;
    rate) nb_unrate "$fault_side" ;;
    ifrestart) nb_link "$fault_side" up ;;
  esac
}

run_realtime() {
  # The machine's own stalls (outside the namespaces), to tell them from the link's effects.
  "$python" "$here/stall_monitor.py" "$dir/stalls" &
  pids[stallmon]=$!
  start btap board "$profile" "$dir/btap.log" "$tap_exe" --domain "$domain" --reliability "$reliability" \
    --torques "$dir/btap_torques.csv" --health "$dir/btap_health.csv" --max-s 600
  start gtap ground "$profile" "$dir/gtap.log" "$tap_exe" --domain "$domain" --reliability "$reliability" \
    --torques "$dir/gtap_torques.csv" --health "$dir/gtap_health.csv" --max-s 600 --ready-file "$dir/ready"
  event task_start
  start task board "$profile" "$dir/task.log" "$task_exe" --config "$config" --domain "$domain"
  start sim ground "$profile" "$dir/sim.log" "$sim_exe" --scenario "$scenario" --controller dds-realtime \
    --domain "$domain" --duration "$duration" --out "$dir/out" --no-plots --quiet
  # The simulator sends its first sample once the task reports its reader matched; the ground
  # tap subscribes to torques at the same moment (net_tap.cpp) and marks it.
  local waited=0
  while [ ! -e "$dir/ready" ]; do
    if [ "$waited" -ge 300 ] || ! kill -0 "${pids[sim]}" 2>/dev/null; then
      echo "FAILED: the simulator did not start against the task within 30 s (sim.log, task.log)" >&2
      break
    fi
    pause 0.1
    waited=$((waited + 1))
  done
  event run_start
  counters start
  local i
  case "$fault" in
    loss)
      pause "$fault_at"; counters fault_begin; fault_on; event fault_on ;;
    burst)
      pause "$fault_at"; counters fault_begin
      for i in 1 2 3 4 5 6 7 8; do
        nb_block board; nb_block ground; event fault_on
        pause "$fault_s"
        nb_clear board; nb_clear ground; event fault_off
        pause 1.6
      done
      counters fault_end ;;
    partition|ifrestart)
      pause "$fault_at"; counters fault_begin
      event fault_begin; fault_on; event fault_on
      pause "$fault_s"
      event fault_end_begin; fault_off; event fault_off
      counters fault_end ;;
    rate)
      # The board's egress in steady state before the limit, to report what the link needed.
      pause 2; counters baseline_begin; event baseline_begin
      pause 3; counters baseline_end; event baseline_end
      fault_on; event fault_on
      pause "$fault_s"
      echo "tbf_dropped $(nb_tbf_dropped "$fault_side")" >>"$dir/counters"
      nb_exec "$fault_side" tc -s qdisc show dev "$(nb_if "$fault_side")" >>"$dir/notes"
      fault_off; event fault_off
      counters fault_end ;;
  esac
  local rc_sim rc_task rc_b rc_g
  finish sim $((duration + 90)); rc_sim=$RC
  event sim_end
  stop task; rc_task=$RC   # before its sample timeout: a link loss at the end is no fault's
  event task_end
  if [ "$fault" = loss ]; then  # (its last torque crossed the lossy link)
    counters fault_end; fault_off; event fault_off
  fi
  pause 1.5               # the taps take the task's last torque and health
  stop btap; rc_b=$RC
  stop gtap; rc_g=$RC
  stop stallmon
  counters end
  echo "sim_exit $rc_sim task_exit $rc_task btap_exit $rc_b gtap_exit $rc_g" >>"$dir/exits"
}

# ---- one attempt: a fresh bed, the run, the bed removed, the check ---------------------------
# check.py exits 3 when checks failed while the machine itself stalled (stall_monitor.py) long
# enough to explain them: the run is no evidence either way, and the case runs once more (the
# first attempt is kept in DIR/CASE.attempt1 and named in the result).
attempt() {
  local n=$1
  mkdir -p "$dir"
  id=$(printf 'n%xx%04x%x' $$ $((RANDOM)) "$n")   # nb_sweep_orphans reads the pid back
  tag="acs-net-$case_name-$(id -u)-$$-$(od -An -N6 -tx1 /dev/urandom | tr -d ' \n')"
  if ! nb_up "$id" >"$dir/netbed.log" 2>&1; then
    cat "$dir/netbed.log" >&2
    echo "FAILED: could not build the test bed (netbed.log)" >&2
    result failed "test bed not built"
    return 1
  fi
  note "namespaces $NB_BOARD $NB_GROUND, veth $NB_IF_BOARD <-> $NB_IF_GROUND, domain $domain, tag $tag, profile $profile, attempt $n"
  # Example 1 pointed at the configuration (acs_task and acs_sim load the same file).
  scenario=$dir/scenario.toml
  sed "s|^controller_config = .*|controller_config = \"$config\"|" "$root/config/scenarios/example1.toml" >"$scenario"
  local t_case=$EPOCHREALTIME wall
  local what=$kind
  [ "$fault" != none ] && what="$kind, fault $fault"
  echo "case $case_name: $what ($profile profile, domain $domain) -> $dir (attempt $n)"
  case "$kind" in
    rtt) run_rtt ;;
    lockstep_loss) run_lockstep_loss ;;
    netem) run_netem ;;
    realtime) run_realtime ;;
  esac
  wall=$(awk -v a="$t_case" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }')
  # The bed goes before the check: nothing of the case outlives it, whatever the verdict.
  cleanup
  if ip netns list 2>/dev/null | grep -q -- "$id"; then
    echo "FAILED: namespaces of $id still exist" >&2
    result failed "namespaces left behind"
    return 1
  fi
  "$python" "$here/check.py" --case "$case_name" --kind "$kind" --dir "$dir" --config "$config" \
    --fault "$fault" --fault-side "$fault_side" --loss-pct "$loss_pct" --fault-s "$fault_s" \
    --duration "$duration" --wall-s "$wall" --attempt "$n" ${rate:+--rate "$rate"}
}

attempt 1
rc=$?
if [ "$rc" -eq 3 ]; then
  rm -rf "$dir.attempt1"
  mv "$dir" "$dir.attempt1"
  echo "case $case_name: attempt 1 inconclusive (the machine stalled; $dir.attempt1), running again"
  attempt 2
  rc=$?
fi
trap - EXIT
cleanup
[ "$rc" -eq 3 ] && rc=1   # twice stalled: a failure (the table says why)
exit "$rc"
