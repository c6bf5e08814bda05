# In-process scenario tests: the flight controller against the reference plant.
acs_add_gtest(test_examples SOURCES test_examples.cpp
  LIBS acs::sim_engine acs::task_config LABELS scenario)
target_compile_definitions(test_examples PRIVATE ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
acs_add_gtest(test_closed_loop SOURCES test_closed_loop.cpp LIBS acs::sim_engine LABELS scenario)
