// SPDX-License-Identifier: Apache-2.0
#include "acs/reorientation.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "acs/quaternion.hpp"
#include "acs/unit_vector.hpp"

namespace acs {

namespace {

// Steps of the safeguarded Newton iteration per root (each one at least halves the bracket
// when Newton would not: the bracket, at most [0, 1], is below 2^-64 after them).
constexpr int kRootIterations = 64;
// The iteration stops at a step below this in u = s/T: 1e-15 T is far below any time the
// controller resolves (1e-10 s for a day-long manoeuvre), and ‖x‖ is stationary at the root.
constexpr double kRootTolerance = 1e-15;

// A polynomial in u of degree at most 6: c[k] is the coefficient of u^k.
using Poly = std::array<double, 7>;

// Value and derivative of the polynomial c of degree n at u (Horner).
void horner(const Poly& c, int n, double u, double& f, double& df) noexcept {
  f = c[static_cast<std::size_t>(n)];
  df = 0.0;
  for (int k = n - 1; k >= 0; --k) {
    df = df * u + f;
    f = f * u + c[static_cast<std::size_t>(k)];
  }
}

double value(const Poly& c, int n, double u) noexcept {
  double f = c[static_cast<std::size_t>(n)];
  for (int k = n - 1; k >= 0; --k) {
    f = f * u + c[static_cast<std::size_t>(k)];
  }
  return f;
}

// The root of c (degree n) in [lo, hi], where c is monotonic and changes sign (f_lo = c(lo),
// f_hi = c(hi), of opposite signs): Newton's iteration kept inside the bracket, a bisection
// whenever Newton would leave it or converge slower than halving (at most kRootIterations).
double bracketed_root(const Poly& c, int n, double lo, double hi, double f_lo,
                      double f_hi) noexcept {
  // Start at the secant's zero (inside the bracket: the values have opposite signs).
  double x = lo + (hi - lo) * (f_lo / (f_lo - f_hi));
  if (!(x > lo && x < hi)) {
    x = 0.5 * (lo + hi);
  }
  if (f_lo > 0.0) {  // orient: c(lo) < 0 < c(hi)
    const double t = lo;
    lo = hi;
    hi = t;
  }
  double step_before = std::fabs(hi - lo);
  double step = step_before;
  double f = 0.0;
  double df = 0.0;
  horner(c, n, x, f, df);
  for (int it = 0; it < kRootIterations && f != 0.0; ++it) {
    const bool newton_leaves = ((x - hi) * df - f) * ((x - lo) * df - f) >= 0.0;
    if (newton_leaves || !(std::fabs(2.0 * f) <= std::fabs(step_before * df))) {
      step_before = step;
      step = 0.5 * (hi - lo);
      x = lo + step;
    } else {
      step_before = step;
      step = f / df;
      x -= step;
    }
    if (!(std::fabs(step) > kRootTolerance)) {
      break;  // converged (a NaN ends here too)
    }
    horner(c, n, x, f, df);
    if (f < 0.0) {
      lo = x;
    } else {
      hi = x;
    }
  }
  return x;
}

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

void CubicSegment::min_norm(double& delta_min, double& t_at_min_s) const noexcept {
  // In u = s/T ∈ [0, 1], x = a0 + a1 u + a2 u² + a3 u³ (73), so P(u) = ‖x‖² has degree 6 and
  // its minimum over [0, 1] is at an end or at a root of P' where P' changes sign. The roots
  // are isolated by the derivatives: between consecutive sign changes of P^(k+1), P^(k) is
  // monotonic and has at most one root, which a bracketed Newton iteration finds; from P^(5)
  // (linear) down to P' that is at most 1 + 2 + 3 + 4 + 5 roots, no sampling. ‖x‖ itself is
  // then evaluated at the ends, at the roots of P' and at those of P'' (a pair of roots of P'
  // too close to be told apart lies beside one of P'').
  const double T = duration_s;
  const Vec3 a0 = x0;
  const Vec3 a1 = x0_dot * T;
  const Vec3 a2 = c2 * (-(T * T / 2.0));
  const Vec3 a3 = c1 * (T * T * T / 6.0);
  std::array<Poly, 6> d{};  // d[k] = P^(k), degree 6 − k
  d[0] = Poly{a0.dot(a0),
              2.0 * a0.dot(a1),
              2.0 * a0.dot(a2) + a1.dot(a1),
              2.0 * (a0.dot(a3) + a1.dot(a2)),
              2.0 * a1.dot(a3) + a2.dot(a2),
              2.0 * a2.dot(a3),
              a3.dot(a3)};
  double magnitude = 0.0;
  for (const double c : d[0]) {
    magnitude += std::fabs(c);
  }
  // Σ|P_k| bounds ‖x‖² over [0, 1]: finite, so ‖x‖ is finite everywhere on the segment.
  if (!std::isfinite(magnitude) || !all_finite(a1, a2, a3)) {
    delta_min = std::numeric_limits<double>::quiet_NaN();
    t_at_min_s = t0_s;
    return;
  }
  for (std::size_t k = 1; k < d.size(); ++k) {
    for (std::size_t j = 0; j + k <= 6; ++j) {
      d[k][j] = static_cast<double>(j + 1) * d[k - 1][j + 1];
    }
  }
  // pts: 0, the sign changes of the derivative below the current level, 1 (ascending).
  std::array<double, 8> pts{0.0, 1.0};
  int n_pts = 2;
  std::array<double, 8> pts2{};  // those of P'' (the level k = 2), kept as candidates
  int n_pts2 = 0;
  for (int k = 5; k >= 1; --k) {
    const Poly& q = d[static_cast<std::size_t>(k)];
    const int deg = 6 - k;
    std::array<double, 8> next{0.0};
    int n_next = 1;
    double f_a = value(q, deg, pts[0]);
    for (int i = 0; i + 1 < n_pts; ++i) {
      const double a = pts[static_cast<std::size_t>(i)];
      const double b = pts[static_cast<std::size_t>(i + 1)];
      const double f_b = value(q, deg, b);
      if ((f_a < 0.0 && f_b > 0.0) || (f_a > 0.0 && f_b < 0.0)) {
        next[static_cast<std::size_t>(n_next++)] = bracketed_root(q, deg, a, b, f_a, f_b);
      }
      f_a = f_b;
    }
    next[static_cast<std::size_t>(n_next++)] = 1.0;
    if (k == 2) {
      pts2 = next;
      n_pts2 = n_next;
    }
    pts = next;
    n_pts = n_next;
  }
  double best = std::numeric_limits<double>::infinity();
  double s_best = 0.0;
  bool finite = true;
  auto consider = [&](double u) {
    const double s = T * u;
    // (73) as evaluate() computes it, at the segment's own time s (no rounding of t0 + s).
    const Vec3 x = x0 + x0_dot * s + c1 * (s * s * s / 6.0) - c2 * (s * s / 2.0);
    const double n = x.norm();
    finite = finite && std::isfinite(n);
    if (n < best) {
      best = n;
      s_best = s;
    }
  };
  for (int i = 0; i < n_pts; ++i) {
    consider(pts[static_cast<std::size_t>(i)]);
  }
  for (int i = 1; i + 1 < n_pts2; ++i) {
    consider(pts2[static_cast<std::size_t>(i)]);
  }
  delta_min = finite ? best : std::numeric_limits<double>::quiet_NaN();
  t_at_min_s = t0_s + s_best;
}

double CubicSegment::rounding_bound() const noexcept {
  // evaluate() sums four terms, each at most ‖a_i‖ on the segment (the products a few
  // roundings each): its x is within 8 ε Σ‖a_i‖ of the cubic's, and ‖x‖ within 16 ε Σ‖a_i‖.
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const double T = duration_s;
  return 16.0 * kEps *
         (x0.norm() + x0_dot.norm() * T + c2.norm() * (T * T / 2.0) +
          c1.norm() * (T * T * T / 6.0));
}

bool ReorientationPlan::measure_delta(double delta_limit) noexcept {
  delta_min_ = 1e300;
  double rounding = 0.0;
  for (std::uint8_t i = 0; i < n_segments_; ++i) {
    double d = 0.0;
    double t = 0.0;
    seg_[i].min_norm(d, t);
    const double r = seg_[i].rounding_bound();
    if (std::isnan(d) || !std::isfinite(r) || r >= delta_limit) {  // (a NaN limit: below)
      // A segment that overflows, or whose ‖x‖ is not even known to within the limit (its
      // terms so large that their rounding reaches it): the plan is unusable.
      delta_min_ = std::numeric_limits<double>::quiet_NaN();
      t_delta_min_s_ = t;
      return false;
    }
    rounding = std::fmax(rounding, r);
    if (d < delta_min_) {
      delta_min_ = d;
      t_delta_min_s_ = t;
    }
  }
  // The minimum and any later evaluate() are each within `rounding` of the exact cubic's.
  return delta_min_ - 2.0 * rounding >= delta_limit;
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
  bool clear = measure_delta(delta_limit);
  if (std::isnan(delta_min_)) {
    n_segments_ = 0;
    return Status::kOutOfRange;  // x(t) overflows or drowns in rounding: T or the rates far
                                 // beyond any manoeuvre
  }
  if (clear) {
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
  clear = measure_delta(delta_limit);
  if (std::isnan(delta_min_)) {
    n_segments_ = 0;
    return Status::kOutOfRange;
  }
  if (clear) {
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
