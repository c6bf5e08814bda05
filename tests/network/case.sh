#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# One case of the network test bed (tests/network/, docs/network.md): acs_task in a namespace
# "board", acs_sim in a namespace "ground", joined by a veth pair (netbed.sh), a fault put on
# the link at set times, then tests/network/check.py asserts the expected behaviour from what
# the two sides and the two taps recorded.
#
#   case.sh CASE --task EXE --sim EXE --tap EXE [--python PY] [--out DIR] [--config FILE]
#           [--loss-pct P] [--fault-s S] [--fault-at S] [--rate RATE]
#           [--task-aarch64 EXE] [--ctl EXE] [--sim-args-second "ARGS"] [--needle TEXT]
#           [--second-plain] [--plain-ctl-security] [--pin-wrong-actuator] [--leak-probe]
#
#   CASE      one of the names in case_setup below (tests/network/CMakeLists.txt lists them)
#   --config  the controller configuration (default config/acs.toml); the scenario is Example 1
#             pointed at it (acs_task and acs_sim load the same file, as sim/loopback.sh does)
#   --out     results go to DIR/CASE (default build/network-cases/CASE): logs, telemetry, summary,
#             the taps' CSV files, the link's counters, events, result.json
#   --loss-pct, --fault-s, --fault-at, --rate  change the case's loss, fault length, fault
#             start (s after the first sample) or tbf rate (what-if
#             runs, e.g. to see a check fail); the checks use the values given
#   --task-aarch64  cross_lockstep_unicast: the aarch64 acs_task, run under qemu-aarch64 in
#             board (default build/aarch64/src/task/acs_task; missing: the case is skipped, 77)
#   --ctl     secure_link: acs_ctl, the operator console (default: next to --task, src/ctl)
#   what-if (to see the checks of the two cases above fail): --sim-args-second adds acs_sim
#             options to the second of the two compared runs (e.g. "--duration 1400");
#             --needle the plaintext sought in the captures (default acs_SensorSample);
#             --second-plain makes secure_link's secure run a plain one; --plain-ctl-security
#             gives the "plain" console --security; --pin-wrong-actuator gives the secure task
#             a PKI folder whose actuator/cert.pem is the operator's; --leak-probe sends one
#             UDP datagram from ground to 198.51.100.7 (outside the bed) during the run
# Exit: 0 passed, 1 failed, 77 skipped (no network namespaces here, or for
# cross_lockstep_unicast no aarch64 acs_task or no qemu-aarch64; ctest SKIP_RETURN_CODE).
# Isolation: the namespaces, the veth and the discovery tag are unique to the run, the DDS
# domain is the case's own; everything is removed on exit, also on failure or SIGINT/SIGTERM.
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
# shellcheck source=netbed.sh
source "$here/netbed.sh"

usage() { sed -n '2,34p' "${BASH_SOURCE[0]}" >&2; exit 2; }
[ $# -ge 1 ] || usage
case_name=$1
shift
task_exe="" sim_exe="" tap_exe="" python=/usr/bin/python3 out_root=$root/build/network-cases
config=$root/config/acs.toml
ov_loss="" ov_fault_s="" ov_fault_at="" ov_rate=""
task_a64=$root/build/aarch64/src/task/acs_task ctl_exe="" sim_args_second="" needle=acs_SensorSample
second_plain=0 plain_ctl_security=0 pin_wrong_actuator=0 leak_probe=0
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
    --task-aarch64) task_a64=$2; shift 2 ;;
    --ctl) ctl_exe=$2; shift 2 ;;
    --sim-args-second) sim_args_second=$2; shift 2 ;;
    --needle) needle=$2; shift 2 ;;
    --second-plain) second_plain=1; shift ;;
    --plain-ctl-security) plain_ctl_security=1; shift ;;
    --pin-wrong-actuator) pin_wrong_actuator=1; shift ;;
    --leak-probe) leak_probe=1; shift ;;
    *) usage ;;
  esac
