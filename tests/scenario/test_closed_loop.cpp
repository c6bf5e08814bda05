// SPDX-License-Identifier: Apache-2.0
// Closed-loop properties against the reference plant: Theorem 1 from many random initial
// states, the antipodal start, unequal gains, and spin damping that leaves q_B alone.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "acs_sim/inprocess_port.hpp"
#include "acs_sim/simulation.hpp"

namespace {

using acs::sim::Quat;
using acs::sim::Vec3;

acs::ControllerParams inertial_params() {
  acs::ControllerParams p;
  p.J_B = Vec3(195.0, 121.0, 189.0).asDiagonal();
  p.e_B = Vec3(0.25, 0.433012701892219, -0.866025403784439);
  p.guidance.kind = acs::GuidanceKind::kInertialDirection;
  p.guidance.q_I = Vec3(0.724255717071777, -0.132451352304696, -0.676690694159084);
  p.torque_limit_B_Nm = Vec3::Constant(5.0);
  return p;
}

acs::sim::SimulationConfig inertial_sim(const acs::ControllerParams& p, const Quat& lambda_IB,
                                        const Vec3& omega, double duration_s) {
  acs::sim::SimulationConfig c;
  c.plant.J_B = p.J_B;
  c.initial.r_I_m = Vec3(7.028e6, 0.0, 0.0);
  c.initial.v_I_m_s = Vec3(0.0, 7.53e3, 0.0);
  c.initial.lambda_IB = lambda_IB;
  c.initial.omega_BI_B = omega;
  c.target.kind = acs::sim::TargetSpec::Kind::kInertialDirection;
  c.target.q_I = p.guidance.q_I;
  c.e_B = p.e_B;
  c.control_period_s = 0.1;
  c.duration_s = duration_s;
  return c;
}

struct Outcome {
  acs::sim::Summary summary;
  bool torque_finite_and_bounded = true;
  double max_psi_late_deg = 0.0;  // over the last 10 % of the run
  double max_psi_deg = 0.0;       // over the whole run
  double spin_final = 0.0;        // |q_Bᵀ ω_BI_B| at the end
  std::uint64_t escapes = 0;
};

Outcome fly(const acs::ControllerParams& p, const acs::sim::SimulationConfig& sc) {
  acs::sim::InProcessPort port;
  EXPECT_TRUE(port.configure(p));
  acs::sim::Simulation sim;
  std::string err;
  EXPECT_TRUE(sim.configure(sc, port, &err)) << err;
  Outcome o;
  while (!sim.done()) {
    const acs::sim::StepRecord& r = sim.step();
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(r.torque_command_B_Nm[i]) ||
          std::fabs(r.torque_command_B_Nm[i]) > p.torque_limit_B_Nm[i]) {
        o.torque_finite_and_bounded = false;
      }
    }
    o.max_psi_deg = std::fmax(o.max_psi_deg, r.psi_deg);
    if (r.t_s >= 0.9 * sc.duration_s) {
      o.max_psi_late_deg = std::fmax(o.max_psi_late_deg, r.psi_deg);
    }
    o.spin_final = std::fabs(r.q_B.dot(r.omega_BI_B));
  }
  o.summary = sim.summary();
  o.escapes = port.controller().counters().antipodal_escapes;
  return o;
}

Quat random_attitude(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quat q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q;
}

Vec3 random_rate(std::mt19937_64& rng, double max_rad_s) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec3 w;
  do {
    w = Vec3(u(rng), u(rng), u(rng));
  } while (w.norm() > 1.0);
  return max_rad_s * w;
}

// 200 random initial attitudes (uniform on SO(3)) and rates up to 0.01 rad/s.
TEST(Theorem1ClosedLoop, ConvergesFrom200RandomStarts) {
  std::mt19937_64 rng(20240424);
  const acs::ControllerParams p = inertial_params();
  int converged = 0;
  double worst_deg = 0.0;
  for (int k = 0; k < 200; ++k) {
    const Quat lambda = random_attitude(rng);
    const Vec3 w = random_rate(rng, 0.01);
    const Outcome o = fly(p, inertial_sim(p, lambda, w, 2500.0));
    ASSERT_TRUE(o.torque_finite_and_bounded) << "case " << k;
    worst_deg = std::fmax(worst_deg, o.max_psi_late_deg);
    EXPECT_LT(o.max_psi_late_deg, 0.01) << "case " << k << " psi0 " << o.summary.psi0_deg;
    converged += o.max_psi_late_deg < 0.01 ? 1 : 0;
  }
  std::printf("Theorem 1: %d/200 converged, worst late psi %.3e deg\n", converged, worst_deg);
  EXPECT_EQ(converged, 200);
}

