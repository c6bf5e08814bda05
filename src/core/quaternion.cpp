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

// x·0 is 0 for every finite x and NaN for ±Inf and NaN: one multiply and compare a component.
bool all_finite(const Vec3& v) noexcept { return ((v.array() * 0.0) == 0.0).all(); }

bool all_finite(const Quat& q) noexcept { return ((q.coeffs().array() * 0.0) == 0.0).all(); }

bool all_finite(const Mat3& m) noexcept {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (!std::isfinite(m(i, j))) {
        return false;
      }
    }
  }
  return true;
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

}  // namespace acs
