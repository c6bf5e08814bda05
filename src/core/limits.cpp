// SPDX-License-Identifier: Apache-2.0
#include "acs/limits.hpp"

#include <cmath>

#include "acs/quaternion.hpp"

namespace acs {

Vec3 saturate_direction_preserving(const Vec3& torque_B, const Vec3& limit_B,
                                   bool& saturated) noexcept {
  saturated = false;
  if (!all_finite(torque_B)) {
    saturated = true;
    return Vec3::Zero();
  }
  double scale = 1.0;
  for (int i = 0; i < 3; ++i) {
    const double m = std::fabs(torque_B[i]);
    if (m > limit_B[i]) {
      const double s = limit_B[i] / m;
      if (s < scale) {
        scale = s;
      }
    }
  }
  if (scale < 1.0) {
    saturated = true;
    Vec3 out = torque_B * scale;
    // Rounding of the product may leave a component a hair above its limit.
    for (int i = 0; i < 3; ++i) {
      if (out[i] > limit_B[i]) {
        out[i] = limit_B[i];
      } else if (out[i] < -limit_B[i]) {
        out[i] = -limit_B[i];
      }
    }
    return out;
  }
  return torque_B;
}

Vec3 spin_damping_acceleration(const VectorState& s, const Vec3& omega_BI_B,
                               double gain_per_s) noexcept {
  if (!(gain_per_s > 0.0)) {
    return Vec3::Zero();
  }
  // ṡ = −k s for the inertial spin s = q_Bᵀ ω_B^BI (limits.hpp): the damping term and the
  // frame's coupling into s (zero for an inertial target).
  const double spin = s.q_B.dot(omega_BI_B);
  const double a = -gain_per_s * spin - s.q_B_dot.dot(omega_BI_B) -
                   s.q_B.dot(s.omega_RI_B.cross(s.omega_BR_B) + s.omega_RI_dot_B);
  return a * s.q_B;
}

}  // namespace acs
