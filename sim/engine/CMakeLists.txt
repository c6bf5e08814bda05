# SPDX-License-Identifier: Apache-2.0
# acs_sim_engine: sensors, actuator, the simulation loop and the in-process controller port.
find_library(ACS_GEOGRAPHICLIB GeographicLib REQUIRED)
add_library(acs_sim_engine STATIC
  src/sensors.cpp
  src/actuator.cpp
  src/simulation.cpp
  src/inprocess_port.cpp
  src/fault_injector.cpp)
add_library(acs::sim_engine ALIAS acs_sim_engine)
target_include_directories(acs_sim_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(acs_sim_engine PUBLIC acs::plant acs::core acs::task_exec PRIVATE ${ACS_GEOGRAPHICLIB})
target_compile_options(acs_sim_engine PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
