// The paper's Example 1 and Example 2 in-process: the flight controller, configured from the
// task configuration files in config/, against the reference plant.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "acs_sim/inprocess_port.hpp"
#include "acs_sim/simulation.hpp"
#include "task/config.hpp"

namespace {

using acs::sim::Vec3;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

acs::task::TaskConfig load(const std::string& name) {
  acs::task::TaskConfig cfg;
  acs::task::ConfigError err;
  const std::string path = std::string(ACS_SOURCE_DIR) + "/config/" + name;
  EXPECT_TRUE(acs::task::load_task_config(path.c_str(), cfg, err)) << err.message;
  return cfg;
}

// Example 1's initial data (paper, items 2–6).
acs::sim::SimulationConfig example1_sim(const acs::task::TaskConfig& task) {
  acs::sim::SimulationConfig c;
  c.name = "example1";
  c.plant.J_B = Vec3(195.0, 121.0, 189.0).asDiagonal();
  acs::sim::KeplerElements el{7028.0e3, 0.001, 1.439897, 1.523599, 0.0, 1.23};
  acs::sim::kepler_to_cartesian(el, c.plant.mu, c.initial.r_I_m, c.initial.v_I_m_s);
  c.initial.lambda_IB = acs::sim::Quat(0.670900566645541, -0.077273729904976,
                                       -0.1628015368791540, -0.719316939833235);
  c.initial.omega_BI_B = Vec3(0.0, 0.001, 0.0);
  c.target.kind = acs::sim::TargetSpec::Kind::kGroundStation;
  c.target.lat_rad = 45.0 * kDeg;
  c.target.lon_rad = 60.0 * kDeg;
  c.e_B = task.controller.e_B;
  c.control_period_s = 1.0 / task.executive.rate_hz;
  c.duration_s = 1500.0;
  return c;
}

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
  const acs::task::TaskConfig task = load("acs.toml");
  const RunResult r = run(example1_sim(task), task);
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
  const acs::task::TaskConfig task = load("acs-example2.toml");
  acs::sim::SimulationConfig sc = example1_sim(task);
  sc.name = "example2";
  sc.target.kind = acs::sim::TargetSpec::Kind::kInertialDirection;
  sc.target.q_I = task.controller.guidance.q_I;
  const Vec3 q0(-0.162161484770419, 0.635129976541619, -0.755191078969618);
  const Vec3 qd0 = Vec3(0.296186315679564, -0.828484883752114, -0.760371266945204) * 1e-4;
  sc.initial.omega_BI_B = qd0.cross(q0);  // ERRATA: smallest rate consistent with q̇_B(t0)
  acs::sim::TimedCommand cmd;
  cmd.t_s = 0.0;
  cmd.kind = acs::sim::TimedCommand::Kind::kReorient;
  cmd.t1_s = 1000.0;
  cmd.q_B_t1 = Vec3(0.25, 0.433012701892219, -0.866025403784439);
  cmd.q_B_dot_t1 = Vec3::Zero();
  sc.commands.push_back(cmd);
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
