add_subdirectory(core)
if(ACS_BUILD_TASK)
  add_subdirectory(task)
endif()
# Every target under src/ is flight code: the rules are applied here, once, to all of them.
acs_enforce_flight_rules(${CMAKE_CURRENT_SOURCE_DIR})
