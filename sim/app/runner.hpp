// SPDX-License-Identifier: Apache-2.0
// What every controller kind shares (acs_sim's main picks the runner: run_in_process.cpp,
// run_dds.cpp): the engine configured on a controller port, the telemetry, the step loop
// under the wall-clock guard, and the end of a run (summary.json, plots, the printed summary).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "acs_sim/fault_injector.hpp"
#include "acs_sim/scenario.hpp"
#include "acs_sim/simulation.hpp"
#include "options.hpp"
#include "outputs.hpp"

namespace acs::sim::app {

struct RunState {
  std::unique_ptr<Simulation> sim;
  TelemetryWriter csv;
  RunInfo info;
  double t_last_s = 0.0;
  FaultInjectingPort* injector = nullptr;  // its fault bits go into the telemetry
};

// Configures the simulation on `port` and opens the output directory and the telemetry.
// Returns -1 to go on, else the exit code (the reason is printed).
int prepare_run(const Options& o, const ScenarioSpec& spec, ControllerPort& port, RunState& st);

// Runs the steps to the end. An exception from the engine or the port (integrator guard, DDS
// run error) and the --max-wall-s guard stop the run and set info.status ("failed: ...").
void run_steps(const Options& o, const ScenarioSpec& spec, RunState& st);

// Closes the telemetry, writes summary.json and the plots, prints the summary (unless quiet)
// with print_extra's lines (may be empty) before the outputs line. Returns the exit code.
int finish_run(const Options& o, const ScenarioSpec& spec, RunState& st,
               const std::function<void()>& print_extra);

// The runners, one per controller kind.
int run_in_process(const Options& o, const ScenarioSpec& spec);
int run_over_dds(const Options& o, const ScenarioSpec& spec);

}  // namespace acs::sim::app
