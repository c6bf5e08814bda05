// SPDX-License-Identifier: Apache-2.0
// Actuator limits and the optional spin damping about the pointed axis.
#pragma once

#include "acs/types.hpp"
#include "acs/vector_model.hpp"

namespace acs {

// Scales the whole torque vector by one factor so that every |M_i| <= limit_B[i]: the
// direction is kept. A non-finite torque becomes zero. `saturated` says whether it acted.
Vec3 saturate_direction_preserving(const Vec3& torque_B, const Vec3& limit_B,
                                   bool& saturated) noexcept;

// Relative angular acceleration that damps the spin about the pointed axis. The spin damped
// is the INERTIAL one, s = q_Bᵀ ω_B^BI (what the gyros measure and what carries angular
// momentum; it does not depend on the reference frame R the guidance uses — the paper's (31)
// leaves the component along q_B free, and with R = G the residual spin is then +4.87e-5
// rad/s at the end of Example 1, with R = I −4.56e-5: docs/errata.md, "Spin about q_B").
// With ω̇_B^BR = ω̇(μ) + a q_B, ω̇(μ) ⊥ q_B from (31), and ω̇_B^BI = ω̇_B^BR + ω_B^RI × ω_B^BR
// + Λ̃_RB ∘ ω̇_R^RI ∘ Λ_RB (25):
//   ṡ = q̇_Bᵀ ω_B^BI + a + q_Bᵀ (ω_B^RI × ω_B^BR + Λ̃_RB ∘ ω̇_R^RI ∘ Λ_RB),
// so the returned a q_B with
//   a = −k s − q̇_Bᵀ ω_B^BI − q_Bᵀ (ω_B^RI × ω_B^BR + Λ̃_RB ∘ ω̇_R^RI ∘ Λ_RB)
// gives ṡ = −k s (for R = I and a fixed target: a = −k s). Parallel to q_B, so ω̇_add × q_B = 0
// and q̈_B is unchanged. gain_per_s = 0 turns it off (zero: the paper's law).
Vec3 spin_damping_acceleration(const VectorState& s, const Vec3& omega_BI_B,
                               double gain_per_s) noexcept;

}  // namespace acs
