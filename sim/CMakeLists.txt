# SPDX-License-Identifier: Apache-2.0
# Plant simulator (host tool). See docs/simulator.md.
find_package(Boost 1.74 REQUIRED)

# Reference plant (truth model): rigid body + orbit, Boost.Odeint. Target acs::plant.
add_subdirectory(plant)
add_subdirectory(engine)
if(ACS_WITH_DDS)
  add_subdirectory(bridge)
endif()
# Scenario files → SimulationConfig (acs::sim_scenario) and the acs_sim command line.
add_subdirectory(scenario)
add_subdirectory(app)
