# SPDX-License-Identifier: Apache-2.0
# ctest downstream_package (labels "package" and "long": about 75 s at -j1, so outside
# tests/run.sh's default set; CI runs it with ctest -L package): tests/downstream/run.sh on
# this build tree —
# installs it into <build>/downstream/prefix, builds the downstream project against it with
# g++ and clang++ and runs it, then the add_subdirectory consumer. Needs the whole build
# (it installs acs_task and acs_sim too), so it runs after `cmake --build`, as ctest does.
# Registered for native GCC builds with the install rules, not under the sanitizers or the
# fuzzers (their instrumented core needs their runtimes to link) nor when cross-compiling.
if(ACS_INSTALL AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT CMAKE_CROSSCOMPILING
   AND NOT ACS_SANITIZE AND NOT ACS_BUILD_FUZZ)
  add_test(NAME downstream_package
           COMMAND ${PROJECT_SOURCE_DIR}/tests/downstream/run.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(downstream_package PROPERTIES
    LABELS "package;long"
    TIMEOUT 900
    ENVIRONMENT "ACS_DOWNSTREAM_WORK=${PROJECT_BINARY_DIR}/downstream")
endif()
