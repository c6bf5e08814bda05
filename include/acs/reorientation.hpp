// SPDX-License-Identifier: Apache-2.0
// Theorem 2: fixed-time terminal reorientation (eqs. 61–83, with the corrections to (66)/(80),
// (73) and (75) of docs/errata.md).
//
// An auxiliary vector x obeys ẍ = τ; the energy-optimal τ (77) that meets the four boundary
// conditions (62)–(63) is linear in time, x is cubic. The planned direction is q̂_B = x/‖x‖,
// with dq̂_B/dt (65) and û = d²q̂_B/dt² (66). The tracking law is stabilization.hpp's
// tracking_mu() (83).
//
// q̂_B is undefined where x passes through the origin. The planner finds the minimum of
// δ = ‖x‖ over the manoeuvre exactly (‖x‖² is a polynomial of degree 6: its critical points,
// isolated through its derivatives); below PlannerLimits::delta_min (plus the rounding of x)
// it inserts one via point (two cubic segments with a common position and velocity) and, if
// that still does not lift δ above the limit, refuses the plan with Status::kPlanSingular.
#pragma once

#include <array>
#include <cstdint>

#include "acs/status.hpp"
#include "acs/types.hpp"

namespace acs {

struct BoundaryConditions {
  double t0_s = 0.0;
  double t1_s = 0.0;
  Vec3 q_B_t0 = Vec3::UnitX();       // unit
  Vec3 q_B_dot_t0 = Vec3::Zero();    // 1/s, perpendicular to q_B_t0
  Vec3 q_B_t1 = Vec3::UnitX();       // unit
  Vec3 q_B_dot_t1 = Vec3::Zero();    // 1/s, perpendicular to q_B_t1
};

// The smallest ‖x(t)‖ any plan is accepted with, whatever PlannerLimits::delta_min says:
// below it q̂ = x/‖x‖ is numerically undefined.
inline constexpr double kMinPlanDelta = 1e-6;

struct PlannerLimits {
  double delta_min = 0.2;            // smallest accepted ‖x(t)‖ (x starts and ends at norm 1;
                                     // at least kMinPlanDelta is applied)
  double min_duration_s = 1.0;
  double max_duration_s = 86400.0;
  double unit_tol = 1e-6;            // | ‖q‖ − 1 | accepted (renormalized)
  double max_rate = 1.0;             // ‖q̇‖ accepted at the boundaries, 1/s
  bool allow_via_point = true;
};

// The planned motion at one instant.
struct PlanPoint {
  Vec3 x = Vec3::Zero();             // (73)
  Vec3 x_dot = Vec3::Zero();         // (72)
  Vec3 tau = Vec3::Zero();           // (67)
  Vec3 qhat_B = Vec3::UnitX();       // (64)
  Vec3 qhat_B_dot = Vec3::Zero();    // (65)
  Vec3 uhat_B = Vec3::Zero();        // (66)
  double delta = 1.0;                // ‖x‖
};

// One energy-optimal cubic of ẍ = τ between two boundary states.
struct CubicSegment {
  double t0_s = 0.0;
  double duration_s = 1.0;
  Vec3 x0 = Vec3::UnitX();
  Vec3 x0_dot = Vec3::Zero();
  Vec3 c1 = Vec3::Zero();            // (68)
  Vec3 c2 = Vec3::Zero();            // (69)

  // (68)–(71) from the boundary states; duration_s > 0.
  static CubicSegment fit(double t0_s, double duration_s, const Vec3& x0, const Vec3& x0_dot,
                          const Vec3& x1, const Vec3& x1_dot) noexcept;
  // (67), (72), (73) at time t_s (clamped to the segment).
  void evaluate(double t_s, Vec3& x, Vec3& x_dot, Vec3& tau) const noexcept;
  // min over the segment of ‖x(t)‖ and where it occurs; NaN when ‖x‖ is not finite somewhere
  // on it (overflow). Exact up to rounding: ‖x‖² is a polynomial of degree 6 whose critical
  // points are isolated through its derivatives (bounded, no sampling, no allocation).
  void min_norm(double& delta_min, double& t_at_min_s) const noexcept;
  // A bound on the rounding error of ‖x‖ as evaluate() and min_norm() compute it on the
  // segment: 16 ε times the sum of the norms of the cubic's terms at its end.
  double rounding_bound() const noexcept;
};

class ReorientationPlan {
 public:
  static constexpr std::uint8_t kMaxSegments = 2;

  // Builds the plan. Returns kOk, kPlanRepaired (a via point was used), or an error
  // (kNonFinite, kNotUnit, kZeroVector, kOutOfRange, kBadTimeSpan, kPlanSingular) in which
  // case the plan is left invalid.
  Status build(const BoundaryConditions& bc, const PlannerLimits& limits) noexcept;

  // The planned motion at t_s, clamped to [t0, t1]. Returns kNotInitialized on an invalid plan.
  Status evaluate(double t_s, PlanPoint& out) const noexcept;

  bool valid() const noexcept { return n_segments_ > 0; }
  std::uint8_t segments() const noexcept { return n_segments_; }
  double t0_s() const noexcept { return bc_.t0_s; }
  double t1_s() const noexcept { return bc_.t1_s; }
  const BoundaryConditions& boundary() const noexcept { return bc_; }
  double delta_min() const noexcept { return delta_min_; }
  double t_delta_min_s() const noexcept { return t_delta_min_s_; }
  void clear() noexcept { n_segments_ = 0; }

 private:
  // Sets delta_min_ over the segments (NaN: unusable) and says whether it clears
  // delta_limit by twice the rounding bound.
  bool measure_delta(double delta_limit) noexcept;

  BoundaryConditions bc_{};
  std::array<CubicSegment, kMaxSegments> seg_{};
  std::uint8_t n_segments_ = 0;
  double delta_min_ = 0.0;
  double t_delta_min_s_ = 0.0;
};

}  // namespace acs
