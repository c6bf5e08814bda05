// SPDX-License-Identifier: Apache-2.0
#include "examples.hpp"

#include <gtest/gtest.h>

namespace acs::test {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
using acs::sim::Vec3;
}  // namespace

acs::task::TaskConfig load_task_config_or_fail(const std::string& name) {
  acs::task::TaskConfig cfg;
  acs::task::ConfigError err;
  const std::string path = std::string(ACS_SOURCE_DIR) + "/config/" + name;
  EXPECT_TRUE(acs::task::load_task_config(path.c_str(), cfg, err)) << err.message;
  return cfg;
}

acs::sim::SimulationConfig example1(const acs::task::TaskConfig& task) {
  acs::sim::SimulationConfig c;
  c.name = "example1";
  c.plant.J_B = Vec3(195.0, 121.0, 189.0).asDiagonal();
  const acs::sim::KeplerElements el{7028.0e3, 0.001, 1.439897, 1.523599, 0.0, 1.23};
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

acs::sim::SimulationConfig example2(const acs::task::TaskConfig& task) {
  acs::sim::SimulationConfig c = example1(task);
  c.name = "example2";
  c.target.kind = acs::sim::TargetSpec::Kind::kInertialDirection;
  c.target.q_I = task.controller.guidance.q_I;
  const Vec3 q0(-0.162161484770419, 0.635129976541619, -0.755191078969618);
  const Vec3 qd0 = Vec3(0.296186315679564, -0.828484883752114, -0.760371266945204) * 1e-4;
  c.initial.omega_BI_B = qd0.cross(q0);  // ERRATA: smallest rate consistent with q̇_B(t0)
  acs::sim::TimedCommand cmd;
  cmd.t_s = 0.0;
  cmd.kind = acs::sim::TimedCommand::Kind::kReorient;
  cmd.t1_s = 1000.0;
  cmd.q_B_t1 = Vec3(0.25, 0.433012701892219, -0.866025403784439);
  cmd.q_B_dot_t1 = Vec3::Zero();
  c.commands.push_back(cmd);
  return c;
}

}  // namespace acs::test
