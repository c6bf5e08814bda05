# SPDX-License-Identifier: Apache-2.0
# Flight-code rules, applied by one function to every target defined under src/.
# src/CMakeLists.txt calls acs_enforce_flight_rules() over all its targets after they are
# defined, so a new flight target gets the flags without anyone remembering to add them.

# -ffp-contract=off: no fused multiply-add contraction, so that the core gives the same
# torques on x86-64, aarch64 and the Cortex-M7 (GCC contracts by default on Arm).
set(ACS_FLIGHT_CXX_FLAGS
    -fno-exceptions -fno-rtti -fno-threadsafe-statics -ffp-contract=off
    -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wdouble-promotion -Werror)

function(acs_apply_flight_flags target)
  get_target_property(_type ${target} TYPE)
  if(_type STREQUAL "INTERFACE_LIBRARY")
    return()
  endif()
  target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${ACS_FLIGHT_CXX_FLAGS}>)
  set_property(TARGET ${target} PROPERTY ACS_FLIGHT_TARGET TRUE)
endfunction()

# Apply the flight flags to every target defined in the given directories (recursively).
function(acs_enforce_flight_rules)
  foreach(dir IN LISTS ARGN)
    get_property(_targets DIRECTORY "${dir}" PROPERTY BUILDSYSTEM_TARGETS)
    foreach(t IN LISTS _targets)
      acs_apply_flight_flags(${t})
    endforeach()
    get_property(_subdirs DIRECTORY "${dir}" PROPERTY SUBDIRECTORIES)
    if(_subdirs)
      acs_enforce_flight_rules(${_subdirs})
    endif()
  endforeach()
endfunction()
