#include "acs/quaternion.hpp"

#include <cmath>

namespace acs {

Quat hamilton(const Quat& a, const Quat& b) noexcept {
  // (a0 + a)(b0 + b) = a0 b0 − a·b + a0 b + b0 a + a × b
  const double a0 = a.w();
  const double b0 = b.w();
  const Vec3 av(a.x(), a.y(), a.z());
  const Vec3 bv(b.x(), b.y(), b.z());
  const Vec3 v = a0 * bv + b0 * av + av.cross(bv);
  return Quat(a0 * b0 - av.dot(bv), v.x(), v.y(), v.z());
}

Vec3 to_body(const Quat& lambda_RB, const Vec3& v_R) noexcept {
  // Λ̃ ∘ v ∘ Λ: Eigen's conjugate() * v computes exactly that product for a unit quaternion.
  return lambda_RB.conjugate() * v_R;
}

Mat3 body_from_ref_matrix(const Quat& lambda_RB) noexcept {
  return lambda_RB.conjugate().toRotationMatrix();
}

Vec3 to_ref(const Quat& lambda_RB, const Vec3& v_B) noexcept { return lambda_RB * v_B; }

Quat compose(const Quat& lambda_AB, const Quat& lambda_BC) noexcept {
  return hamilton(lambda_AB, lambda_BC);
}

Quat kinematics_rate(const Quat& lambda_RB, const Vec3& omega_BR_B) noexcept {
  const Quat w(0.0, omega_BR_B.x(), omega_BR_B.y(), omega_BR_B.z());
  const Quat d = hamilton(lambda_RB, w);
  return Quat(0.5 * d.w(), 0.5 * d.x(), 0.5 * d.y(), 0.5 * d.z());
}

Quat about_z(double theta_rad) noexcept {
  const double h = 0.5 * theta_rad;
  return Quat(std::cos(h), 0.0, 0.0, std::sin(h));
}

// x·0 is ±0 for every finite x and NaN for ±Inf and NaN, so the sum of the products is ±0
// exactly when every component is finite: multiplies, adds and one compare, no branch per
// component (the step calls this a dozen times).
bool all_finite(const Vec3& v) noexcept {
  return v.x() * 0.0 + v.y() * 0.0 + v.z() * 0.0 == 0.0;
}

bool all_finite(const Quat& q) noexcept {
  return (q.w() * 0.0 + q.x() * 0.0) + (q.y() * 0.0 + q.z() * 0.0) == 0.0;
}

bool all_finite(const Mat3& m) noexcept {
  return all_finite(Vec3(m.col(0)), Vec3(m.col(1)), Vec3(m.col(2)));
}

bool all_finite(const Vec3& a, const Vec3& b) noexcept {
  return (a.x() * 0.0 + b.x() * 0.0) + (a.y() * 0.0 + b.y() * 0.0) + (a.z() * 0.0 + b.z() * 0.0) ==
         0.0;
}

bool all_finite(const Vec3& a, const Vec3& b, const Vec3& c) noexcept {
  return ((a.x() * 0.0 + b.x() * 0.0) + c.x() * 0.0) + ((a.y() * 0.0 + b.y() * 0.0) + c.y() * 0.0) +
             ((a.z() * 0.0 + b.z() * 0.0) + c.z() * 0.0) ==
         0.0;
}

Status normalize_checked(Quat& lambda, double renorm_tol) noexcept {
  if (!all_finite(lambda)) {
    return Status::kNonFinite;
  }
  const double n = lambda.norm();
  if (!(std::fabs(n - 1.0) <= renorm_tol)) {
    return Status::kNotUnit;
  }
  lambda.coeffs() /= n;
  return Status::kOk;
}

Status normalize_checked(Vec3& v, double renorm_tol) noexcept {
  if (!all_finite(v)) {
    return Status::kNonFinite;
  }
  const double n = v.norm();
  if (n < 1e-12) {
    return Status::kZeroVector;
  }
  if (!(std::fabs(n - 1.0) <= renorm_tol)) {
    return Status::kNotUnit;
  }
  v /= n;
  return Status::kOk;
}

double angle_between(const Vec3& a_unit, const Vec3& b_unit) noexcept {
  // atan2 of |a×b| and a·b is accurate near 0 and π, where acos loses digits.
  const double s = a_unit.cross(b_unit).norm();
  const double c = a_unit.dot(b_unit);
  if (!std::isfinite(s) || !std::isfinite(c)) {
    return 3.14159265358979323846;  // undefined: report the worst case, never "aligned"
  }
  return std::atan2(s, c);
}

int angle_side(const Vec3& a_unit, const Vec3& b_unit, double threshold_rad) noexcept {
  // With s = ‖a×b‖ and c = a·b (as angle_between), β = π − angle is compared with
  // x = π − threshold (angle > threshold ⇔ β < x) through bounds lo ≤ β ≤ hi from atan's
  // alternating series on [0, 1]: r − r³/3 ≤ atan r ≤ r − r³/3 + r⁵/5 for 0 ≤ r ≤ 1 (odd
  // in r), within r⁵/5 of each other: 1e-6 rad for a 5° cone.
  //   c < 0, s ≤ −c (angle ≥ 135°):  β = atan t,        t = s/(−c) ∈ [0, 1];
  //   s ≥ |c|     (45° … 135°):      β = π/2 + atan r,  r = c/s ∈ [−1, 1];
  //   c > s       (angle < 45°):     β > 3π/4.
  // The margin is far above the rounding of s, c, the atan2 and π − threshold.
  constexpr double kPi = 3.14159265358979323846;
  constexpr double kMargin = 1e-12;
  const double s = a_unit.cross(b_unit).norm();
  const double c = a_unit.dot(b_unit);
  if (!(s * 0.0 + c * 0.0 == 0.0)) {
    return 0;  // not finite: angle_between() says π
  }
  const double x = kPi - threshold_rad;  // a NaN threshold answers 0 below
  double lo = 0.75 * kPi;
  double hi = kPi;
  if (c < 0.0 && s <= -c) {
    const double t = s / -c;
    const double t2 = t * t;
    lo = t - t * t2 / 3.0;
    hi = lo + t * t2 * t2 / 5.0;
  } else if (x + kMargin < 0.25 * kPi) {
    return -1;  // angle below 135°, β above π/4: far from a threshold near π (the usual case)
  } else if (s >= std::fabs(c)) {
    const double r = c / s;  // s > 0 here
    const double r2 = r * r;
    const double p3 = r - r * r2 / 3.0;
    const double p5 = p3 + r * r2 * r2 / 5.0;
    lo = 0.5 * kPi + std::fmin(p3, p5);
    hi = 0.5 * kPi + std::fmax(p3, p5);
  }
  if (hi + kMargin < x) {
    return 1;
  }
  return lo > x + kMargin ? -1 : 0;
}

}  // namespace acs
