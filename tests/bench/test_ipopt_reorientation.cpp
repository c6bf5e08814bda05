// SPDX-License-Identifier: Apache-2.0
// The numerical peer (tests/bench/ipopt_reorientation.*) is correct: IPOPT's solution of
// Example 2 meets the boundary conditions and the dynamics, checked against an independent
// RK4 integration of its own (piecewise-linear) optimal torque, and costs no more torque
// energy than the analytic plan flown on the same equations (it is the optimum).
// Tolerances: trapezoidal collocation is second order, so the RK4 replay departs from the
// nodes by the discretization error, O(h²). With N = 100 intervals of 10 s it must stay within
// 1e-4 rad (0.006°) of every node's attitude and 1e-8 rad/s of its rate, meet q_B(t1) within
// 1e-4 rad and ‖q̇_B(t1)‖ < 1e-8 1/s (q̇_B(t0) is 1.2e-4 1/s); with N = 200 the attitude error
// must fall by at least 3× (the method's order, 4× in theory). Defects below 1e-10.
#include <gtest/gtest.h>

#include <string>

#include "ipopt_reorientation.hpp"
#include "acs/task/config.hpp"

namespace {

acs::ControllerParams example2_controller() {
  static acs::task::TaskConfig cfg;
  static acs::task::ConfigError err;
  const std::string path = std::string(ACS_SOURCE_DIR) + "/config/acs-example2.toml";
  EXPECT_TRUE(acs::task::load_task_config(path.c_str(), cfg, err)) << err.message;
  return cfg.controller;
}

TEST(IpoptReorientation, SolutionMeetsBoundaryConditionsAndDynamics) {
  const acs::bench::ReorientationProblem p = acs::bench::example2_problem();
  acs::bench::SolveOptions o;
  double attitude_err[2] = {};
  for (int pass = 0; pass < 2; ++pass) {
    o.intervals = pass == 0 ? 100 : 200;
    const acs::bench::NumericalSolution s = acs::bench::solve_numerical(p, o);
    ASSERT_TRUE(s.ok) << "IPOPT status " << s.status;
    ASSERT_EQ(s.traj.t_s.size(), static_cast<std::size_t>(o.intervals + 1));
    std::printf("N = %d: IPOPT %d iterations, %.3f s, energy %.6g, max defect %.2g\n",
                o.intervals, s.iterations, s.solve_s, s.energy, s.max_defect);
    EXPECT_LT(s.max_defect, 1e-10);
    // Initial state as given.
    EXPECT_LT(acs::bench::angle(s.traj.lambda_IB[0].normalized().conjugate() * p.q_I,
                                p.lambda_IB_t0.normalized().conjugate() * p.q_I),
              1e-14);
    EXPECT_LT((s.traj.omega_BI_B[0] - p.omega_BI_B_t0).norm(), 1e-15);

    const acs::bench::Replay r = acs::bench::replay_rk4(p, s.traj, 50);
    std::printf("  replay: attitude %.2g rad, rate %.2g rad/s, terminal %.2g rad, q_dot(t1) %.2g\n",
                r.max_attitude_err_rad, r.max_rate_err, r.terminal_error_rad, r.terminal_rate);
    EXPECT_LT(r.max_attitude_err_rad, 1e-4);
    EXPECT_LT(r.max_rate_err, 1e-8);
    EXPECT_LT(r.terminal_error_rad, 1e-4);
    EXPECT_LT(r.terminal_rate, 1e-8);
    attitude_err[pass] = r.max_attitude_err_rad;
    // The quaternion norm is not constrained (the terminal constraint is homogeneous in Λ):
    // trapezoidal collocation keeps it to O(h²).
    for (const acs::Quat& l : s.traj.lambda_IB) {
      EXPECT_NEAR(l.norm(), 1.0, 1e-5);
    }
    // The trapezoidal objective and the exact integral of the interpolated torque agree.
    EXPECT_NEAR(s.energy, r.energy, 1e-3 * r.energy);
  }
  EXPECT_LT(attitude_err[1], attitude_err[0] / 3.0);
}

TEST(IpoptReorientation, TheOptimumCostsNoMoreThanTheAnalyticPlan) {
  const acs::bench::ReorientationProblem p = acs::bench::example2_problem();
  const acs::bench::AnalyticRun an = acs::bench::fly_analytic(p, example2_controller(), 0.1);
  // The analytic plan, flown, meets the same terminal conditions.
  EXPECT_LT(an.terminal_error_rad, 1e-6);
  EXPECT_LT(an.terminal_rate, 1e-7);
  acs::bench::SolveOptions o;
  const acs::bench::NumericalSolution s = acs::bench::solve_numerical(p, o);
  ASSERT_TRUE(s.ok);
  const acs::bench::Replay r = acs::bench::replay_rk4(p, s.traj, 20);
  std::printf("energy: analytic %.6g, numerical %.6g N^2 m^2 s (ratio %.4f)\n", an.plan_energy,
              r.energy, an.plan_energy / r.energy);
  EXPECT_LE(r.energy, an.plan_energy);
  EXPECT_GT(r.energy, 0.0);
}

// Warm (from the analytic plan) and cold (constant initial state, zero torque) starts, and
// the limited-memory Hessian, reach the same optimum.
TEST(IpoptReorientation, ColdStartAndLimitedMemoryReachTheSameOptimum) {
  const acs::bench::ReorientationProblem p = acs::bench::example2_problem();
  acs::bench::SolveOptions o;
  o.intervals = 40;
  const acs::bench::NumericalSolution warm = acs::bench::solve_numerical(p, o);
  o.warm_start = false;
  const acs::bench::NumericalSolution cold = acs::bench::solve_numerical(p, o);
  ASSERT_TRUE(warm.ok);
  ASSERT_TRUE(cold.ok);
  EXPECT_NEAR(cold.energy, warm.energy, 1e-6 * warm.energy);
  o.warm_start = true;
  o.exact_hessian = false;
  o.tol = 1e-8;
  const acs::bench::NumericalSolution lbfgs = acs::bench::solve_numerical(p, o);
  ASSERT_TRUE(lbfgs.ok);
  EXPECT_NEAR(lbfgs.energy, warm.energy, 1e-4 * warm.energy);
  std::printf("iterations: warm %d, cold %d, limited-memory %d\n", warm.iterations,
              cold.iterations, lbfgs.iterations);
}

}  // namespace
