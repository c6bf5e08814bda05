# SPDX-License-Identifier: Apache-2.0
# libFuzzer harnesses (ACS_BUILD_FUZZ=ON, clang; see tests/fuzz/run.sh and docs/robustness.md, "Fuzzing").
# Each harness links libFuzzer's main; the libraries it drives are compiled with
# -fsanitize=fuzzer-no-link,address,undefined by the top-level CMakeLists.
set(ACS_FUZZ_CORPUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

add_custom_target(fuzz_all)

# The core's link-time optimization is thin LTO under clang, which GNU ld cannot link: the
# fuzz build compiles it without (coverage and sanitizers are what matter here).
set_target_properties(acs_core PROPERTIES INTERPROCEDURAL_OPTIMIZATION_RELEASE OFF
                      INTERPROCEDURAL_OPTIMIZATION_RELWITHDEBINFO OFF)

# acs_add_fuzzer(<name> SOURCES ... LIBS ...): the harness, and a ctest "fuzz_<name>_corpus"
# (label fuzz) that runs it once over every file of its committed seed corpus.
function(acs_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror -ffp-contract=off)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE
    ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(fuzz_all ${name})
  file(GLOB _seeds CONFIGURE_DEPENDS ${ACS_FUZZ_CORPUS_DIR}/${name}/*)
  if(NOT _seeds)
    message(FATAL_ERROR "tests/fuzz/corpus/${name}/ has no seeds")
  endif()
  add_test(NAME ${name}_corpus COMMAND ${name} -runs=0 ${_seeds})
  set_tests_properties(${name}_corpus PROPERTIES LABELS fuzz TIMEOUT 300
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endfunction()

acs_add_fuzzer(fuzz_controller_step SOURCES fuzz_controller_step.cpp
  LIBS acs::core acs::task_config)
acs_add_fuzzer(fuzz_planner SOURCES fuzz_planner.cpp
  LIBS acs::core acs::task_config)
acs_add_fuzzer(fuzz_executive SOURCES fuzz_executive.cpp
  LIBS acs::task_exec acs::task_config)
acs_add_fuzzer(fuzz_task_config SOURCES fuzz_task_config.cpp
  LIBS acs::task_config)
acs_add_fuzzer(fuzz_scenario_loader SOURCES fuzz_scenario_loader.cpp
  LIBS acs::sim_scenario)
