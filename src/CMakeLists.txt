# SPDX-License-Identifier: Apache-2.0
add_subdirectory(core)
if(ACS_BUILD_TASK)
  add_subdirectory(task)
  if(ACS_WITH_DDS)
    add_subdirectory(ctl)
  endif()
endif()
# Every target under src/ is flight code: the rules are applied here, once, to all of them.
acs_enforce_flight_rules(${CMAKE_CURRENT_SOURCE_DIR})
