// Actuator limits and the optional spin damping about the pointed axis.
#pragma once

#include "acs/types.hpp"

namespace acs {

// Scales the whole torque vector by one factor so that every |M_i| <= limit_B[i]: the
// direction is kept. A non-finite torque becomes zero. `saturated` says whether it acted.
Vec3 saturate_direction_preserving(const Vec3& torque_B, const Vec3& limit_B,
                                   bool& saturated) noexcept;

// Relative angular acceleration that damps the spin about the pointed axis:
//   ω̇_add = −k (q_Bᵀ ω_B^BR) q_B   (1/s², parallel to q_B, so ω̇_add × q_B = 0 and q̈_B is
// unchanged). gain_per_s = 0 turns it off.
Vec3 spin_damping_acceleration(const Vec3& q_B, const Vec3& omega_BR_B,
                               double gain_per_s) noexcept;

}  // namespace acs
