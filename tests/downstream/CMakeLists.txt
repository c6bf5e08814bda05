# SPDX-License-Identifier: Apache-2.0
# A downstream project built against the installed acs package (tests/downstream/run.sh):
#   cmake -S tests/downstream -B B -DCMAKE_PREFIX_PATH=<prefix> && cmake --build B && B/acs_downstream
# Options:
#   ACS_DOWNSTREAM_VERSION  the version asked of find_package (default 0.2; run.sh also asks
#                           for one the package must refuse)
#   ACS_DOWNSTREAM_IDL      also find the component idl and build acs_downstream_idl
#   ACS_DOWNSTREAM_HEADERS  all (default): compile every installed header under include/acs
#                           (they need nothing that is not installed); each: one at a time
#                           (each is self-contained); off
cmake_minimum_required(VERSION 3.25)
project(acs_downstream LANGUAGES CXX)

set(ACS_DOWNSTREAM_VERSION 0.2 CACHE STRING "Version asked of find_package(acs)")
option(ACS_DOWNSTREAM_IDL "Also use the component idl (acs::idl)" OFF)
set(ACS_DOWNSTREAM_HEADERS all CACHE STRING "Compile the installed acs headers: all | each | off")
set_property(CACHE ACS_DOWNSTREAM_HEADERS PROPERTY STRINGS all each off)

if(ACS_DOWNSTREAM_IDL)
  find_package(acs ${ACS_DOWNSTREAM_VERSION} REQUIRED COMPONENTS idl)
else()
  find_package(acs ${ACS_DOWNSTREAM_VERSION} REQUIRED)
endif()
message(STATUS "acs ${acs_VERSION} from ${acs_DIR}")

add_executable(acs_downstream main.cpp)
# The C++ standard (C++20) comes from acs::core's interface.
target_link_libraries(acs_downstream PRIVATE acs::core)
target_compile_options(acs_downstream PRIVATE -Wall -Wextra)

# The installed headers: every include/acs/**/*.hpp of the package, compiled with nothing but
# the package's interface (so each needs only what is installed). "all": one translation
# unit includes them all (fast); "each": one per header, each included twice (each header is
# self-contained and guarded).
if(NOT ACS_DOWNSTREAM_HEADERS STREQUAL "off")
  get_target_property(_inc acs::core INTERFACE_INCLUDE_DIRECTORIES)
  set(_headers "")
  foreach(_d IN LISTS _inc)
    file(GLOB_RECURSE _h RELATIVE "${_d}" "${_d}/acs/*.hpp")
    list(APPEND _headers ${_h})
  endforeach()
  list(LENGTH _headers _n)
  if(_n EQUAL 0)
    message(FATAL_ERROR "no acs headers under acs::core's include directories (${_inc})")
  endif()
  set(_sources "")
  set(_all "")
  foreach(_h IN LISTS _headers)
    string(APPEND _all "#include \"${_h}\"\n")
    if(ACS_DOWNSTREAM_HEADERS STREQUAL "each")
      string(MAKE_C_IDENTIFIER "${_h}" _id)
      set(_cpp "${CMAKE_CURRENT_BINARY_DIR}/headers/${_id}.cpp")
      file(CONFIGURE OUTPUT "${_cpp}" CONTENT "#include \"${_h}\"\n#include \"${_h}\"\n")
      list(APPEND _sources "${_cpp}")
    endif()
  endforeach()
  if(NOT ACS_DOWNSTREAM_HEADERS STREQUAL "each")
    set(_cpp "${CMAKE_CURRENT_BINARY_DIR}/headers/all_headers.cpp")
    file(CONFIGURE OUTPUT "${_cpp}" CONTENT "${_all}")
    list(APPEND _sources "${_cpp}")
  endif()
  message(STATUS "header check (${ACS_DOWNSTREAM_HEADERS}): ${_n} installed headers")
  add_library(acs_downstream_headers OBJECT ${_sources})
  target_link_libraries(acs_downstream_headers PRIVATE acs::core)
  add_dependencies(acs_downstream acs_downstream_headers)
endif()

if(ACS_DOWNSTREAM_IDL)
  add_executable(acs_downstream_idl idl.cpp)
  target_link_libraries(acs_downstream_idl PRIVATE acs::idl)
endif()