done
[ -x "$task_exe" ] && [ -x "$sim_exe" ] && [ -x "$tap_exe" ] || {
  echo "case.sh: --task, --sim and --tap must name the built programs" >&2; exit 2; }
[ -x "$python" ] || python=$(command -v python3 || true)

# ---- the cases ---------------------------------------------------------------------------
# kind: realtime | rtt | lockstep_loss | netem | cross | secure.  profile: unicast | multicast
# (board XML).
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
    cross_lockstep_unicast) kind=cross; duration=""; domain=214 ;;
    secure_link) kind=secure; duration=""; domain=215 ;;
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
if [ "$kind" = cross ]; then
  # The aarch64 acs_task (the aarch64 preset) and the emulator: without them the case cannot
  # run here; a skip that says so, never a pass (tests/cross/run.sh runs it after its build).
  why=""
  if [ ! -x "$task_a64" ]; then
    why="no aarch64 acs_task at $task_a64 (cmake --preset aarch64 && cmake --build --preset aarch64, or tests/cross/run.sh)"
  elif ! readelf -h "$task_a64" 2>/dev/null | grep -q 'Machine: *AArch64'; then
    why="$task_a64 is not an aarch64 program"
  elif ! qemu=$(command -v qemu-aarch64); then
    why="qemu-aarch64 not found (toolchains/setup.sh)"
  fi
  if [ -n "$why" ]; then
    echo "skipped: $why"
    result skipped "$why"
    exit 77
  fi
  # The emulator's prefix: the rule of toolchains/aarch64-linux-gnu.cmake and tests/cross/loopback.sh.
  if [ -e /lib/ld-linux-aarch64.so.1 ]; then qemu_prefix=/; else qemu_prefix=/usr/aarch64-linux-gnu; fi
