// SPDX-License-Identifier: Apache-2.0
// The paper's Example 1 and Example 2 set up for the simulation engine, shared by the
// in-process scenario tests and the DDS integration tests.
#pragma once

#include <string>

#include "acs_sim/simulation.hpp"
#include "acs/task/config.hpp"

namespace acs::test {

// config/<name> of the source tree; fails the calling test on error.
acs::task::TaskConfig load_task_config_or_fail(const std::string& name);

// Example 1 (antenna to ground station), duration 1500 s, control period from the config.
acs::sim::SimulationConfig example1(const acs::task::TaskConfig& task);
// Example 2 (terminal reorientation, t1 = 1000 s) with its REORIENT command at t = 0.
acs::sim::SimulationConfig example2(const acs::task::TaskConfig& task);

}  // namespace acs::test
