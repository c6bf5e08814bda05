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
