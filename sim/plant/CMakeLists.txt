# SPDX-License-Identifier: Apache-2.0
# acs_plant: the reference plant (truth model) used by the simulator and the scenario tests.
# Rigid-body attitude dynamics + two-body (optionally J2) orbit, integrated with Boost.Odeint.
# Host code (exceptions allowed). Deliberately independent of the flight core's formulas: it
# uses Eigen directly and does not link acs::core.
add_library(acs_plant STATIC
  src/plant.cpp)
add_library(acs::plant ALIAS acs_plant)
target_include_directories(acs_plant PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# Boost::headers is PUBLIC (header-only, costs nothing) so that users such as the plant tests
# can integrate their own reference ODEs with the same Boost.Odeint.
target_link_libraries(acs_plant
  PUBLIC Eigen3::Eigen Boost::headers)
target_compile_features(acs_plant PUBLIC cxx_std_20)
target_compile_options(acs_plant PRIVATE -Wall -Wextra -Wpedantic -Wshadow)

# The plant is templated Boost.Odeint + Eigen code: unoptimized it is ~100x slower
# (15000 x 0.1 s steps take ~1 s at -O0 against ~6 ms at -O2), which would break the
# simulator's real-time budget in Debug builds. Keep it optimized there (debug info stays).
option(ACS_PLANT_OPTIMIZE_DEBUG "Compile acs_plant with -O2 also in Debug builds" ON)
if(ACS_PLANT_OPTIMIZE_DEBUG)
  target_compile_options(acs_plant PRIVATE $<$<CONFIG:Debug>:-O2>)
endif()
