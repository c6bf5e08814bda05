// SPDX-License-Identifier: Apache-2.0
// acs_sim --controller in-process: the flight controller linked into the simulator.
#include <cstdio>

#include "acs_sim/inprocess_port.hpp"
#include "runner.hpp"

namespace acs::sim::app {

int run_in_process(const Options& o, const ScenarioSpec& spec) {
  InProcessPort local;
  if (!local.configure(spec.task.controller)) {
    std::fprintf(stderr, "%s: the controller rejects this configuration\n",
                 spec.controller_config_path.c_str());
    return kExitBadInput;
  }
  RunState st;
  const int rc = prepare_run(o, spec, local, st);
  if (rc >= 0) {
    return rc;
  }
  run_steps(o, spec, st);
  return finish_run(o, spec, st, {});
}

}  // namespace acs::sim::app
