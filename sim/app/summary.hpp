// SPDX-License-Identifier: Apache-2.0
// The summary acs_sim prints on stdout at the end of a run (summary.json: outputs.hpp).
#pragma once

#include <string>
#include <vector>

#include "acs_sim/scenario.hpp"
#include "acs_sim/simulation.hpp"
#include "outputs.hpp"

namespace acs::sim::app {

// Ψ0, final Ψ, settle time, peak torque, terminal error; with DDS the round trips, the task's
// health, commands and the security counters.
void print_summary(const ScenarioSpec& spec, const Summary& s, const RunInfo& info);
// The last line: where the outputs are.
void print_outputs_line(const std::string& out_dir, const std::vector<std::string>& pngs);

}  // namespace acs::sim::app
