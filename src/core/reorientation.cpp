#include "acs/reorientation.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "acs/quaternion.hpp"
#include "acs/unit_vector.hpp"

namespace acs {

namespace {

constexpr int kCoarseSamples = 128;    // samples of ‖x‖ per segment before refinement
constexpr int kRefineIterations = 60;  // golden-section steps (bracket shrinks by 0.618^60)

double clamp(double v, double lo, double hi) noexcept { return v < lo ? lo : (v > hi ? hi : v); }

// Unit vector perpendicular to a (unit): the axis least aligned with a, made perpendicular.
// Validates a boundary direction and its rate; removes a small radial rate component.
Status check_boundary(Vec3& q, Vec3& q_dot, const PlannerLimits& lim) noexcept {
  if (!all_finite(q_dot)) {
    return Status::kNonFinite;
  }
  const Status st = normalize_checked(q, lim.unit_tol);
  if (st != Status::kOk) {
    return st;
  }
  const double rate = q_dot.norm();
  if (!(rate <= lim.max_rate)) {
    return Status::kOutOfRange;
  }
  // A unit vector's rate is perpendicular to it; accept a rounding-size radial part only.
  const double radial = q.dot(q_dot);
  if (std::fabs(radial) > 1e-6 * rate + 1e-12) {
    return Status::kOutOfRange;
  }
  q_dot -= radial * q;
  return Status::kOk;
}

}  // namespace

CubicSegment CubicSegment::fit(double t0_s, double duration_s, const Vec3& x0,
                               const Vec3& x0_dot, const Vec3& x1, const Vec3& x1_dot) noexcept {
  CubicSegment c;
  const double T = duration_s;
  c.t0_s = t0_s;
  c.duration_s = T;
  c.x0 = x0;
  c.x0_dot = x0_dot;
  const Vec3 y1 = x1 - x0 - x0_dot * T;                        // (70)
  const Vec3 y2 = x1_dot - x0_dot;                             // (71)
  c.c1 = (6.0 / (T * T)) * y2 - (12.0 / (T * T * T)) * y1;     // (68)
  c.c2 = c.c1 * (T / 2.0) - y2 / T;                            // (69)
  return c;
}

void CubicSegment::evaluate(double t_s, Vec3& x, Vec3& x_dot, Vec3& tau) const noexcept {
  const double s = clamp(t_s - t0_s, 0.0, duration_s);
  tau = c1 * s - c2;                                                  // (67)
  x_dot = x0_dot + c1 * (s * s / 2.0) - c2 * s;                       // (72)
  x = x0 + x0_dot * s + c1 * (s * s * s / 6.0) - c2 * (s * s / 2.0);  // (73), corrected /6
}

void CubicSegment::min_norm(double& delta_min, double& t_at_min_s,
                            double certify_below) const noexcept {
  Vec3 x;
  Vec3 xd;
  Vec3 tau;
  bool finite = true;
  auto norm_at = [&](double s) {
    evaluate(t0_s + s, x, xd, tau);
    const double n = x.norm();
    finite = finite && std::isfinite(n);
    return n;
  };
  constexpr double kInvPhi = 0.6180339887498949;
  // Golden-section search of [lo, hi] (‖x‖ is smooth); lowers best_val / s_min.
  auto refine = [&](double lo, double hi, double& best_val, double& s_min) {
    double a = hi - kInvPhi * (hi - lo);
    double b = lo + kInvPhi * (hi - lo);
    double fa = norm_at(a);
    double fb = norm_at(b);
    for (int k = 0; k < kRefineIterations; ++k) {
      if (fa < fb) {
        hi = b;
        b = a;
        fb = fa;
        a = hi - kInvPhi * (hi - lo);
        fa = norm_at(a);
      } else {
        lo = a;
        a = b;
        fa = fb;
        b = lo + kInvPhi * (hi - lo);
        fb = norm_at(b);
      }
    }
    if (fa < best_val) {
      best_val = fa;
      s_min = a;
    }
    if (fb < best_val) {
      best_val = fb;
      s_min = b;
    }
  };
  std::array<double, kCoarseSamples + 1> f{};
  int best = 0;
  const double h = duration_s / kCoarseSamples;
  for (int i = 0; i <= kCoarseSamples; ++i) {
    f[static_cast<std::size_t>(i)] = norm_at(h * i);
    if (f[static_cast<std::size_t>(i)] < f[static_cast<std::size_t>(best)]) {
      best = i;
    }
  }
  double best_val = f[static_cast<std::size_t>(best)];
  double s_min = h * best;
  // Refinement in the bracket around the best sample.
  refine(h * (best > 0 ? best - 1 : 0), h * (best < kCoarseSamples ? best + 1 : kCoarseSamples),
         best_val, s_min);
  // A dip narrower than the sample spacing can hide between two samples (x far from the
  // origin at both, near it in between: large rates or long manoeuvres). ‖x‖ changes at most
  // V = ‖ẋ0‖ + ‖c1‖ T²/2 + ‖c2‖ T per second, so an interval whose samples are both at least
  // certify_below + V h/2 cannot go below certify_below; any other interval is searched too.
  const double T = duration_s;
  const double V = x0_dot.norm() + c1.norm() * (T * T / 2.0) + c2.norm() * T;
  for (int i = 0; i < kCoarseSamples; ++i) {
    const double lower = std::fmin(f[static_cast<std::size_t>(i)],
                                   f[static_cast<std::size_t>(i + 1)]) - V * h / 2.0;
    if (lower < certify_below && std::abs(i - best) > 1) {
      refine(h * i, h * (i + 1), best_val, s_min);
    }
  }
  // An overflow anywhere (huge durations or rates) makes the segment unusable: NaN, which no
  // limit accepts.
  delta_min = finite ? best_val : std::numeric_limits<double>::quiet_NaN();
  t_at_min_s = t0_s + s_min;
}

void ReorientationPlan::measure_delta(double certify_below) noexcept {
  delta_min_ = 1e300;
  for (std::uint8_t i = 0; i < n_segments_; ++i) {
    double d = 0.0;
    double t = 0.0;
    seg_[i].min_norm(d, t, certify_below);
    if (std::isnan(d)) {
      delta_min_ = d;  // a segment that overflows: the plan is unusable
      t_delta_min_s_ = t;
      return;
    }
    if (d < delta_min_) {
      delta_min_ = d;
      t_delta_min_s_ = t;
    }
  }
}

Status ReorientationPlan::build(const BoundaryConditions& bc_in,
                                const PlannerLimits& lim) noexcept {
  n_segments_ = 0;
  BoundaryConditions bc = bc_in;
  if (!std::isfinite(bc.t0_s) || !std::isfinite(bc.t1_s)) {
    return Status::kNonFinite;
  }
  const double T = bc.t1_s - bc.t0_s;
  if (!(T >= lim.min_duration_s) || !(T <= lim.max_duration_s)) {
    return Status::kBadTimeSpan;
  }
  Status st = check_boundary(bc.q_B_t0, bc.q_B_dot_t0, lim);
  if (st != Status::kOk) {
    return st;
  }
  st = check_boundary(bc.q_B_t1, bc.q_B_dot_t1, lim);
  if (st != Status::kOk) {
    return st;
  }
  bc_ = bc;

  // q̂ = x/‖x‖ is undefined near the origin (unit_vector_motion refuses ‖x‖ < 1e-12): a
  // smaller delta_min is raised to kMinPlanDelta, so that an accepted plan can be evaluated
  // everywhere (a NaN limit stays NaN: every plan is refused, as before).
  const double delta_limit = lim.delta_min < kMinPlanDelta ? kMinPlanDelta : lim.delta_min;
  seg_[0] = CubicSegment::fit(bc.t0_s, T, bc.q_B_t0, bc.q_B_dot_t0, bc.q_B_t1, bc.q_B_dot_t1);
  n_segments_ = 1;
  measure_delta(delta_limit);
  if (std::isnan(delta_min_)) {
    n_segments_ = 0;
    return Status::kOutOfRange;  // x(t) overflows: T or the rates far beyond any manoeuvre
  }
  if (delta_min_ >= delta_limit) {
    return Status::kOk;
  }
  if (!lim.allow_via_point) {
    n_segments_ = 0;
    return Status::kPlanSingular;
  }

  // Repair: one via point at mid-time on a great circle from q0 to q1, moving at the mean
  // great-circle rate. For (near-)antipodal ends the circle is chosen by the initial rate, or
  // by a fixed perpendicular axis when the vector starts at rest.
  const Vec3& q0 = bc.q_B_t0;
  const Vec3& q1 = bc.q_B_t1;
  const Vec3 mid = q0 + q1;
  Vec3 q_via;
  if (mid.norm() > 0.2) {
    q_via = mid.normalized();
  } else {
    Vec3 n = perpendicular_part(q0, bc.q_B_dot_t0);
    if (n.norm() < 1e-9) {
      n = perpendicular_part(q0, -bc.q_B_dot_t1);
    }
    q_via = n.norm() < 1e-9 ? any_perpendicular(q0) : n.normalized();
  }
  Vec3 along = perpendicular_part(q_via, q1 - q0);
  if (along.norm() < 1e-12) {
    along = any_perpendicular(q_via);
  }
  const double arc = angle_between(q0, q1);
  const Vec3 q_via_dot = along.normalized() * (arc / T);
  const double t_via = bc.t0_s + 0.5 * T;
  seg_[0] = CubicSegment::fit(bc.t0_s, 0.5 * T, q0, bc.q_B_dot_t0, q_via, q_via_dot);
  seg_[1] = CubicSegment::fit(t_via, 0.5 * T, q_via, q_via_dot, q1, bc.q_B_dot_t1);
  n_segments_ = 2;
  measure_delta(delta_limit);
  if (std::isnan(delta_min_)) {
    n_segments_ = 0;
    return Status::kOutOfRange;
  }
  if (delta_min_ >= delta_limit) {
    return Status::kPlanRepaired;
  }
  n_segments_ = 0;
  return Status::kPlanSingular;
}

Status ReorientationPlan::evaluate(double t_s, PlanPoint& out) const noexcept {
  if (n_segments_ == 0 || !std::isfinite(t_s)) {
    return n_segments_ == 0 ? Status::kNotInitialized : Status::kNonFinite;
  }
  const CubicSegment& s = (n_segments_ > 1 && t_s >= seg_[1].t0_s) ? seg_[1] : seg_[0];
  s.evaluate(t_s, out.x, out.x_dot, out.tau);
  // (64)–(66) are (A1)–(A2) applied to x: q̂ = x/δ, dq̂/dt, û = d²q̂/dt².
  UnitVectorMotion m;
  const Status st = unit_vector_motion(out.x, out.x_dot, out.tau, m);
  if (st != Status::kOk) {
    return st;
  }
  out.qhat_B = m.q;
  out.qhat_B_dot = m.q_dot;
  out.uhat_B = m.q_ddot;
  out.delta = m.delta;
  return Status::kOk;
}

}  // namespace acs
