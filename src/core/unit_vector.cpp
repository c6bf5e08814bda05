// SPDX-License-Identifier: Apache-2.0
#include "acs/unit_vector.hpp"

#include <cmath>

#include "acs/quaternion.hpp"

namespace acs {

Vec3 perpendicular_part(const Vec3& a_unit, const Vec3& v) noexcept {
  return v - a_unit * a_unit.dot(v);
}

Vec3 any_perpendicular(const Vec3& a_unit) noexcept {
  Eigen::Index i = 0;
  a_unit.cwiseAbs().minCoeff(&i);
  return perpendicular_part(a_unit, Vec3::Unit(i)).normalized();
}

Status unit_vector_motion(const Vec3& xi, const Vec3& xi_dot, const Vec3& xi_ddot,
                          UnitVectorMotion& out) noexcept {
  if (!all_finite(xi, xi_dot, xi_ddot)) {
    return Status::kNonFinite;
  }
  return unit_vector_motion_of_finite(xi, xi.norm(), xi_dot, xi_ddot, out);
}

Status unit_vector_motion_of_finite(const Vec3& xi, double delta, const Vec3& xi_dot,
                                    const Vec3& xi_ddot, UnitVectorMotion& out) noexcept {
  if (!(delta >= kMinDirectionNorm)) {
    return Status::kZeroVector;
  }
  if (!std::isfinite(delta)) {
    return Status::kOutOfRange;  // ‖ξ‖ overflows (components beyond ~1e154)
  }
  const Vec3 q = xi / delta;
  const double delta_dot = q.dot(xi_dot);
  // (A1): q̇ = −q × (q × ξ̇/δ) = v − q (q·v), v = ξ̇/δ
  const Vec3 v = xi_dot / delta;
  const Vec3 q_dot = v - q * q.dot(v);
  // (A2), corrected: q̈ = −q × (q × a) − ‖q̇‖² q, a = ξ̈/δ − 2 δ̇/δ² ξ̇
  const Vec3 a = xi_ddot / delta - (2.0 * delta_dot / (delta * delta)) * xi_dot;
  const Vec3 q_ddot = (a - q * q.dot(a)) - q_dot.squaredNorm() * q;
  // q is finite once δ is; an overflow in q̇ propagates into q̈ through ‖q̇‖², so checking q̈
  // and δ̇ covers every output.
  if (!all_finite(q_ddot) || !std::isfinite(delta_dot)) {
    return Status::kOutOfRange;  // finite inputs whose products overflow
  }
  out.q = q;
  out.q_dot = q_dot;
  out.q_ddot = q_ddot;
  out.delta = delta;
  out.delta_dot = delta_dot;
  return Status::kOk;
}

}  // namespace acs
