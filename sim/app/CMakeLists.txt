# SPDX-License-Identifier: Apache-2.0
# acs_sim: the simulator's command line (CLI11). Telemetry CSV, summary.json (nlohmann/json),
# plots through gnuplot run as a child process.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.2 REQUIRED)
add_executable(acs_sim main.cpp options.cpp runner.cpp run_in_process.cpp run_dds.cpp summary.cpp
  outputs.cpp plots.cpp faults_cli.cpp campaign.cpp)
# acs::version: --version prints "acs_sim <acs::build_description()>" (cmake/AcsVersion.cmake).
target_link_libraries(acs_sim PRIVATE acs::sim_scenario acs::version CLI11::CLI11
                      nlohmann_json::nlohmann_json)
if(ACS_WITH_DDS)
  target_link_libraries(acs_sim PRIVATE acs::sim_bridge)
else()
  target_compile_definitions(acs_sim PRIVATE ACS_SIM_NO_DDS=1)
endif()
target_compile_options(acs_sim PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
