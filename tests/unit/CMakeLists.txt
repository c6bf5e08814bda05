# SPDX-License-Identifier: Apache-2.0
# --- core ---
if(ACS_SANITIZE)
  # ASan owns malloc: the counting interposer cannot sit beside it, so the heap tests are
  # skipped (they run in every ordinary build).
  acs_add_gtest(test_controller SOURCES test_controller.cpp LIBS acs::core)
  target_compile_definitions(test_controller PRIVATE ACS_NO_ALLOC_COUNT=1)
else()
  acs_add_gtest(test_controller
    SOURCES test_controller.cpp ../support/alloc_counter.cpp ../support/malloc_interposer.cpp
    LIBS acs::core)
endif()

# --- core math (formulas vs independent computations) ---
acs_add_gtest(test_core_math
  SOURCES test_core_quaternion.cpp test_core_vector_model.cpp test_core_guidance.cpp
          test_core_reorientation.cpp test_core_limits.cpp
  LIBS acs::core)
# odeint's Fehlberg 7(8) stepper trips a false -Wuninitialized in g++ 12 (its internal arrays
# are copied before first use); the test uses it as an independent integrator.
target_compile_options(test_core_math PRIVATE -Wno-uninitialized -Wno-maybe-uninitialized)

# --- the control laws as flown (Controller::step) against the test's own rigid-body truth:
# Theorem 1 (34) and 2 (83) by finite differences, the t1 boundary, the spin damping ---
acs_add_gtest(test_core_laws SOURCES test_core_laws.cpp LIBS acs::core)
acs_add_gtest(test_core_passes SOURCES test_core_passes.cpp LIBS acs::core)

# The simulator's tests need the simulator (ACS_BUILD_SIM=OFF, e.g. a cross build without its
# arm64 dependencies, leaves them out).
if(ACS_BUILD_SIM)
  # --- plant (sim) ---
  acs_add_gtest(test_plant SOURCES test_plant.cpp LIBS acs::plant)

  # --- simulator sensor and actuator models ---
  acs_add_gtest(test_sim_models SOURCES test_sensors.cpp test_actuator.cpp LIBS acs::sim_engine)
endif()

# --- task: the executive, its gates and the in-memory bus (no DDS) ---
if(ACS_SANITIZE)
  acs_add_gtest(test_executive SOURCES test_executive.cpp LIBS acs::task_exec)
  target_compile_definitions(test_executive PRIVATE ACS_NO_ALLOC_COUNT=1)
else()
  acs_add_gtest(test_executive
    SOURCES test_executive.cpp ../support/alloc_counter.cpp ../support/malloc_interposer.cpp
    LIBS acs::task_exec)
endif()

# --- task: configuration ---
acs_add_gtest(test_task SOURCES test_task.cpp LIBS acs::task_config)
target_compile_definitions(test_task PRIVATE ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# --- the traditional peer of Theorem 1 (issue 6): the Lyapunov pointing law ---
if(ACS_SANITIZE)
  acs_add_gtest(test_core_lyapunov SOURCES test_core_lyapunov.cpp LIBS acs::core)
  target_compile_definitions(test_core_lyapunov PRIVATE ACS_NO_ALLOC_COUNT=1)
else()
  acs_add_gtest(test_core_lyapunov
    SOURCES test_core_lyapunov.cpp ../support/alloc_counter.cpp ../support/malloc_interposer.cpp
    LIBS acs::core)
endif()
if(ACS_BUILD_SIM)
  # Its configuration key and Example 1 / realistic in-process (acs_test_examples is defined
  # in tests/scenario).
  acs_add_gtest(test_lyapunov_peer SOURCES test_lyapunov_peer.cpp
    LIBS acs_test_examples acs::sim_scenario acs::task_config LABELS scenario)
  target_compile_definitions(test_lyapunov_peer PRIVATE ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# --- task: the wake-up lateness histogram (header only) ---
acs_add_gtest(test_lateness_histogram SOURCES test_lateness_histogram.cpp)
target_include_directories(test_lateness_histogram PRIVATE ${PROJECT_SOURCE_DIR}/include)

# --- regressions for what the fuzzers found (tests/fuzz) ---
if(ACS_BUILD_SIM)
  acs_add_gtest(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp
    LIBS acs::core acs::task_config acs::sim_scenario)
  target_compile_definitions(test_fuzz_regressions PRIVATE ACS_FUZZ_REGRESSION_SCENARIO=1)
else()
  acs_add_gtest(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp
    LIBS acs::core acs::task_config)
endif()
target_compile_definitions(test_fuzz_regressions PRIVATE ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# --- configuration tables (issue 12 items 6, 7, 11, 13): schema, bounds, non-regular files, and
# the generated references in docs/ kept in sync with the loaders' tables ---
acs_add_gtest(test_config_schema SOURCES test_config_schema.cpp LIBS acs::task_config)
target_compile_definitions(test_config_schema PRIVATE ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(acs_print_reference print_reference.cpp)
target_link_libraries(acs_print_reference PRIVATE acs::task_config acs::task_exec)
if(ACS_BUILD_SIM)
  target_link_libraries(acs_print_reference PRIVATE acs::sim_scenario)
  target_compile_definitions(acs_print_reference PRIVATE ACS_PRINT_SCENARIO=1)
endif()
foreach(_ref IN ITEMS "config;task" "scenario;scenario" "events;events")
  list(GET _ref 0 _doc)
  list(GET _ref 1 _which)
  if(_which STREQUAL "scenario" AND NOT ACS_BUILD_SIM)
    continue()
  endif()
  add_test(NAME ${_doc}_reference_in_sync COMMAND ${CMAKE_COMMAND}
    "-DCOMMAND=${CMAKE_CROSSCOMPILING_EMULATOR};$<TARGET_FILE:acs_print_reference>;${_which}"
    -DDOC=${PROJECT_SOURCE_DIR}/docs/${_doc}-reference.md
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${_doc}-reference.md
    "-DREGEN=$<TARGET_FILE:acs_print_reference> ${_which} > docs/${_doc}-reference.md"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_reference.cmake)
  set_tests_properties(${_doc}_reference_in_sync PROPERTIES LABELS unit)
endforeach()
if(TARGET acs_task)
  add_test(NAME acs_task_print_config_reference COMMAND ${CMAKE_COMMAND}
    "-DCOMMAND=${CMAKE_CROSSCOMPILING_EMULATOR};$<TARGET_FILE:acs_task>;--print-config-reference"
    -DDOC=${PROJECT_SOURCE_DIR}/docs/config-reference.md
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/config-reference-acs_task.md
    "-DREGEN=$<TARGET_FILE:acs_task> --print-config-reference > docs/config-reference.md"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_reference.cmake)
  set_tests_properties(acs_task_print_config_reference PROPERTIES LABELS unit)
endif()
