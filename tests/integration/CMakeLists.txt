# SPDX-License-Identifier: Apache-2.0
# Integration tests: real processes over Cyclone DDS on loopback (config/cyclonedds-loopback.xml).
# The task built with the allocation probe (counts heap use on the control thread).
if(NOT ACS_SANITIZE)
add_executable(acs_task_probe ${PROJECT_SOURCE_DIR}/src/task/main.cpp alloc_probe.cpp
  ../support/malloc_interposer.cpp)
target_link_libraries(acs_task_probe PRIVATE acs::task_dds acs::version ${CMAKE_DL_LIBS})
# The probe names the calling code in its report: export the executable's symbols.
set_target_properties(acs_task_probe PROPERTIES ENABLE_EXPORTS ON)

# The probe over the paths LoopbackHeap.NoAllocationOnTheControlThreadAfterWarmup
# (test_loopback.cpp: Example 1 in lockstep) does not take: operator commands after the
# warm-up (lockstep, Example 2 with mode commands from t = 100 s on), and realtime at 50 Hz with
# a sample every tick, then the link lost with the simulator still on the bus (a SAFE zero
# torque every tick). Each run is acs_task_probe against acs_sim on a domain of its own
# (60, 61) with a discovery tag of its own (random per run, as sim/loopback.sh); it passes when
# both exit 0 and the probe printed PASS (0 allocations on the control thread after the
# warm-up; docs/allocations.md). The probe exits 3 otherwise.
set(_acs_probe_dir ${CMAKE_CURRENT_BINARY_DIR}/alloc_probe)
file(MAKE_DIRECTORY ${_acs_probe_dir})
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/config/scenarios/example1.toml
  ${PROJECT_SOURCE_DIR}/config/scenarios/example2.toml ${PROJECT_SOURCE_DIR}/config/acs.toml)
file(READ ${PROJECT_SOURCE_DIR}/config/scenarios/example2.toml _acs_s)
string(REPLACE "name = \"example2\"" "name = \"alloc_probe_commands\"" _acs_s "${_acs_s}")
string(REPLACE "\"../acs-example2.toml\"" "\"${PROJECT_SOURCE_DIR}/config/acs-example2.toml\""
  _acs_s "${_acs_s}")
