// SPDX-License-Identifier: Apache-2.0
// Theorem 1: uniaxial stabilization, μ_B = −K1 e − K2 q̇_B with e = q_B − e_B (34)–(38).
#pragma once

#include "acs/types.hpp"

namespace acs {

// Diagonal gains K1 = diag(k1) (1/s²), K2 = diag(k2) (1/s); every element > 0.
struct PdGains {
  Vec3 k1 = Vec3::Constant(4e-4);
  Vec3 k2 = Vec3::Constant(4e-2);
};

// (34): μ_B for the constant body axis e_B (unit). q_B_dot is (36).
Vec3 stabilization_mu(const Vec3& q_B, const Vec3& q_B_dot, const Vec3& e_B,
                      const PdGains& gains) noexcept;

// Theorem 2's tracking law (83): μ_B = −K1 (q_B − q̂_B) − K2 (q̇_B − dq̂_B/dt) + û.
Vec3 tracking_mu(const Vec3& q_B, const Vec3& q_B_dot, const Vec3& qhat_B,
                 const Vec3& qhat_B_dot, const Vec3& uhat_B, const PdGains& gains) noexcept;

}  // namespace acs
