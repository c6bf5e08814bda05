find_package(benchmark REQUIRED)

# Google Benchmark: ns/step of Controller::step and of the planner.
add_executable(bench_core bench_core.cpp core_fixtures.cpp)
target_link_libraries(bench_core PRIVATE acs::core benchmark::benchmark)

# Fixed-count driver for callgrind (instructions/step are counted between the toggles).
add_executable(count_core_steps count_core_steps.cpp core_fixtures.cpp)
target_link_libraries(count_core_steps PRIVATE acs::core)

if(ACS_WITH_DDS)
  # Raw DDS baseline for the loopback round trip (answers samples without a controller).
  add_executable(dds_echo dds_echo.cpp)
  target_link_libraries(dds_echo PRIVATE acs::task_dds)
endif()