// Unequal diagonal gains are not covered by the equal-gain pendulum argument: check them.
TEST(Theorem1ClosedLoop, UnequalGainsConverge) {
  std::mt19937_64 rng(7);
  acs::ControllerParams p = inertial_params();
  p.stabilization.k1 = Vec3(2.0e-4, 6.0e-4, 1.0e-3);
  p.stabilization.k2 = Vec3(3.0e-2, 5.0e-2, 6.0e-2);
  for (int k = 0; k < 50; ++k) {
    const Outcome o = fly(p, inertial_sim(p, random_attitude(rng), random_rate(rng, 0.005), 3000.0));
    EXPECT_LT(o.max_psi_late_deg, 0.01) << "case " << k << " psi0 " << o.summary.psi0_deg;
  }
}

// q_B = −e_B at rest: the unstable equilibrium. The escape target takes it off, no NaN.
TEST(Theorem1ClosedLoop, ExactAntipodalStartConverges) {
  acs::ControllerParams p = inertial_params();
  p.J_B = Vec3(150.0, 150.0, 150.0).asDiagonal();
  p.e_B = Vec3::UnitZ();
  p.guidance.q_I = Vec3::UnitZ();
  // Λ_IB turning B by π about x: the inertial z axis is seen along −z_B.
  const Quat lambda(0.0, 1.0, 0.0, 0.0);
  const Outcome o = fly(p, inertial_sim(p, lambda, Vec3::Zero(), 2500.0));
  EXPECT_NEAR(o.summary.psi0_deg, 180.0, 1e-9);
  EXPECT_GT(o.escapes, 0u);
  EXPECT_TRUE(o.torque_finite_and_bounded);
  EXPECT_LT(o.summary.psi_final_deg, 0.01);
  // Without the escape the documented behaviour is to stay there with zero torque.
  p.antipodal_cone_rad = 0.0;
  const Outcome stuck = fly(p, inertial_sim(p, lambda, Vec3::Zero(), 200.0));
  EXPECT_NEAR(stuck.summary.psi_final_deg, 180.0, 1e-6);
  EXPECT_LT(stuck.summary.max_torque_Nm, 1e-12);
}

// Spin about the pointed axis is left alone by (31); the damping removes it. In continuous
// time it does not disturb q_B at all (ω̇ ∥ q_B); what is left comes from holding the torque
// constant over a control period while the body spins, so it must shrink with the period.
TEST(SpinDamping, RemovesSpinAboutTheAxisAndKeepsPointing) {
  acs::ControllerParams p = inertial_params();
  // Start pointed, spinning about the pointed axis at 0.02 rad/s.
  const Vec3 q_I = p.guidance.q_I;
  const Quat lambda = Quat::FromTwoVectors(p.e_B, q_I);  // maps e_B onto q_I
  const Vec3 q_B0 = lambda.conjugate() * q_I;
  ASSERT_LT((q_B0 - p.e_B).norm(), 1e-12);
  const Vec3 w0 = 0.02 * p.e_B;
  const Outcome plain = fly(p, inertial_sim(p, lambda, w0, 600.0));
  p.spin_damping_per_s = 0.02;
  acs::sim::SimulationConfig sc = inertial_sim(p, lambda, w0, 600.0);
  const Outcome damped = fly(p, sc);
  sc.control_period_s = 0.025;
  const Outcome damped_fast = fly(p, sc);
  std::printf("spin: plain %.3e rad/s, damped %.3e rad/s; max psi plain %.3e, damped %.3e "
              "(dt 0.1 s), %.3e deg (dt 0.025 s)\n",
              plain.spin_final, damped.spin_final, plain.max_psi_deg, damped.max_psi_deg,
              damped_fast.max_psi_deg);
  EXPECT_GT(plain.spin_final, 0.019);  // (31) leaves the spin uncontrolled: it persists
  EXPECT_LT(damped.spin_final, 1e-4);
  EXPECT_LT(plain.max_psi_deg, 1e-4);
  EXPECT_LT(damped.max_psi_deg, 5e-3);  // measured 2.6e-3 deg at 10 Hz
  // First order in the control period: a quarter of the period, at most about a quarter.
  EXPECT_LT(damped_fast.max_psi_deg, 0.35 * damped.max_psi_deg);
  EXPECT_LT(damped.summary.psi_final_deg, 1e-5);
}

}  // namespace
