# Integration tests: real processes over Cyclone DDS on loopback (config/cyclonedds-loopback.xml).
# The task built with the allocation probe (counts heap use on the control thread).
if(NOT ACS_SANITIZE)
add_executable(acs_task_probe ${PROJECT_SOURCE_DIR}/src/task/main.cpp alloc_probe.cpp
  ../support/malloc_interposer.cpp)
target_link_libraries(acs_task_probe PRIVATE acs::task_dds ${CMAKE_DL_LIBS})
# The probe names the calling code in its report: export the executable's symbols.
set_target_properties(acs_task_probe PROPERTIES ENABLE_EXPORTS ON)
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

acs_add_gtest(test_cli_loopback
  SOURCES test_cli_loopback.cpp ../support/process.cpp
  LIBS acs::task_dds LABELS integration)
target_compile_definitions(test_cli_loopback PRIVATE
  ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ACS_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  ACS_TASK_EXE="$<TARGET_FILE:acs_task>" ACS_SIM_EXE="$<TARGET_FILE:acs_sim>")
add_dependencies(test_cli_loopback acs_task acs_sim)

# Fault injection across the loopback (acs_sim --fault-* against acs_task).
find_package(nlohmann_json 3.2 REQUIRED)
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
