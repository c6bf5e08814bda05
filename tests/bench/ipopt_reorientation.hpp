// SPDX-License-Identifier: Apache-2.0
// The traditional terminal reorientation, an offline peer of Theorem 2 (issue 6): the paper's
// Example 2 solved numerically on the full Euler and kinematic equations, minimizing
// ∫‖M_u‖² dt by direct transcription (trapezoidal collocation) with IPOPT.
//
//   states   Λ_IB (4, scalar first, paper convention: Λ̇ = ½ Λ ∘ ω_B^BI), ω_B^BI (3)
//   controls M_u (3, body axes), piecewise linear between the nodes
//   dynamics J ω̇ = M − ω × J ω
//   t0:      Λ_IB(t0), ω(t0) fixed (Example 2's initial state, config/scenarios/example2.toml)
//   t1:      q_B(t1) = Λ̃_IB q_I Λ_IB / ‖Λ‖² equals the commanded q_B(t1) and q̇_B(t1) =
//            −ω × q_B = 0 (target fixed in inertial space): the two components of q_B and of
//            ω perpendicular to the commanded q_B(t1) vanish. The spin about q_B(t1) is
//            free, as it is for Theorem 2.
// Scaled for the solver: τ = (t − t0)/T, ω̄ = ω T, M̄ = M T²/J̄, J̄ = tr J / 3.
// Host code (exceptions, heap): never part of the flight build.
#pragma once

#include <string>
#include <vector>

#include "acs/controller.hpp"
#include "acs/types.hpp"

namespace acs::bench {

struct ReorientationProblem {
  Mat3 J_B = Mat3::Identity();
  Quat lambda_IB_t0 = Quat::Identity();
  Vec3 omega_BI_B_t0 = Vec3::Zero();
  Vec3 q_I = Vec3::UnitX();         // the target direction, fixed in inertial space
  Vec3 q_B_t1 = Vec3::UnitX();      // commanded direction at t1 (q̇_B(t1) = 0)
  double t0_s = 0.0;
  double t1_s = 1000.0;
};

// Example 2 as config/scenarios/example2.toml flies it.
ReorientationProblem example2_problem();

// One trajectory on nodes t_k (states, and the torque at the nodes).
struct Trajectory {
  std::vector<double> t_s;
  std::vector<Quat> lambda_IB;
  std::vector<Vec3> omega_BI_B;
  std::vector<Vec3> torque_B_Nm;
};

struct SolveOptions {
  int intervals = 100;              // collocation intervals (N + 1 nodes)
  bool warm_start = true;           // initial guess from the analytic plan flown closed loop
  bool exact_hessian = true;        // false: IPOPT's limited-memory quasi-Newton
  double tol = 1e-10;               // IPOPT tol (scaled problem)
  int max_iter = 500;
  int print_level = 0;
  bool derivative_test = false;     // IPOPT's first- and second-order derivative checker
};

struct NumericalSolution {
  bool ok = false;                  // IPOPT reported Solve_Succeeded
  int status = -1;                  // Ipopt::ApplicationReturnStatus
  int iterations = 0;
  double solve_s = 0.0;             // wall time of OptimizeTNLP (steady clock)
  double energy = 0.0;              // ∫‖M‖² dt (trapezoidal on the nodes), N²m²s
  double max_defect = 0.0;          // largest collocation defect (scaled units)
  Trajectory traj;
};

NumericalSolution solve_numerical(const ReorientationProblem& p, const SolveOptions& o);

// The analytic peer: the Controller in REORIENT (Theorem 2 plan + tracking law (83)) flown on
// an RK4 truth of the same equations, torque held over each period (the task's rate).
struct AnalyticRun {
  double plan_energy = 0.0;         // ∫‖M‖² dt over [t0, t1], N²m²s (held torque: exact sum)
  double terminal_error_rad = 0.0;  // angle q_B(t1), commanded
  double terminal_rate = 0.0;       // ‖q̇_B(t1)‖, 1/s
  double max_torque_Nm = 0.0;
  Trajectory traj;                  // every control step
};

// params: the controller (acs-example2.toml); period_s: control period.
AnalyticRun fly_analytic(const ReorientationProblem& p, const ControllerParams& params,
                         double period_s);

// Independent check of a numerical solution: RK4 integration (substeps per interval) of the
// piecewise-linear optimal torque from the initial state, compared with the solution's nodes.
struct Replay {
  double max_attitude_err_rad = 0.0;  // largest angle between replayed and solution attitude
  double max_rate_err = 0.0;          // largest ‖Δω‖, rad/s
  double terminal_error_rad = 0.0;    // angle between replayed q_B(t1) and the command
  double terminal_rate = 0.0;         // replayed ‖q̇_B(t1)‖ = ‖ω × q_B‖, 1/s
  double energy = 0.0;                // ∫‖M‖² dt of the interpolated torque (exact for linear)
};
Replay replay_rk4(const ReorientationProblem& p, const Trajectory& t, int substeps);

// Angle between unit vectors (robust for small angles).
double angle(const Vec3& a, const Vec3& b);

}  // namespace acs::bench
