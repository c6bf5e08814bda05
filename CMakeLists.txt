cmake_minimum_required(VERSION 3.25)
project(acs VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Uniaxial-pointing attitude controller (vector-motion model) and its plant simulator")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(AcsFlightFlags)

# A bare-metal toolchain builds the core only; everything that needs an OS is left out
# automatically (see toolchains/).
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(ACS_HOSTED OFF)
else()
  set(ACS_HOSTED ON)
endif()

option(ACS_BUILD_TESTS "Build the GoogleTest suites" ${ACS_HOSTED})
option(ACS_BUILD_SIM "Build the plant simulator (host tool)" ${ACS_HOSTED})
option(ACS_BUILD_BENCH "Build the Google Benchmark programs" ${ACS_HOSTED})
# tests/target: the Controller::step test vectors — the host check in a hosted build, the
# Cortex-M7 program (run under qemu-system-arm) in a bare-metal one.
option(ACS_BUILD_TARGET_TESTS "Build the target test vectors (tests/target)" ON)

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

# DDS is for hosted targets (the task, the simulator bridge); a bare-metal build leaves it out.
if(ACS_HOSTED)
  option(ACS_WITH_DDS "Build the DDS task, types and bridge" ON)
else()
  set(ACS_WITH_DDS OFF)
endif()
if(ACS_WITH_DDS)
  find_package(CycloneDDS 0.10 REQUIRED)
  add_subdirectory(idl)
endif()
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
