// SPDX-License-Identifier: Apache-2.0
// acs_sim: runs a scenario (config/scenarios/*.toml) against the flight controller and writes
// telemetry.csv, summary.json and plots. Exit codes: 0 ok, 2 bad input (scenario,
// controller configuration, command line), 1 runtime failure.
//   options.*        the command line, its bounds and the checks against the scenario
//   run_in_process.cpp, run_dds.cpp   one runner per controller kind
//   runner.*         the step loop (wall-clock guard), summary.json, plots
//   summary.*        the printed summary;  campaign.*  Monte Carlo (--campaign)
#include <cstdio>
#include <string>

#include "acs_sim/scenario.hpp"
#include "campaign.hpp"
#include "options.hpp"
#include "runner.hpp"

int main(int argc, char** argv) {
  using namespace acs::sim::app;
  Options o;
  const int prc = parse_options(argc, argv, o);
  if (prc >= 0) {
    return prc;
  }
  if (o.merge()) {
    MergeOptions m;
    m.inputs = o.merge_inputs;
    m.out_dir = o.out_dir;
    m.progress = !o.quiet;
    m.plots = !o.no_plots;
    return merge_campaign(m);
  }
  acs::sim::ScenarioSpec spec;
  std::string error;
  if (!acs::sim::load_scenario(o.scenario_path, spec, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitBadInput;
  }
  for (const std::string& w : spec.warnings) {
    std::fprintf(stderr, "acs_sim: warning: %s: %s\n", o.scenario_path.c_str(), w.c_str());
  }
  if (o.print_controller_config) {
    std::printf("%s\n", spec.controller_config_path.c_str());
    return kExitOk;
  }
  if (!apply_options(o, spec, &error)) {
    std::fprintf(stderr, "acs_sim: %s\n", error.c_str());
    return kExitBadInput;
  }
  if (o.campaign.cases > 0) {
    const int crc = run_campaign(spec, o.campaign);
    return crc == 2 ? kExitBadInput : crc;
  }
  return o.dds() ? run_over_dds(o, spec) : run_in_process(o, spec);
}
