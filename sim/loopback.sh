#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The main job: a scenario across two processes over Cyclone DDS on loopback.
#   sim/loopback.sh [SCENARIO] [--realtime] [--secure | --shm] [--time-scale X] [acs_sim options...]
#     SCENARIO   default config/scenarios/example1.toml (the paper's Example 1)
#     --realtime acs_task on its own fixed-rate clock, acs_sim paced by the wall clock
#                (default: lockstep, the simulator owns time)
#     --secure   the DDS Security profile (docs/security.md): the PKI folder
#                ACS_SECURITY_DIR (a team's own), or else a test PKI made once in
#                BUILD_DIR/security by config/security/make-pki.sh;
#                config/security/cyclonedds-secure-loopback.xml; both programs with --security
#     --shm      Cyclone's shared-memory transport (iceoryx) for the samples and torques:
#                config/cyclonedds-shm.xml, both programs with --shared-memory, a private
#                iox-roudi daemon for the run (sim/with-roudi.sh: mount and IPC namespaces,
#                root or user namespaces); discovery and the other topics stay on UDP
# Installs what is missing, builds, starts acs_task with the controller configuration the
# scenario names on a private DDS domain, runs acs_sim against it, prints the summary (Ψ0,
# final Ψ, settle time, peak torque, round trips, sample→torque latency, cycle slips), writes
# telemetry, summary.json and plots to out/<scenario>/ and stops both processes.
# Isolation: every run has a discovery tag of its own (Cyclone DDS <Discovery><Tag>, random,
# added to CYCLONEDDS_URI as an XML fragment): participants with different tags ignore each
# other, so two runs (two users, two test runs) never see each other's traffic, even on the
# same domain.
# Environment: BUILD_DIR (default build), ACS_DOMAIN (default: from the process id, 100..199),
# ACS_DDS_TAG (default: random per run), ACS_LOOPBACK_OUT (default out/<scenario>),
# ACS_LOOPBACK_NO_BUILD=1 (use the programs as built: no install, no build; for tests),
# ACS_TASK_EXE, ACS_SIM_EXE (default: in BUILD_DIR), ACS_CYCLONEDDS_FRAGMENT (Cyclone XML
# appended to CYCLONEDDS_URI, e.g. <Tracing>...</Tracing>).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build}

scenario=config/scenarios/example1.toml
if [ $# -gt 0 ] && [ "${1#-}" = "$1" ]; then
  scenario=$1
  shift
fi
mode=dds-lockstep
task_mode=--lockstep
secure=0
shm=0
sim_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --realtime) mode=dds-realtime; task_mode=""; shift ;;
    --secure) secure=1; shift ;;
    --shm) shm=1; shift ;;
    *) sim_args+=("$1"); shift ;;
  esac
done

if [ "${ACS_LOOPBACK_NO_BUILD:-0}" != 1 ]; then
  "$root/tests/install-deps.sh"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-RelWithDebInfo}" >/dev/null
  cmake --build "$build" -j "$(nproc)" --target acs_task acs_sim >/dev/null
fi

cd "$root"
sim=${ACS_SIM_EXE:-$build/sim/app/acs_sim}
task=${ACS_TASK_EXE:-$build/src/task/acs_task}
config=$("$sim" --scenario "$scenario" --print-controller-config)
name=$(basename "$scenario" .toml)
out=${ACS_LOOPBACK_OUT:-out/$name}
mkdir -p "$out"
domain=${ACS_DOMAIN:-$(( 100 + $$ % 100 ))}
tag=${ACS_DDS_TAG:-acs-loopback-$(id -u)-$$-$(od -An -N8 -tx1 /dev/urandom | tr -d ' \n')}
tag_xml="<Discovery><Tag>$tag</Tag></Discovery>${ACS_CYCLONEDDS_FRAGMENT:+,$ACS_CYCLONEDDS_FRAGMENT}"
export CYCLONEDDS_URI="file://$root/config/cyclonedds-loopback.xml,$tag_xml"
security_args=()
if [ "$secure" -eq 1 ]; then
  if [ -z "${ACS_SECURITY_DIR:-}" ]; then  # a team's own PKI folder, or the test PKI
    ACS_SECURITY_DIR=$build/security
    "$root/config/security/make-pki.sh" "$ACS_SECURITY_DIR"  # once; kept afterwards
  fi
  export ACS_SECURITY_DIR
  export CYCLONEDDS_URI="file://$root/config/security/cyclonedds-secure-loopback.xml,$tag_xml"
  security_args=(--security "$ACS_SECURITY_DIR")
  echo "loopback: DDS Security profile from $ACS_SECURITY_DIR"
fi

shm_args=()
if [ "$shm" -eq 1 ]; then
  if [ "$secure" -eq 1 ]; then
    echo "loopback: --shm and --secure together are not supported (DDS Security does not cover the shared-memory path)" >&2
    exit 2
  fi
  if [ "${ACS_ROUDI_INNER:-}" != 1 ]; then  # once, around the whole run
    exec env ACS_KEEP_PATHS="$build $out ${ACS_KEEP_PATHS:-}" ACS_LOOPBACK_NO_BUILD=1 \
      ACS_DOMAIN="$domain" ACS_DDS_TAG="$tag" ACS_LOOPBACK_OUT="$out" ACS_TASK_EXE="$task" ACS_SIM_EXE="$sim" \
      "$root/sim/with-roudi.sh" "$root/sim/loopback.sh" "$scenario" --shm \
      $([ "$mode" = dds-realtime ] && echo --realtime) "${sim_args[@]}"
  fi
  export CYCLONEDDS_URI="file://$root/config/cyclonedds-shm.xml,$tag_xml"
  shm_args=(--shared-memory)
  echo "loopback: shared-memory transport (iceoryx, private iox-roudi)"
fi

echo "loopback: $scenario ($mode) on DDS domain $domain, discovery tag $tag; controller configuration $config"
"$task" --config "$config" --domain "$domain" $task_mode "${security_args[@]}" "${shm_args[@]}" >"$out/task.log" 2>&1 &
task_pid=$!
cleanup() {
  if kill -0 "$task_pid" 2>/dev/null; then
    kill -TERM "$task_pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$task_pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$task_pid" 2>/dev/null || true
  fi
}
trap cleanup EXIT

set +e
"$sim" --scenario "$scenario" --controller "$mode" --domain "$domain" --out "$out" "${security_args[@]}" "${shm_args[@]}" "${sim_args[@]}"
rc=$?
set -e
kill -TERM "$task_pid"
task_rc=0
wait "$task_pid" || task_rc=$?
trap - EXIT
tail -n 1 "$out/task.log"
if [ "$task_rc" -ne 0 ]; then
  echo "loopback: acs_task exited with $task_rc (log: $out/task.log)" >&2
  [ "$rc" -eq 0 ] && rc=1
fi
exit "$rc"
