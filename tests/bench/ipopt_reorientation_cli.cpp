// SPDX-License-Identifier: Apache-2.0
// The numerical peer of Theorem 2 from the command line: Example 2 solved with IPOPT beside
// the analytic plan flown closed loop, both on the same equations; prints one JSON object.
//   ipopt_reorientation [--intervals N] [--cold] [--lbfgs] [--derivative-test] [--print-level L]
//                       [--config FILE]   (the controller for the analytic run; default
//                                          config/acs-example2.toml of the source tree)
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "ipopt_reorientation.hpp"
#include "acs/task/config.hpp"

int main(int argc, char** argv) {
  acs::bench::SolveOptions o;
  std::string config = std::string(ACS_SOURCE_DIR) + "/config/acs-example2.toml";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--intervals" && i + 1 < argc) {
      o.intervals = std::atoi(argv[++i]);
    } else if (a == "--cold") {
      o.warm_start = false;
    } else if (a == "--lbfgs") {
      o.exact_hessian = false;
    } else if (a == "--derivative-test") {
      o.derivative_test = true;
      o.print_level = 5;
    } else if (a == "--print-level" && i + 1 < argc) {
      o.print_level = std::atoi(argv[++i]);
    } else if (a == "--config" && i + 1 < argc) {
      config = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--intervals N] [--cold] [--lbfgs] [--derivative-test] "
                           "[--print-level L] [--config FILE]\n", argv[0]);
      return 2;
    }
  }
  if (o.intervals < 2) {
    std::fprintf(stderr, "ipopt_reorientation: --intervals must be >= 2\n");
    return 2;
  }
  try {
    static acs::task::TaskConfig cfg;
    static acs::task::ConfigError err;
    if (!acs::task::load_task_config(config.c_str(), cfg, err)) {
      std::fprintf(stderr, "ipopt_reorientation: %s\n", err.message);
      return 2;
    }
    const acs::bench::ReorientationProblem p = acs::bench::example2_problem();
    const acs::bench::AnalyticRun an = acs::bench::fly_analytic(p, cfg.controller,
                                                                1.0 / cfg.executive.rate_hz);
    const acs::bench::NumericalSolution s = acs::bench::solve_numerical(p, o);
    const acs::bench::Replay r = acs::bench::replay_rk4(p, s.traj, 50);
    std::printf("{\"intervals\": %d, \"warm_start\": %s, \"hessian\": \"%s\", \"ok\": %s, "
                "\"ipopt_status\": %d, \"iterations\": %d, \"solve_s\": %.9g, "
                "\"numerical_energy\": %.9g, \"numerical_energy_replay\": %.9g, "
                "\"max_defect\": %.3g, \"replay_max_attitude_err_rad\": %.3g, "
                "\"replay_max_rate_err\": %.3g, \"replay_terminal_error_rad\": %.3g, "
                "\"replay_terminal_rate\": %.3g, \"analytic_energy\": %.9g, "
                "\"analytic_terminal_error_rad\": %.3g, \"analytic_max_torque_Nm\": %.6g, "
                "\"energy_ratio_analytic_over_numerical\": %.6g}\n",
                o.intervals, o.warm_start ? "true" : "false",
                o.exact_hessian ? "exact" : "limited-memory", s.ok ? "true" : "false", s.status,
                s.iterations, s.solve_s, s.energy, r.energy, s.max_defect,
                r.max_attitude_err_rad, r.max_rate_err, r.terminal_error_rad, r.terminal_rate,
                an.plan_energy, an.terminal_error_rad, an.max_torque_Nm,
                an.plan_energy / r.energy);
    return s.ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ipopt_reorientation: %s\n", e.what());
    return 1;
  }
}
