// SPDX-License-Identifier: Apache-2.0
// The paper's Example 1 and Example 2 in-process: the flight controller, configured from the
// task configuration files in config/, against the reference plant.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "acs_sim/inprocess_port.hpp"
#include "acs_sim/simulation.hpp"
#include "../support/examples.hpp"
#include "acs/task/config.hpp"

namespace {

using acs::sim::Vec3;
using acs::test::example1;
using acs::test::example2;

struct RunResult {
  acs::sim::Summary summary;
  double max_psi_after_settle_deg = 0.0;
  Vec3 q_B_t0 = Vec3::Zero();
  Vec3 q_B_dot_t0 = Vec3::Zero();
};

RunResult run(const acs::sim::SimulationConfig& sc, const acs::task::TaskConfig& task) {
  acs::sim::InProcessPort port;
  EXPECT_TRUE(port.configure(task.controller));
  acs::sim::Simulation sim;
  std::string err;
  EXPECT_TRUE(sim.configure(sc, port, &err)) << err;
  RunResult r;
  while (!sim.done()) {
    const acs::sim::StepRecord& rec = sim.step();
    if (rec.step == 0) {
      r.q_B_t0 = port.last_outputs().q_B;
      r.q_B_dot_t0 = port.last_outputs().q_B_dot;
    }
  }
  r.summary = sim.summary();
  return r;
}

TEST(Example1, PointsTheAntennaAtTheGroundStation) {
  const acs::task::TaskConfig task = acs::test::load_task_config_or_fail("acs.toml");
  const RunResult r = run(example1(task), task);
  const acs::sim::Summary& s = r.summary;
  std::printf("Example 1: psi0 %.6f deg, final %.3e deg, settle %.1f s, max torque %.4f N m, "
              "energy %.4f\n",
              s.psi0_deg, s.psi_final_deg, s.settle_time_s, s.max_torque_Nm, s.torque_energy);
  EXPECT_GT(s.psi0_deg, 1.0);
  EXPECT_TRUE(s.settled);
  EXPECT_LT(s.psi_final_deg, 1e-3);
  EXPECT_LT(s.settle_time_s, 1000.0);
  EXPECT_EQ(s.replies_missing, 0u);
  EXPECT_EQ(s.saturated_steps, 0u);
}

TEST(Example2, ReachesTheTerminalDirectionAtT1) {
  const acs::task::TaskConfig task = acs::test::load_task_config_or_fail("acs-example2.toml");
  const acs::sim::SimulationConfig sc = example2(task);
  const Vec3 q0(-0.162161484770419, 0.635129976541619, -0.755191078969618);
  const Vec3 qd0 = Vec3(0.296186315679564, -0.828484883752114, -0.760371266945204) * 1e-4;
  const RunResult r = run(sc, task);
  const acs::sim::Summary& s = r.summary;
  std::printf("Example 2: psi0 %.6f deg, terminal %.3e deg, final %.3e deg, max torque %.4f N m, "
              "energy %.6f\n",
              s.psi0_deg, s.terminal_error_deg, s.psi_final_deg, s.max_torque_Nm,
              s.torque_energy);
  // The controller sees the paper's boundary conditions at t0.
  EXPECT_LT((r.q_B_t0 - q0).norm(), 1e-12);
  EXPECT_LT((r.q_B_dot_t0 - qd0).norm(), 1e-12);
  ASSERT_TRUE(s.has_terminal);
  EXPECT_LT(s.terminal_error_deg, 1e-3);
  EXPECT_LT(s.psi_final_deg, 1e-3);
}

}  // namespace
