# SPDX-License-Identifier: Apache-2.0
# acs_version (acs::version): the project version and the build's description, from one
# place, the top-level project(acs VERSION ...):
#   #include "acs/version.hpp"
#   acs::version()            "0.2.0"
#   acs::build_description()  "0.2.0 (git v0.1-123-gabcdef-dirty)" from a checkout, "0.2.0"
#                             otherwise
# The description is evaluated at BUILD time, not at configure time: the custom target
# acs_version_describe runs src/version/generate.cmake on every build, which rewrites the
# generated .cpp only when its text changes (a commit, a local edit), so an unchanged tree
# relinks nothing. Works without git and outside a checkout (the description is then the
# version alone).
#
# Plain C++ (no OS, no allocation) with the flight flags: it builds for every target, the
# bare-metal Cortex-M7 included; the host git runs the describe when cross-compiling.
#
# Defined when acs is the top-level project, or when a parent builds the task or the
# simulator (their programs print it); a subproject's default "core only" defines acs_core
# alone (tests/downstream/subdir checks that).
if(NOT (PROJECT_IS_TOP_LEVEL OR ACS_BUILD_TASK OR ACS_BUILD_SIM))
  return()
endif()

# Host git (the cross toolchains set CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER). None is fine.
find_package(Git QUIET)
if(GIT_FOUND)
  set(ACS_VERSION_GIT "${GIT_EXECUTABLE}")
else()
  set(ACS_VERSION_GIT "")
  message(STATUS "acs_version: git not found; build_description() is the version alone")
endif()

add_subdirectory(${PROJECT_SOURCE_DIR}/src/version ${PROJECT_BINARY_DIR}/src/version)
