# SPDX-License-Identifier: Apache-2.0
# DDS bridge of the simulator: the controller across DDS (lockstep and realtime).
add_library(acs_sim_bridge STATIC src/dds_port.cpp)
add_library(acs::sim_bridge ALIAS acs_sim_bridge)
target_include_directories(acs_sim_bridge PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(acs_sim_bridge PUBLIC acs::sim_engine acs::task_dds)
target_compile_options(acs_sim_bridge PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
