# SPDX-License-Identifier: Apache-2.0
# acs_sim_scenario: scenario files (config/scenarios/*.toml) → SimulationConfig + the controller
# configuration they name. toml++ header-only; ERFA for epoch_utc → Earth rotation angle.
find_library(ACS_ERFA erfa REQUIRED)
find_path(ACS_ERFA_INCLUDE erfa.h REQUIRED)
add_library(acs_sim_scenario STATIC src/scenario.cpp)
add_library(acs::sim_scenario ALIAS acs_sim_scenario)
target_include_directories(acs_sim_scenario PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${ACS_ERFA_INCLUDE})
target_link_libraries(acs_sim_scenario PUBLIC acs::sim_engine acs::task_config
  PRIVATE ${ACS_ERFA})
target_compile_options(acs_sim_scenario PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
