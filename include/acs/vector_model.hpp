// SPDX-License-Identifier: Apache-2.0
// The dynamic model of vector motion (eqs. 13–33).
//
// A unit vector q seen in the body frame B obeys q̈_B = u − ‖q̇_B‖² q_B (13) with
// u = −q_B×(q_B×μ_B) (14), i.e. q̈_B = μ_B up to a component along q_B (19). The real control
// torque that produces a chosen μ_B is M_u(μ_B) (33); the inverse map u(M_u) is (30).
//
// The reference frame R rotates relative to inertial space at a known ω_R^RI(t) with
// derivative ω̇_R^RI(t); the vector is known in R with its first two derivatives.
#pragma once

#include "acs/status.hpp"
#include "acs/types.hpp"

namespace acs {

// Motion of the reference frame R relative to the inertial frame I, in R axes.
struct ReferenceFrameMotion {
  Vec3 omega_RI_R = Vec3::Zero();      // rad/s
  Vec3 omega_RI_R_dot = Vec3::Zero();  // rad/s^2
};

// The target vector q in R axes with its derivatives (taken in R).
struct TargetInRef {
  Vec3 q_R = Vec3::UnitX();        // unit
  Vec3 q_R_dot = Vec3::Zero();     // 1/s
  Vec3 q_R_ddot = Vec3::Zero();    // 1/s^2
};

// Everything eqs. (20)–(24) give at one instant, in B axes.
struct VectorState {
  Vec3 q_B = Vec3::UnitX();                 // Λ̃_RB ∘ q_R ∘ Λ_RB
  Vec3 q_B_dot = Vec3::Zero();              // (20)
  Vec3 q_tilde_dot_B = Vec3::Zero();        // (21): Λ̃_RB ∘ q̇_R ∘ Λ_RB
  Vec3 q_tilde_ddot_B = Vec3::Zero();       // (24): Λ̃_RB ∘ q̈_R ∘ Λ_RB
  Vec3 p_B = Vec3::Zero();                  // (23)
  Vec3 omega_BR_B = Vec3::Zero();           // ω_B^BR = ω_B^BI − ω_B^RI
  Vec3 omega_RI_B = Vec3::Zero();           // ω_R^RI mapped to B
  Vec3 omega_RI_dot_B = Vec3::Zero();       // Λ̃_RB ∘ ω̇_R^RI ∘ Λ_RB
};

// Eqs. (20)–(24). lambda_RB unit, q_R unit (the caller validates).
VectorState vector_state(const Quat& lambda_RB, const Vec3& omega_BI_B,
                         const ReferenceFrameMotion& frame, const TargetInRef& target) noexcept;

// vector_state() for a reference frame turning at a constant rate about its z axis
// (ω_R^RI = (0, 0, rate_rad_s), ω̇_R^RI = 0: the Greenwich frame, or I itself with rate 0):
// the same results with fewer operations, written into s (every field).
void vector_state_z_spin(const Quat& lambda_RB, const Vec3& omega_BI_B, double rate_rad_s,
                         const TargetInRef& target, VectorState& s) noexcept;

// Replaces q_B by one obtained elsewhere (a direction sensor) and recomputes (20) and (23)
// from it, keeping the mapped reference derivatives and the rates of s. q_B unit.
void replace_body_direction(VectorState& s, const Vec3& q_B) noexcept;

// (14): u = −q_B × (q_B × μ_B), the part of μ_B perpendicular to q_B.
Vec3 virtual_control(const Vec3& q_B, const Vec3& mu_B) noexcept;

// (31): the relative angular acceleration ω̇_B^BR that realizes μ_B: −q_B × (μ_B − p).
Vec3 relative_acceleration_for(const VectorState& s, const Vec3& mu_B) noexcept;

// (33): the control torque M_u (N·m, B axes) that realizes μ_B, plus an optional extra
// relative acceleration along q_B (spin damping; it does not change q̈_B).
Vec3 torque_for(const Mat3& J_B, const Vec3& omega_BI_B, const VectorState& s, const Vec3& mu_B,
                const Vec3& extra_omega_BR_dot_B = Vec3::Zero()) noexcept;
// The same for an inertia tensor in principal axes (J_B diagonal): the products by its zero
// elements left out, the same results.
Vec3 torque_for(const Diag3& J_B, const Vec3& omega_BI_B, const VectorState& s, const Vec3& mu_B,
                const Vec3& extra_omega_BR_dot_B = Vec3::Zero()) noexcept;

// (25): ω̇_B^BR produced by a torque M_u.
Vec3 relative_acceleration_from_torque(const Mat3& J_B, const Mat3& J_inv_B,
                                       const Vec3& omega_BI_B, const VectorState& s,
                                       const Vec3& torque_B) noexcept;

// (30): the virtual control u that a torque M_u produces: q_B × (ω̇_B^BR − q_B × p).
Vec3 virtual_control_from_torque(const Mat3& J_B, const Mat3& J_inv_B, const Vec3& omega_BI_B,
                                 const VectorState& s, const Vec3& torque_B) noexcept;

}  // namespace acs