fi
if [ "$kind" = secure ]; then
  [ -n "$ctl_exe" ] || ctl_exe=$(cd "$(dirname "$task_exe")/../ctl" 2>/dev/null && pwd)/acs_ctl
  if [ ! -x "$ctl_exe" ]; then
    echo "FAILED: no acs_ctl (--ctl EXE; built with acs_task, src/ctl)" >&2
    result failed "acs_ctl missing"
    exit 1
  fi
  if ! command -v openssl >/dev/null 2>&1; then
    echo "FAILED: no openssl for the test PKI (config/security/make-pki.sh): apt-get install openssl" >&2
    result failed "openssl missing"
    exit 1
  fi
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
# PROFILE "secure": the unicast board XML plus tests/network/cyclonedds-board-security.xml (the
# plugins; files from ACS_SECURITY_DIR=$pki and ACS_IDENTITY: the side's own identity, or
# $identity when set).
pki="" identity=""
side_env() {  # SIDE PROFILE
  local side=$1 peer
  if [ "$side" = board ]; then peer=$NB_ADDR_GROUND; else peer=$NB_ADDR_BOARD; fi
  if [ "$2" = secure ]; then
    echo "CYCLONEDDS_URI=file://$(xml unicast),file://$here/cyclonedds-board-security.xml,<Discovery><Tag>$tag</Tag></Discovery>"
    echo "ACS_SECURITY_DIR=$pki"
    if [ -n "$identity" ]; then echo "ACS_IDENTITY=$identity"
    elif [ "$side" = board ]; then echo "ACS_IDENTITY=controller"
    else echo "ACS_IDENTITY=actuator"; fi
  else
    echo "CYCLONEDDS_URI=file://$(xml "$2"),<Discovery><Tag>$tag</Tag></Discovery>"
  fi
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
# lockstep_run NAME PROFILE STEPS_S [OPTION...]: acs_task --lockstep in board, acs_sim
# dds-lockstep in ground (loopback: both in board on its 127.0.0.1); outputs in DIR/NAME.
# STEPS_S "": the scenario's own duration. OPTIONs go to both programs (--security DIR).
# Set by the caller (cross, secure; the other cases leave them alone): task_cmd (the task's
# command, default acs_task; e.g. qemu-aarch64 -L / acs_task), task_args (options for the
# task only), sim_args (for acs_sim only), ls_hook (a function run after the simulator ended,
# with the task still running: the consoles).
task_cmd=() task_args=() sim_args=() ls_hook=""
lockstep_run() {
  local name=$1 prof=$2 dur=$3 tside=board sside=ground rc_sim rc_task
  shift 3
  [ "$prof" = loopback ] && sside=board
  mkdir -p "$dir/$name"
  local cmd=("${task_cmd[@]}")
  [ ${#cmd[@]} -gt 0 ] || cmd=("$task_exe")
  start task_$name "$tside" "$prof" "$dir/$name/task.log" "${cmd[@]}" --config "$config" --domain "$domain" \
    --lockstep "${task_args[@]}" "$@"
  [ "$kind" = cross ] || [ "$kind" = secure ] && proc_note task_$name
  start sim_$name "$sside" "$prof" "$dir/$name/sim.log" "$sim_exe" --scenario "$scenario" \
    --controller dds-lockstep --domain "$domain" ${dur:+--duration "$dur"} --out "$dir/$name/out" \
    --no-plots --quiet "${sim_args[@]}" "$@"
  finish sim_$name 240; rc_sim=$RC
  if [ -n "$ls_hook" ]; then "$ls_hook" "$name"; fi
  stop task_$name; rc_task=$RC
  echo "$name sim_exit $rc_sim task_exit $rc_task" >>"$dir/exits"
}
# proc_note NAME: where NAME runs and what it is, from /proc (DIR/procs: name, namespace,
# executable, the ELF machine of the acs_task it runs): the checks see that the aarch64 task
# was qemu-aarch64 in board.
proc_note() {
  local pid=${pids[$1]} exe ns prog="" machine
  pause 0.3
  exe=$(readlink "/proc/$pid/exe" 2>/dev/null || echo gone)
  ns=$(ip netns identify "$pid" 2>/dev/null || echo unknown)
  for a in $(tr '\0' ' ' <"/proc/$pid/cmdline" 2>/dev/null); do
    case "$a" in */acs_task) prog=$a ;; esac
  done
  [ -n "$prog" ] || prog=$exe
  machine=$(readelf -h "$prog" 2>/dev/null | sed -n 's/^ *Machine: *//p' | tr ' ' '_')
  echo "$1 netns ${ns:-unknown} exe $exe program $prog machine ${machine:-unknown}" >>"$dir/procs"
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

# ---- the board build and the secure profile on the link (issue 15 item 5) --------------------
# leak: the what-if of the traffic guard (--leak-probe): a default route in ground and one UDP
# datagram to an address outside the bed; the guard must count it (escaped) and drop it.
leak() {
  [ "$leak_probe" = 1 ] || return 0
  nb_exec ground ip route add default dev "$NB_IF_GROUND" 2>/dev/null || true
  nb_exec ground "$python" -c 'import socket; socket.socket(socket.AF_INET, socket.SOCK_DGRAM).sendto(b"leak", ("198.51.100.7", 9))' \
    2>>"$dir/notes" || true
  note "leak probe: one datagram from ground to 198.51.100.7"
}

run_cross() {
  # Example 1 in lockstep (the scenario's 1500 s, 15 001 round trips) over the veth with the
  # unicast board XML: first the aarch64 acs_task under qemu-aarch64 in board, then the native
  # one, both against the host acs_sim in ground (tests/cross/loopback.sh, on the link).
  note "aarch64 acs_task $task_a64 under $qemu -L $qemu_prefix; native $task_exe"
  counters before
  task_cmd=("$qemu" -L "$qemu_prefix" "$task_a64")
  sim_args=(--reply-timeout 10 --connect-timeout 60)   # the emulated task starts slower
  lockstep_run aarch64 unicast "$duration"
  counters aarch64_done
  task_cmd=()
  read -r -a sim_args <<<"--reply-timeout 10 --connect-timeout 60 $sim_args_second"
  leak
  lockstep_run native unicast "$duration"
  counters after
}

# capture_start NAME / capture_stop NAME: udp_capture.py on the ground's veth (both directions)
# into DIR/NAME.json, from before the programs start until the simulator ended.
capture_start() {
  rm -f "$dir/$1.ready"
  start "$1" ground unicast "$dir/$1.log" "$python" "$here/udp_capture.py" --iface "$NB_IF_GROUND" \
    --out "$dir/$1.json" --needle "$needle" --needle "acs::msg::SensorSample" --pcap "$dir/$1.pcap" \
    --ready-file "$dir/$1.ready" --max-s 300
  local n=0
  while [ ! -e "$dir/$1.ready" ] && [ $n -lt 100 ]; do pause 0.1; n=$((n + 1)); done
}
# console NAME PROFILE [OPTION...]: acs_ctl ... health in ground, its exit code into DIR/exits.
console() {
  local name=$1 prof=$2 rc
  shift 2
  local env_list=()
  mapfile -t env_list < <(side_env ground "$prof")
  timeout -k 5 60 ip netns exec "$NB_GROUND" env "${env_list[@]}" "$ctl_exe" --config "$config" \
    --domain "$domain" "$@" health >"$dir/$name.log" 2>&1
  rc=$?
  echo "$name exit $rc" >>"$dir/exits"
  echo "$name: acs_ctl $* health -> exit $rc" >>"$dir/notes"
}
plain_hook() {  # after the plain run: the capture ends; the plain console on the plain bus (control)
  stop cap_plain
  console ctl_plain_bus unicast --timeout 10
}
secure_hook() {  # after the secure run: the capture ends; the consoles against the secure task
  stop cap_secure
  local plain_opts=(--timeout 5)
  [ "$plain_ctl_security" = 1 ] && plain_opts+=(--security "$pki")
  console ctl_plain unicast "${plain_opts[@]}"                 # must get no answer (3)
  identity=operator
  console ctl_secure secure --timeout 20 --security "$pki"     # the operator identity: 0
  console ctl_secure_xml secure --timeout 20                   # the secure XML alone: 0
  identity=""
}

run_secure() {
  # A fresh test PKI in the case's own directory; Example 1 in lockstep over the veth, plain
  # (unicast board XML) and secure (the same plus cyclonedds-board-security.xml, every program
  # --security), each with a capture on the veth; the consoles after each run.
  pki=$dir/pki
  if ! "$root/config/security/make-pki.sh" "$pki" >"$dir/pki.log" 2>&1; then
    echo "FAILED: make-pki.sh (pki.log)" >&2
    return 1
  fi
  local task_pki=$pki
  if [ "$pin_wrong_actuator" = 1 ]; then
    # what-if: the task pins the operator's certificate as the actuator's
    task_pki=$dir/pki-wrong-pin
    cp -a "$pki" "$task_pki"
    cp "$pki/operator/cert.pem" "$task_pki/actuator/cert.pem"
    note "pin what-if: the task's $task_pki/actuator/cert.pem is the operator's certificate"
  fi
  counters before
  capture_start cap_plain
  ls_hook=plain_hook
  lockstep_run plain unicast "$duration"
  counters plain_done
  capture_start cap_secure
  ls_hook=secure_hook
  read -r -a sim_args <<<"$sim_args_second"
  leak
  if [ "$second_plain" = 1 ]; then
    note "what-if: the secure run without security"
    lockstep_run secure unicast "$duration"
  else
    task_args=(--security "$task_pki")
    sim_args+=(--security "$pki")
    lockstep_run secure secure "$duration"
    task_args=()
  fi
  ls_hook=""
  sim_args=()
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
    cross) run_cross ;;
    secure) run_secure || { cleanup; result failed "test PKI not made"; return 1; } ;;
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
    --duration "${duration:-0}" --wall-s "$wall" --attempt "$n" ${rate:+--rate "$rate"} \
    --needle "$needle" ${pki:+--pki "$pki"}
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
