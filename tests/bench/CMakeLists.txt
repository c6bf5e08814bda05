# SPDX-License-Identifier: Apache-2.0
find_package(benchmark REQUIRED)

# Google Benchmark: ns/step of Controller::step and of the planner.
add_executable(bench_core bench_core.cpp core_fixtures.cpp)
target_link_libraries(bench_core PRIVATE acs::core benchmark::benchmark)

# Fixed-count driver for callgrind (instructions/step are counted between the toggles).
add_executable(count_core_steps count_core_steps.cpp core_fixtures.cpp)
target_link_libraries(count_core_steps PRIVATE acs::core)

# The executive's own cost per lockstep cycle on the in-memory bus (callgrind, two toggles).
add_executable(count_executive_cycles count_executive_cycles.cpp core_fixtures.cpp)
target_link_libraries(count_executive_cycles PRIVATE acs::task_exec)

if(ACS_WITH_DDS)
  # Raw DDS baseline for the loopback round trip (answers samples without a controller).
  add_executable(dds_echo dds_echo.cpp)
  target_link_libraries(dds_echo PRIVATE acs::task_dds)
endif()

# --- the numerical peer of Theorem 2 (issue 6): Example 2 by direct transcription with IPOPT ---
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)  # coinor-libipopt-dev
add_library(acs_ipopt_peer STATIC ipopt_reorientation.cpp)
target_link_libraries(acs_ipopt_peer PUBLIC acs::core PkgConfig::IPOPT)
target_include_directories(acs_ipopt_peer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(acs_ipopt_peer PRIVATE -Wall -Wextra)

add_executable(ipopt_reorientation ipopt_reorientation_cli.cpp)
target_link_libraries(ipopt_reorientation PRIVATE acs_ipopt_peer acs::task_config)
target_compile_definitions(ipopt_reorientation PRIVATE ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Planner build vs IPOPT solve (Google Benchmark).
add_executable(bench_reorientation bench_reorientation.cpp core_fixtures.cpp)
target_link_libraries(bench_reorientation PRIVATE acs_ipopt_peer benchmark::benchmark)

# Correctness of the peer (in ctest, a few seconds).
acs_add_gtest(test_ipopt_reorientation SOURCES test_ipopt_reorientation.cpp
  LIBS acs_ipopt_peer acs::task_config)
target_compile_definitions(test_ipopt_reorientation PRIVATE ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The FLOP counter (flops.py, callgrind + objdump) against a kernel of known cost.
add_executable(flops_kernel flops_kernel.cpp)
target_compile_options(flops_kernel PRIVATE -O2 -fno-tree-vectorize -ffp-contract=off
  -fno-math-errno)
find_program(ACS_VALGRIND valgrind)
find_package(Python3 COMPONENTS Interpreter)
if(ACS_VALGRIND AND Python3_FOUND)
  add_test(NAME FlopCounter.KnownKernel
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/flops_selftest.py
            $<TARGET_FILE:flops_kernel>)
  set_tests_properties(FlopCounter.KnownKernel PROPERTIES LABELS unit TIMEOUT 120)
endif()
