# SPDX-License-Identifier: Apache-2.0
# A parent project that consumes acs through add_subdirectory (tests/downstream/run.sh):
#   cmake -S tests/downstream/subdir -B B [-DACS_SOURCE_DIR=<acs source tree>]
#   cmake --build B && B/acs_downstream
# It sets no build type and no ACS_* variable, as a parent that knows nothing of acs would.
# Configure-time checks, each fails the configure:
#   - the cache's CMAKE_BUILD_TYPE is the same after add_subdirectory as before (acs picks a
#     default build type only as the top-level project);
#   - acs defines exactly one target, acs_core, and no test (a subproject's defaults are
#     "core only": no tests, simulator, benchmarks, task, DDS or target tests) and leaves
#     ACS_INSTALL off (the parent's install carries nothing of acs).
cmake_minimum_required(VERSION 3.25)
project(acs_downstream_subdir LANGUAGES CXX)

get_filename_component(_acs_default_src "${CMAKE_CURRENT_SOURCE_DIR}/../../.." ABSOLUTE)
set(ACS_SOURCE_DIR "${_acs_default_src}" CACHE PATH "The acs source tree")

# The cache's CMAKE_BUILD_TYPE as a phrase: "cache 'X'" or "no cache entry".
function(build_type_state out)
  if(DEFINED CACHE{CMAKE_BUILD_TYPE})
    get_property(_bt CACHE CMAKE_BUILD_TYPE PROPERTY VALUE)
    set(${out} "cache '${_bt}'" PARENT_SCOPE)
  else()
    set(${out} "no cache entry" PARENT_SCOPE)
  endif()
endfunction()

build_type_state(_bt_before)
add_subdirectory("${ACS_SOURCE_DIR}" acs)
build_type_state(_bt_after)
if(NOT _bt_after STREQUAL _bt_before)
  message(FATAL_ERROR "add_subdirectory(acs) changed CMAKE_BUILD_TYPE: ${_bt_before} before, "
                      "${_bt_after} after")
endif()
message(STATUS "CMAKE_BUILD_TYPE unchanged by acs: ${_bt_after}")

function(_acs_collect dir out_targets out_tests)
  get_property(_t DIRECTORY "${dir}" PROPERTY BUILDSYSTEM_TARGETS)
  get_property(_x DIRECTORY "${dir}" PROPERTY TESTS)
  get_property(_subdirs DIRECTORY "${dir}" PROPERTY SUBDIRECTORIES)
  foreach(_s IN LISTS _subdirs)
    _acs_collect("${_s}" _st _sx)
    list(APPEND _t ${_st})
    list(APPEND _x ${_sx})
  endforeach()
  set(${out_targets} ${_t} PARENT_SCOPE)
  set(${out_tests} ${_x} PARENT_SCOPE)
endfunction()
_acs_collect("${ACS_SOURCE_DIR}" _acs_targets _acs_tests)
if(NOT _acs_targets STREQUAL "acs_core" OR _acs_tests)
  message(FATAL_ERROR "add_subdirectory(acs) should define the core only; it defines the "
                      "targets [${_acs_targets}] and the tests [${_acs_tests}]")
endif()
if(ACS_INSTALL)
  message(FATAL_ERROR "add_subdirectory(acs) turned ACS_INSTALL on")
endif()
message(STATUS "acs as a subproject: targets [${_acs_targets}], no tests, ACS_INSTALL off")

add_executable(acs_downstream ../main.cpp)
target_link_libraries(acs_downstream PRIVATE acs::core)
target_compile_options(acs_downstream PRIVATE -Wall -Wextra)
