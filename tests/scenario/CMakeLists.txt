# SPDX-License-Identifier: Apache-2.0
# In-process scenario tests: the flight controller against the reference plant.
# Example 1 and 2 set-ups shared with the integration tests.
add_library(acs_test_examples STATIC ../support/examples.cpp)
target_link_libraries(acs_test_examples PUBLIC acs::sim_engine acs::task_config GTest::gtest)
target_compile_definitions(acs_test_examples PRIVATE ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

acs_add_gtest(test_examples SOURCES test_examples.cpp LIBS acs_test_examples LABELS scenario)
target_compile_definitions(test_examples PRIVATE ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
acs_add_gtest(test_closed_loop SOURCES test_closed_loop.cpp LIBS acs::sim_engine LABELS scenario)

# Scenario loader (no command line) and acs_sim end to end through its command line.
acs_add_gtest(test_scenario_loader SOURCES test_scenario_loader.cpp
  LIBS acs::sim_scenario LABELS scenario)
target_compile_definitions(test_scenario_loader PRIVATE ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(nlohmann_json 3.2 REQUIRED)
acs_add_gtest(test_scenario_cli SOURCES test_scenario_cli.cpp
  LIBS nlohmann_json::nlohmann_json LABELS scenario)
target_compile_definitions(test_scenario_cli PRIVATE ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ACS_SIM_EXE="$<TARGET_FILE:acs_sim>" ACS_TEST_WITH_DDS=$<BOOL:${ACS_WITH_DDS}>)
add_dependencies(test_scenario_cli acs_sim)

# Monte Carlo campaigns (acs_sim --campaign): a few hundred cases by default, 10 000 under
# the label "long" (tests/run.sh -L long). Columns: test, stabilization cases (the
# reorientation campaign runs half as many), pass cases (--campaign-kind passes), label.
foreach(_mc IN ITEMS "test_campaign;300;300;scenario" "test_campaign_long;10000;10000;long")
  list(GET _mc 0 _name)
  list(GET _mc 1 _cases)
  list(GET _mc 2 _pass_cases)
  list(GET _mc 3 _label)
  acs_add_gtest(${_name} SOURCES test_campaign.cpp ../support/process.cpp
    LIBS nlohmann_json::nlohmann_json LABELS ${_label})
  target_compile_definitions(${_name} PRIVATE ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ACS_SIM_EXE="$<TARGET_FILE:acs_sim>" ACS_CAMPAIGN_CASES=${_cases}
    ACS_PASS_CAMPAIGN_CASES=${_pass_cases})
  add_dependencies(${_name} acs_sim)
endforeach()

# Scenario bounds and files the loader refuses (issue 12 items 6, 7, 11).
acs_add_gtest(test_scenario_schema SOURCES test_scenario_schema.cpp
  LIBS acs::sim_scenario LABELS scenario)
target_compile_definitions(test_scenario_schema PRIVATE ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The ground-station pass scenarios (issue 13): AOS to LOS within the requirement, the slew
# onto the pass, the two-body prediction against the J2 truth.
acs_add_gtest(test_passes SOURCES test_passes.cpp LIBS acs::sim_scenario acs::sim_engine
  LABELS scenario)
target_compile_definitions(test_passes PRIVATE ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
