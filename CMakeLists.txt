# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(acs VERSION 0.2.0 LANGUAGES C CXX
        DESCRIPTION "Uniaxial-pointing attitude controller (vector-motion model) and its plant simulator")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The default build type is the top-level project's choice only: as a subproject
# (add_subdirectory, FetchContent) the parent's CMAKE_BUILD_TYPE stands, even an empty one,
# and nothing is written into the parent's cache.
get_property(_acs_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT _acs_multi_config)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(AcsFlightFlags)

# A bare-metal toolchain builds the core only; everything that needs an OS is left out
# automatically (see toolchains/).
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(ACS_HOSTED OFF)
else()
  set(ACS_HOSTED ON)
endif()

# Top level: everything the target can build. As a subproject (add_subdirectory,
# FetchContent) the defaults are "core only" (acs::core); a parent turns more on by setting
# these variables before add_subdirectory.
if(ACS_HOSTED AND PROJECT_IS_TOP_LEVEL)
  set(_acs_full_default ON)
else()
  set(_acs_full_default OFF)
endif()
option(ACS_BUILD_TESTS "Build the GoogleTest suites" ${_acs_full_default})
option(ACS_BUILD_SIM "Build the plant simulator (host tool)" ${_acs_full_default})
option(ACS_BUILD_BENCH "Build the Google Benchmark programs" ${_acs_full_default})
# tests/target: the Controller::step test vectors — the host check in a hosted build, the
# Cortex-M7 program (run under qemu-system-arm) in a bare-metal one.
option(ACS_BUILD_TARGET_TESTS "Build the target test vectors (tests/target)" ${PROJECT_IS_TOP_LEVEL})
# install() rules and the CMake package (cmake/AcsPackage.cmake). Off in a subproject, so a
# parent's install does not carry the core's headers unless it asks for them.
option(ACS_INSTALL "Install the core, its CMake package and the programs" ${PROJECT_IS_TOP_LEVEL})

# AddressSanitizer + UndefinedBehaviorSanitizer for every target (host builds; see README).
option(ACS_SANITIZE "Build with -fsanitize=address,undefined (no recovery)" OFF)
if(ACS_SANITIZE)
  # -fno-sanitize=vptr: the dynamic-type check needs RTTI in every translation unit, and the
  # flight code is built with -fno-rtti. Header-only classes compiled on both sides (toml++'s
  # nodes: the task's config loader and the host's scenario loader) then keep the vtable of a
  # no-RTTI copy, which the check in a host translation unit reports as "invalid vptr".
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all)
endif()

# libFuzzer harnesses (tests/fuzz; clang only, configured by tests/fuzz/run.sh in build-fuzz/).
# Every target gets coverage instrumentation with ASan+UBSan (no recovery); the harnesses
# link libFuzzer's main.
option(ACS_BUILD_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang only)" OFF)
if(ACS_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ACS_BUILD_FUZZ needs clang (CXX=clang++-14; see tests/fuzz/run.sh)")
  endif()
  # -fno-sanitize=vptr: as for ACS_SANITIZE above (the flight code has no RTTI; a harness that
  # holds a flight class with virtual functions, such as the in-memory bus, would need it).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr
                      -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# The task (src/task: its libraries and acs_task) and DDS are for hosted targets; a
# bare-metal build leaves them out. The simulator, the tests and the fuzzers use the task's
# libraries.
if(ACS_HOSTED)
  option(ACS_BUILD_TASK "Build the ACS task (src/task: its libraries and acs_task)" ${_acs_full_default})
  option(ACS_WITH_DDS "Build the DDS task, types and bridge" ${_acs_full_default})
  if(NOT ACS_BUILD_TASK AND (ACS_BUILD_SIM OR ACS_BUILD_TESTS OR ACS_BUILD_BENCH OR ACS_BUILD_FUZZ))
    message(FATAL_ERROR "ACS_BUILD_SIM, ACS_BUILD_TESTS, ACS_BUILD_BENCH and ACS_BUILD_FUZZ "
            "use the task's libraries: turn them off or set ACS_BUILD_TASK=ON")
  endif()
else()
  set(ACS_BUILD_TASK OFF)
  set(ACS_WITH_DDS OFF)
endif()
if(ACS_WITH_DDS)
  find_package(CycloneDDS 0.10 REQUIRED)
  add_subdirectory(idl)
endif()
# acs_version (acs::version): the version above and the build's git description, for the
# programs' --version (cmake/AcsVersion.cmake, src/version). Before src/: the task links it.
include(AcsVersion)
add_subdirectory(src)
if(ACS_BUILD_SIM)
  add_subdirectory(sim)
endif()
if(ACS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ACS_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
if(ACS_BUILD_TARGET_TESTS AND NOT ACS_HOSTED)
  enable_testing()
  add_subdirectory(tests/target)
endif()

# After every subdirectory: the install() rules and the exported package cover the targets
# this configuration has defined (acs::core always; acs::idl, acs_task, acs_sim when built).
if(ACS_INSTALL)
  include(AcsPackage)
  # Debian packages acs-task, acs-sim, libacs-dev from the install components (cpack -G DEB;
  # tests/package/run.sh).
  include(AcsCPack)
endif()
if(ACS_BUILD_TESTS)
  include(AcsPackageTest)
endif()
