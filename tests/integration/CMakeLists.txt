# Integration tests: real processes over Cyclone DDS on loopback (config/cyclonedds-loopback.xml).
# The task built with the allocation probe (counts heap use on the control thread).
add_executable(acs_task_probe ${PROJECT_SOURCE_DIR}/src/task/main.cpp alloc_probe.cpp)
target_link_libraries(acs_task_probe PRIVATE acs::task_dds)

acs_add_gtest(test_loopback
  SOURCES test_loopback.cpp ../support/process.cpp
  LIBS acs_test_examples acs::sim_bridge LABELS integration)
target_compile_definitions(test_loopback PRIVATE
  ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ACS_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  ACS_TASK_EXE="$<TARGET_FILE:acs_task>" ACS_TASK_PROBE_EXE="$<TARGET_FILE:acs_task_probe>")
add_dependencies(test_loopback acs_task acs_task_probe)
