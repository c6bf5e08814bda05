// SPDX-License-Identifier: Apache-2.0
// ReorientationPlan::build and evaluate with fuzzed boundary conditions and limits.
//
// Input: u8 regime, boundary conditions (plausible or any bit pattern per field), limits
// (defaults with fuzzed fields), then evaluation times.
// Properties (abort on violation):
//   * build() returns a documented Status, and only kOk, kPlanRepaired or one of the errors
//     reorientation.hpp lists; a refused plan is invalid and evaluate() on it returns
//     kNotInitialized for every time (NaN and ±Inf included);
//   * kOk ⇒ 1 segment, kPlanRepaired ⇒ 2, t0/t1 as given, delta_min() >= limits.delta_min;
//   * for limits that Controller validate() would accept (delta_min in (0,1), durations
//     0 < min < max, unit_tol in (0, 0.1], max_rate > 0) and an accepted plan: evaluate() at
//     t0, t1 and 16 fuzzed times in [t0, t1] returns kOk with finite x, ẋ, τ, q̂, dq̂/dt, û,
//     ‖q̂‖ = 1 within 1e-12, ‖x‖ >= delta_min (1e-9 relative), ‖x‖ >= the plan's reported
//     delta_min() (1e-9 relative and tol_q below: the minimum is exact);
//     q̂(t0) = q0/‖q0‖ and q̂(t1) = q1/‖q1‖ within tol_q, dq̂/dt at both ends equal to the
//     given rates (radial part removed) within tol_v, where with R = ‖q̇0‖ + ‖q̇1‖ + π/T,
//     T = t1 − t0 and u = ulp(max(|t0|, |t1|)):
//         tol_q = 1e-9 + 1e-12 R T + 8 R u,   tol_v = 1e-9 (1 + R) + 2 R tol_q + 100 (R / T) u
//     (rounding of the cubic's terms, of magnitude R T, and of the via-point time t0 + T/2;
//     an error in the direction turns the rate by as much);
//   * evaluate() at any other time returns a documented Status (clamped to [t0, t1]).
#include <algorithm>
#include <limits>

#include "acs/quaternion.hpp"
#include "acs/reorientation.hpp"
#include "fuzz_common.hpp"
#include "fuzz_inputs.hpp"

using namespace acs;
using acs::fuzz::Bytes;

