// SPDX-License-Identifier: Apache-2.0
// acs_sim's fault-injection options (--fault-*) and their report (summary.json "faults",
// and the table "injected / expected / counted by the task").
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "acs_sim/fault_injector.hpp"

namespace acs::sim::app {

// Adds the --fault-* options to the app, writing into cfg.
void add_fault_options(CLI::App& app, FaultConfig& cfg);

// Injected counts, the task's expected counts and (when health was received) what the task
// counted, side by side. `task` may be null.
struct TaskCounts {
  std::uint64_t samples_received = 0;
  std::uint64_t samples_rejected = 0;
  std::uint64_t samples_out_of_order = 0;
  std::uint64_t samples_missing = 0;
  std::uint64_t link_losses = 0;
  std::uint64_t sequence_jumps = 0;
  std::uint64_t samples_other_writer = 0;
  // Counted by the simulator's own port, not the task: second-controller torques refused.
  std::uint64_t sim_torques_other_writer = 0;
};
nlohmann::ordered_json fault_report(const FaultCounts& c, const TaskCounts* task);
// Prints the table on stdout; returns true if every expected count matches the task's.
bool print_fault_table(const FaultCounts& c, const TaskCounts* task);

}  // namespace acs::sim::app
