# SPDX-License-Identifier: Apache-2.0
find_package(GTest REQUIRED)
include(GoogleTest)

# acs_add_gtest(<name> SOURCES ... [LIBS ...] [LABELS ...])
# Test programs are host code: ordinary C++ with exceptions (GoogleTest needs them).
function(acs_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  # Same floating-point contraction rule as the flight code, so that a test's own reference
  # arithmetic rounds the same way on every target (GCC fuses a*b+c on Arm by default).
  target_compile_options(${name} PRIVATE -Wall -Wextra -ffp-contract=off)
  set(_labels unit)
  if(ARG_LABELS)
    set(_labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${_labels}" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(unit)
if(ACS_BUILD_TARGET_TESTS)
  add_subdirectory(target)
endif()
if(ACS_BUILD_SIM)
  add_subdirectory(scenario)
  add_subdirectory(reference)
endif()
if(ACS_BUILD_SIM AND ACS_WITH_DDS)
  add_subdirectory(integration)
  add_subdirectory(security)
endif()
add_subdirectory(network)  # two namespaces over a veth (label network); guards in network/CMakeLists.txt
if(ACS_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Documentation links (tests/docs/check_links.py, Python 3 standard library): every relative
# link in README.md, docs/*.md and sim/scenario/README.md names an existing file, and every
# #anchor into a markdown file one of its headings (GitHub's slugs).
if(EXISTS /usr/bin/python3)
  add_test(NAME docs_links
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py
            --root ${PROJECT_SOURCE_DIR})
else()
  add_test(NAME docs_links
    COMMAND sh -c "echo 'no /usr/bin/python3: run tests/install-deps.sh (python3)' >&2; exit 1")
endif()
set_tests_properties(docs_links PROPERTIES LABELS docs TIMEOUT 60)

# Licence and provenance (issue 14 item 4): every source file carries
# "SPDX-License-Identifier: Apache-2.0" in its first 5 lines and LICENSE is Apache-2.0
# (tests/license/check_spdx.sh, well under a second). A check of the sources: registered in
# native builds only (a cross or sanitizer build has the same sources).
if(NOT CMAKE_CROSSCOMPILING AND NOT ACS_SANITIZE AND NOT ACS_BUILD_FUZZ)
  add_test(NAME license_spdx
           COMMAND ${PROJECT_SOURCE_DIR}/tests/license/check_spdx.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(license_spdx PROPERTIES LABELS "license" TIMEOUT 60)
endif()

# The Debian packages (issue 14 item 2): tests/package/run.sh on this build — cpack -G DEB,
# installs acs-task, acs-sim and libacs-dev with apt-get (root or sudo), flies Example 1
# between the installed programs, verifies the unit, purges. Labels "package-deb" and
# "long": outside tests/run.sh's default set (-LE long) and outside `ctest -L '^package$'`;
# run with ctest -L package-deb (CI runs tests/package/run.sh itself, .ci/run). It changes
# the system's packages: RUN_SERIAL. Native GCC builds with the install rules, the task and
# the simulator.
if(ACS_INSTALL AND NOT CMAKE_CROSSCOMPILING AND NOT ACS_SANITIZE AND NOT ACS_BUILD_FUZZ
   AND TARGET acs_task AND TARGET acs_sim)
  add_test(NAME package_deb COMMAND ${PROJECT_SOURCE_DIR}/tests/package/run.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(package_deb PROPERTIES LABELS "package-deb;long" TIMEOUT 900 RUN_SERIAL TRUE)
endif()

# A campaign on a real single-node Slurm (issue 16 item 6): tests/slurm/run.sh starts its own
# munged, slurmctld and slurmd (temporary directory, own ports, key and socket), submits
# sim/slurm/submit.sh's shard array and dependent merge for 40 pass cases in 4 shards, and
# compares the merged campaign.json and campaign.csv byte for byte with the single-process
# run's (about 15 s). Needs the slurm-wlm and munge packages (tests/install-deps.sh
# slurm-wlm munge): skipped (exit 77, with the reason) without them or where the daemons do
# not start. Labels "slurm" and "long": outside tests/run.sh's default set (-LE long); run
# with ctest -L slurm (CI: .ci/run). RUN_SERIAL: it takes both cores of the node it defines.
if(ACS_BUILD_SIM AND NOT CMAKE_CROSSCOMPILING AND NOT ACS_SANITIZE AND NOT ACS_BUILD_FUZZ
   AND TARGET acs_sim)
  add_test(NAME slurm_campaign
           COMMAND ${PROJECT_SOURCE_DIR}/tests/slurm/run.sh $<TARGET_FILE:acs_sim> 40 4)
  set_tests_properties(slurm_campaign PROPERTIES LABELS "slurm;long" TIMEOUT 600
                       SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()