namespace {

bool finite_point(const PlanPoint& pp) {
  return all_finite(pp.x) && all_finite(pp.x_dot) && all_finite(pp.tau) && all_finite(pp.qhat_B) &&
         all_finite(pp.qhat_B_dot) && all_finite(pp.uhat_B) && std::isfinite(pp.delta);
}

double fuzz_value(Bytes& b, double plausible) {
  const std::uint8_t k = b.u8();
  if (k < 192) return plausible;
  if (k < 224) return b.special_or_raw();
  return plausible * std::ldexp(1.0, static_cast<std::int8_t>(b.u8()) / 4);
}

bool limits_valid(const PlannerLimits& l) {
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  return pos(l.delta_min) && l.delta_min < 1.0 && pos(l.min_duration_s) &&
         std::isfinite(l.max_duration_s) && l.max_duration_s > l.min_duration_s &&
         pos(l.unit_tol) && l.unit_tol <= 0.1 && pos(l.max_rate);
}

bool listed(Status s) {
  switch (s) {
    case Status::kOk: case Status::kPlanRepaired: case Status::kNonFinite:
    case Status::kNotUnit: case Status::kZeroVector: case Status::kOutOfRange:
    case Status::kBadTimeSpan: case Status::kPlanSingular:
      return true;
    default:
      return false;
  }
}

Vec3 rate_perpendicular(Bytes& b, const Vec3& q, double scale) {
  Vec3 v(b.unit_interval(), b.unit_interval(), b.unit_interval());
  v = (v - v.dot(q) * q) * scale;
  return v;
}

BoundaryConditions g_bc;
PlannerLimits g_lim;

void describe() {
  const BoundaryConditions& c = g_bc;
  std::fprintf(stderr,
               "t0 %.17g t1 %.17g\nq0 %.17g %.17g %.17g\nqd0 %.17g %.17g %.17g\n"
               "q1 %.17g %.17g %.17g\nqd1 %.17g %.17g %.17g\n"
               "limits delta_min %.17g min %.17g max %.17g unit_tol %.17g max_rate %.17g via %d\n",
               c.t0_s, c.t1_s, c.q_B_t0.x(), c.q_B_t0.y(), c.q_B_t0.z(), c.q_B_dot_t0.x(),
               c.q_B_dot_t0.y(), c.q_B_dot_t0.z(), c.q_B_t1.x(), c.q_B_t1.y(), c.q_B_t1.z(),
               c.q_B_dot_t1.x(), c.q_B_dot_t1.y(), c.q_B_dot_t1.z(), g_lim.delta_min,
               g_lim.min_duration_s, g_lim.max_duration_s, g_lim.unit_tol, g_lim.max_rate,
               g_lim.allow_via_point ? 1 : 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  BoundaryConditions bc;
  PlannerLimits lim;
  // Limits: defaults, each field possibly fuzzed.
  lim.delta_min = fuzz_value(b, lim.delta_min);
  lim.min_duration_s = fuzz_value(b, lim.min_duration_s);
  lim.max_duration_s = fuzz_value(b, lim.max_duration_s);
  lim.unit_tol = fuzz_value(b, lim.unit_tol);
  lim.max_rate = fuzz_value(b, lim.max_rate);
  lim.allow_via_point = (b.u8() & 1) == 0;

  // Boundary conditions: directions (near-antipodal and equal ends are likely from the
  // 16-bit components), rates perpendicular up to 1e-2 /s with a fuzzed scale, times.
  const double t0 = 1e10 * b.unit_interval() * std::ldexp(1.0, -static_cast<int>(b.u8() % 40));
  const double T = 1.0 + 5000.0 * (0.5 + 0.5 * b.unit_interval());
  bc.t0_s = fuzz_value(b, t0);
  bc.t1_s = fuzz_value(b, t0 + T);
  bc.q_B_t0 = fuzz::plausible_unit(b);
  const std::uint8_t shape = b.u8();
  if (shape < 64) {
    bc.q_B_t1 = -bc.q_B_t0;  // antipodal: x(t) through the origin unless the rates help
  } else if (shape < 96) {
    bc.q_B_t1 = bc.q_B_t0;
  } else {
    bc.q_B_t1 = fuzz::plausible_unit(b);
  }
  bc.q_B_dot_t0 = rate_perpendicular(b, bc.q_B_t0, 1e-2);
  bc.q_B_dot_t1 = rate_perpendicular(b, bc.q_B_t1, 1e-2);
  for (int i = 0; i < 3; ++i) bc.q_B_t0[i] = fuzz_value(b, bc.q_B_t0[i]);
  for (int i = 0; i < 3; ++i) bc.q_B_t1[i] = fuzz_value(b, bc.q_B_t1[i]);
  for (int i = 0; i < 3; ++i) bc.q_B_dot_t0[i] = fuzz_value(b, bc.q_B_dot_t0[i]);
  for (int i = 0; i < 3; ++i) bc.q_B_dot_t1[i] = fuzz_value(b, bc.q_B_dot_t1[i]);

  g_bc = bc;
  g_lim = lim;
  fuzz::g_describe = describe;
  ReorientationPlan plan;
  if (b.u8() & 1) {
    // A plan already built must be replaced (or cleared) by the next build.
    BoundaryConditions ok;
    ok.t1_s = 100.0;
    ok.q_B_t1 = Vec3::UnitY();
    FUZZ_CHECK(plan.build(ok, PlannerLimits{}) == Status::kOk);
  }
  const Status st = plan.build(bc, lim);
  FUZZ_CHECK(fuzz::documented(st));
  FUZZ_CHECK(listed(st));

  PlanPoint pp;
  if (st != Status::kOk && st != Status::kPlanRepaired) {
    FUZZ_CHECK(!plan.valid());
    const double ts[] = {bc.t0_s, bc.t1_s, 0.0, NAN, HUGE_VAL, -HUGE_VAL, b.raw_double()};
    for (double t : ts) {
      FUZZ_CHECK(plan.evaluate(t, pp) == Status::kNotInitialized);
    }
    return 0;
  }
  FUZZ_CHECK(plan.valid());
  FUZZ_CHECK(plan.segments() == (st == Status::kOk ? 1 : 2));
  FUZZ_CHECK(plan.t0_s() == bc.t0_s && plan.t1_s() == bc.t1_s);
  FUZZ_CHECK(plan.delta_min() >= lim.delta_min);

  // Any time, any bit pattern: a documented status.
  for (int k = 0; k < 4; ++k) {
    FUZZ_CHECK(fuzz::documented(plan.evaluate(b.raw_double(), pp)));
  }
  if (!limits_valid(lim)) {
    return 0;  // the controller never hands the planner such limits: safety only
  }

  const Vec3 q0 = bc.q_B_t0.normalized();
  const Vec3 q1 = bc.q_B_t1.normalized();
  const Vec3 qd0 = bc.q_B_dot_t0 - q0.dot(bc.q_B_dot_t0) * q0;
  const Vec3 qd1 = bc.q_B_dot_t1 - q1.dot(bc.q_B_dot_t1) * q1;
  const double span = bc.t1_s - bc.t0_s;
  const double R = bc.q_B_dot_t0.norm() + bc.q_B_dot_t1.norm() + 3.14159265358979323846 / span;
  const double tmax = std::max(std::fabs(bc.t0_s), std::fabs(bc.t1_s));
  const double u = std::nextafter(tmax, HUGE_VAL) - tmax;
  const double tol_q = 1e-9 + 1e-12 * R * span + 8.0 * R * u;
  const double tol_v = 1e-9 * (1.0 + R) + 2.0 * R * tol_q + 100.0 * (R / span) * u;

  auto check_point = [&](double t) {
    PlanPoint p;
    const Status e = plan.evaluate(t, p);
    if (e != Status::kOk) {
      std::fprintf(stderr, "evaluate(%.17g) = %s; plan delta_min %.17g at %.17g, %d segments\n", t,
                   to_string(e), plan.delta_min(), plan.t_delta_min_s(), plan.segments());
    }
    FUZZ_CHECK(e == Status::kOk);
    FUZZ_CHECK(finite_point(p));
    FUZZ_CHECK(std::fabs(p.qhat_B.norm() - 1.0) <= 1e-12);
    FUZZ_CHECK(p.delta >= lim.delta_min * (1.0 - 1e-9));
    // The reported minimum is exact: no point of the plan is below it (beyond rounding).
    FUZZ_CHECK(p.delta >= plan.delta_min() * (1.0 - 1e-9) - tol_q);
    return p;
  };
  const PlanPoint a = check_point(bc.t0_s);
  FUZZ_CHECK((a.qhat_B - q0).norm() <= tol_q);
  FUZZ_CHECK((a.qhat_B_dot - qd0).norm() <= tol_v);
  const PlanPoint z = check_point(bc.t1_s);
  FUZZ_CHECK((z.qhat_B - q1).norm() <= tol_q);
  FUZZ_CHECK((z.qhat_B_dot - qd1).norm() <= tol_v);
  for (int k = 0; k < 16; ++k) {
    const double f = 0.5 + 0.5 * b.unit_interval();
    (void)check_point(std::min(bc.t1_s, std::max(bc.t0_s, bc.t0_s + f * span)));
  }
  return 0;
}
