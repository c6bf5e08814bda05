// SPDX-License-Identifier: Apache-2.0
// Derivatives of a normalized vector q = ξ/‖ξ‖ (Appendix, eqs. A1 and A2, with the A2 misprint
// corrected: the last term is −‖q̇‖² q).
#pragma once

#include "acs/status.hpp"
#include "acs/types.hpp"

namespace acs {

struct UnitVectorMotion {
  Vec3 q = Vec3::UnitX();       // ξ/δ
  Vec3 q_dot = Vec3::Zero();    // (A1)   1/s
  Vec3 q_ddot = Vec3::Zero();   // (A2)   1/s^2
  double delta = 1.0;           // δ = ‖ξ‖
  double delta_dot = 0.0;       // δ̇ = qᵀ ξ̇
};

// Minimum ‖ξ‖ for which a direction is defined; below it kZeroVector is returned and out is
// left unchanged. Callers with physical units choose their own larger threshold.
inline constexpr double kMinDirectionNorm = 1e-12;

// q, q̇, q̈ of q = ξ/‖ξ‖ from ξ, ξ̇, ξ̈ (any consistent units). kNonFinite for a NaN/Inf
// input, kZeroVector for ‖ξ‖ below kMinDirectionNorm, kOutOfRange where finite inputs
// overflow (‖ξ‖ or a product not finite); out is left unchanged on every error.
Status unit_vector_motion(const Vec3& xi, const Vec3& xi_dot, const Vec3& xi_ddot,
                          UnitVectorMotion& out) noexcept;

// The same for inputs known to be finite, with δ = ‖ξ‖ already computed (xi.norm()) by the
// caller: the same results and statuses without the input check and the second norm.
Status unit_vector_motion_of_finite(const Vec3& xi, double delta, const Vec3& xi_dot,
                                    const Vec3& xi_ddot, UnitVectorMotion& out) noexcept;

// −a×(a×v) = (I − a aᵀ) v: the part of v perpendicular to the unit vector a.
Vec3 perpendicular_part(const Vec3& a_unit, const Vec3& v) noexcept;

// A unit vector perpendicular to the unit vector a: the basis axis least aligned with a, with
// its component along a removed. Deterministic.
Vec3 any_perpendicular(const Vec3& a_unit) noexcept;

}  // namespace acs