file(WRITE ${_acs_probe_dir}/commands.toml "${_acs_s}
# alloc-probe rows (tests/integration/CMakeLists.txt): commands after the warm-up (300 cycles)
[[command]]
t_s = 100.0
mode = \"STANDBY\"
[[command]]
t_s = 200.0
mode = \"STABILIZE\"
[[command]]
t_s = 300.0
mode = \"SAFE\"
[[command]]
t_s = 400.0
mode = \"STABILIZE\"
[[command]]
t_s = 500.0
mode = \"REORIENT\"
t1_s = 1200.0
q_B_t1 = [0.25, 0.433012701892219, -0.866025403784439]
")
file(READ ${PROJECT_SOURCE_DIR}/config/acs.toml _acs_c)
string(REPLACE "rate_hz = 10.0" "rate_hz = 50.0" _acs_c "${_acs_c}")
file(WRITE ${_acs_probe_dir}/acs-50hz.toml "${_acs_c}")
file(READ ${PROJECT_SOURCE_DIR}/config/scenarios/example1.toml _acs_s)
string(REPLACE "name = \"example1\"" "name = \"alloc_probe_realtime\"" _acs_s "${_acs_s}")
string(REPLACE "\"../acs.toml\"" "\"${_acs_probe_dir}/acs-50hz.toml\"" _acs_s "${_acs_s}")
file(WRITE ${_acs_probe_dir}/realtime.toml "${_acs_s}")
# run.sh TASK SIM SOURCE OUT DOMAIN lockstep|realtime SCENARIO TASK_CONFIG WARMUP LINGER_S [SIM_ARGS...]
file(WRITE ${_acs_probe_dir}/run.sh [=[#!/bin/sh
task=$1 sim=$2 src=$3 out=$4 dom=$5 mode=$6 scen=$7 cfg=$8 warm=$9
shift 9
linger=$1
shift
mkdir -p "$out" || exit 1
tag="acs-allocprobe-$(id -u)-$$-$(od -An -N8 -tx1 /dev/urandom | tr -d ' \n')"
export CYCLONEDDS_URI="file://$src/config/cyclonedds-loopback.xml,<Discovery><Tag>$tag</Tag></Discovery>"
lock=""
[ "$mode" = lockstep ] && lock=--lockstep
"$task" --config "$cfg" --domain "$dom" $lock --alloc-probe-warmup "$warm" >"$out/task.log" 2>&1 &
pid=$!
trap 'kill -KILL $pid 2>/dev/null' EXIT
"$sim" --scenario "$scen" --controller "dds-$mode" --domain "$dom" --out "$out" --no-plots \
  --quiet "$@" >"$out/sim.log" 2>&1
simrc=$?
sleep "$linger"
kill -TERM $pid
wait $pid
taskrc=$?
trap - EXIT
echo "domain $dom, tag $tag, sim exit $simrc, task exit $taskrc"
grep -E "^alloc_probe:|acs_task: stopped" "$out/task.log"
[ $simrc -eq 0 ] || { echo "acs_sim failed:"; tail -n 20 "$out/sim.log"; exit 1; }
[ $taskrc -eq 0 ] || exit 1
grep -q "^alloc_probe: counting on the control thread" "$out/task.log" || exit 1
grep -q "^alloc_probe: PASS: 0 allocation" "$out/task.log"
]=])
add_test(NAME AllocProbe.LockstepCommandsAfterWarmup
  COMMAND sh ${_acs_probe_dir}/run.sh $<TARGET_FILE:acs_task_probe> $<TARGET_FILE:acs_sim>
          ${PROJECT_SOURCE_DIR} ${_acs_probe_dir}/commands 60 lockstep ${_acs_probe_dir}/commands.toml
          ${PROJECT_SOURCE_DIR}/config/acs-example2.toml 300 0)
add_test(NAME AllocProbe.RealtimeFiftyHertzThenLinkLoss
  COMMAND sh ${_acs_probe_dir}/run.sh $<TARGET_FILE:acs_task_probe> $<TARGET_FILE:acs_sim>
          ${PROJECT_SOURCE_DIR} ${_acs_probe_dir}/realtime 61 realtime ${_acs_probe_dir}/realtime.toml
          ${_acs_probe_dir}/acs-50hz.toml 250 3 --duration 20 --time-scale 1)
set_tests_properties(AllocProbe.LockstepCommandsAfterWarmup AllocProbe.RealtimeFiftyHertzThenLinkLoss
  PROPERTIES LABELS integration TIMEOUT 300)
endif()

acs_add_gtest(test_loopback
  SOURCES test_loopback.cpp ../support/process.cpp
  LIBS acs_test_examples acs::sim_bridge LABELS integration)
target_compile_definitions(test_loopback PRIVATE
  ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ACS_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  ACS_TASK_EXE="$<TARGET_FILE:acs_task>")
if(ACS_SANITIZE)
  target_compile_definitions(test_loopback PRIVATE ACS_NO_ALLOC_COUNT=1)
  add_dependencies(test_loopback acs_task)
else()
  target_compile_definitions(test_loopback PRIVATE ACS_TASK_PROBE_EXE="$<TARGET_FILE:acs_task_probe>")
  add_dependencies(test_loopback acs_task acs_task_probe)
endif()

find_package(nlohmann_json 3.2 REQUIRED)
acs_add_gtest(test_cli_loopback
  SOURCES test_cli_loopback.cpp ../support/process.cpp
  LIBS acs::task_dds nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(test_cli_loopback PRIVATE
  ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ACS_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  ACS_TASK_EXE="$<TARGET_FILE:acs_task>" ACS_SIM_EXE="$<TARGET_FILE:acs_sim>")
add_dependencies(test_cli_loopback acs_task acs_sim)

# Fault injection across the loopback (acs_sim --fault-* against acs_task).
acs_add_gtest(test_fault_injection
  SOURCES test_fault_injection.cpp ../support/process.cpp
  LIBS nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(test_fault_injection PRIVATE
  ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ACS_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  ACS_TASK_EXE="$<TARGET_FILE:acs_task>" ACS_SIM_EXE="$<TARGET_FILE:acs_sim>")
add_dependencies(test_fault_injection acs_task acs_sim)

# The simulator's guards (issue 12: defects 6, 7, 9, 12): engine bounds, the command line,
# one controller, no answer, acknowledgement by counter, and two loopback runs on one domain
# kept apart by their discovery tags (runs sim/loopback.sh without building). Domains 50..54.
acs_add_gtest(test_sim_guards
  SOURCES test_sim_guards.cpp ../support/process.cpp
  LIBS acs::sim_engine nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(test_sim_guards PRIVATE
  ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ACS_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  ACS_TASK_EXE="$<TARGET_FILE:acs_task>" ACS_SIM_EXE="$<TARGET_FILE:acs_sim>")
add_dependencies(test_sim_guards acs_task acs_sim)

# Issue 12 defects 1, 2, 5 and 10 end to end: acs_task ($ACS_TASK_EXE, else this build's),
# the simulator side (DdsPort) and a hostile second participant (hostile_writer) on domains
# 190..195.
add_executable(hostile_writer hostile_writer.cpp)
target_link_libraries(hostile_writer PRIVATE acs::idl CycloneDDS::ddsc)
acs_add_gtest(test_hostile_bus
  SOURCES test_hostile_bus.cpp ../support/process.cpp
  LIBS acs_test_examples acs::sim_bridge LABELS integration)
target_compile_definitions(test_hostile_bus PRIVATE
  ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ACS_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  ACS_TASK_EXE_DEFAULT="$<TARGET_FILE:acs_task>" HOSTILE_WRITER_EXE="$<TARGET_FILE:hostile_writer>")
add_dependencies(test_hostile_bus acs_task hostile_writer)

# acs_task's command line (issue 12 defect 13): --domain takes decimal digits only, within
# 0..230 (the domains the security permissions grant); anything else is exit 2 with the
# reason. --check-config: no DDS entity is created.
set(_acs_bad_domains " 5" "+5" "231" "0x5" "-1" "5 " "")
list(LENGTH _acs_bad_domains _n)
math(EXPR _last "${_n} - 1")
foreach(i RANGE ${_last})
  list(GET _acs_bad_domains ${i} _d)
  add_test(NAME AcsTaskCli.DomainRefused_${i}
    COMMAND sh -c "out=$(\"$0\" --config \"$1\" --domain \"$2\" --check-config 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 2 ] && echo \"$out\" | grep -q \"expected an integer 0..230, got '$2'\""
            $<TARGET_FILE:acs_task> ${PROJECT_SOURCE_DIR}/config/acs.toml "${_d}")
  set_tests_properties(AcsTaskCli.DomainRefused_${i} PROPERTIES LABELS unit)
endforeach()
add_test(NAME AcsTaskCli.DomainAccepted
  COMMAND $<TARGET_FILE:acs_task> --config ${PROJECT_SOURCE_DIR}/config/acs.toml --domain 230 --check-config)
set_tests_properties(AcsTaskCli.DomainAccepted PROPERTIES LABELS unit)

# acs_ctl against a running acs_task (issue 14 items 5 and 6): commands and their
# acknowledgements, health and events for a late console, bad input, no task. Domains 70..73 and 77.
acs_add_gtest(test_ctl
  SOURCES test_ctl.cpp ../support/process.cpp
  LIBS nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(test_ctl PRIVATE
  ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ACS_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  ACS_TASK_EXE="$<TARGET_FILE:acs_task>" ACS_CTL_EXE="$<TARGET_FILE:acs_ctl>")
add_dependencies(test_ctl acs_task acs_ctl)

# acs_task as a systemd Type=notify service (issue 14 item 3), under a fake service manager:
# READY, watchdog pings while the loop advances, none while its thread is stopped (ptrace),
# STOPPING; a watchdog too short for the rate and a malformed NOTIFY_SOCKET stop start-up.
acs_add_gtest(test_service
  SOURCES test_service.cpp ../support/process.cpp LABELS integration)
target_compile_definitions(test_service PRIVATE
  ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ACS_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  ACS_TASK_EXE="$<TARGET_FILE:acs_task>")
add_dependencies(test_service acs_task)

# --version on every program: "<name> <project version>[ (git ...)]", exit 0.
foreach(_prog IN ITEMS acs_task acs_ctl acs_sim)
  if(TARGET ${_prog})
    add_test(NAME Version.${_prog} COMMAND $<TARGET_FILE:${_prog}> --version)
    set_tests_properties(Version.${_prog} PROPERTIES LABELS unit
      PASS_REGULAR_EXPRESSION "^${_prog} ${PROJECT_VERSION}( \\(git [^)]+\\))?\n$")
  endif()
endforeach()

# sim/loopback.sh --shm (issue 16 item 3): Example 1 over Cyclone's shared-memory transport
# with a private iox-roudi in namespaces of its own (sim/with-roudi.sh; root or user
# namespaces) is the UDP flight byte for byte, and iceoryx carried the samples and torques.
# Domains 78 and 79 (and a random discovery tag each).
add_test(NAME LoopbackShm.Example1OverSharedMemoryIsTheUdpFlight
  COMMAND ${PROJECT_SOURCE_DIR}/tests/integration/shm_loopback.sh ${PROJECT_BINARY_DIR} 78)
set_tests_properties(LoopbackShm.Example1OverSharedMemoryIsTheUdpFlight PROPERTIES
  LABELS integration TIMEOUT 300)
