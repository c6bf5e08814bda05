// SPDX-License-Identifier: Apache-2.0
#include "acs/vector_model.hpp"

#include "acs/quaternion.hpp"

namespace acs {

VectorState vector_state(const Quat& lambda_RB, const Vec3& omega_BI_B,
                         const ReferenceFrameMotion& frame, const TargetInRef& target) noexcept {
  // Five vectors are mapped from R to B: one matrix C_BR (the matrix of to_body()) is cheaper
  // than five quaternion products.
  const Mat3 C_BR = body_from_ref_matrix(lambda_RB);
  VectorState s;
  s.omega_RI_B = C_BR * frame.omega_RI_R;
  s.omega_RI_dot_B = C_BR * frame.omega_RI_R_dot;
  s.omega_BR_B = omega_BI_B - s.omega_RI_B;
  s.q_tilde_dot_B = C_BR * target.q_R_dot;     // (21)
  s.q_tilde_ddot_B = C_BR * target.q_R_ddot;   // (24)
  replace_body_direction(s, C_BR * target.q_R);
  return s;
}

void vector_state_z_spin(const Quat& lambda_RB, const Vec3& omega_BI_B, double rate_rad_s,
                         const TargetInRef& target, VectorState& s) noexcept {
  // vector_state() for ω_R^RI = (0, 0, rate), ω̇_R^RI = 0: C_BR ω_R^RI is the rate times C_BR's
  // last column, and the mapped ω̇_R^RI is zero (the same results without products by zero).
  const Mat3 C_BR = body_from_ref_matrix(lambda_RB);
  s.omega_RI_B = C_BR.col(2) * rate_rad_s;
  s.omega_RI_dot_B = Vec3::Zero();
  s.omega_BR_B = omega_BI_B - s.omega_RI_B;
  // The three target vectors mapped by one matrix product.
  Mat3 q_R;
  q_R << target.q_R, target.q_R_dot, target.q_R_ddot;
  const Mat3 q_B = C_BR * q_R;
  s.q_tilde_dot_B = q_B.col(1);     // (21)
  s.q_tilde_ddot_B = q_B.col(2);    // (24)
  replace_body_direction(s, q_B.col(0));
}

void replace_body_direction(VectorState& s, const Vec3& q_B) noexcept {
  s.q_B = q_B;
  s.q_B_dot = -s.omega_BR_B.cross(s.q_B) + s.q_tilde_dot_B;                      // (20)
  s.p_B = -s.omega_BR_B.cross(s.q_B_dot + s.q_tilde_dot_B) + s.q_tilde_ddot_B;  // (23)
}

Vec3 virtual_control(const Vec3& q_B, const Vec3& mu_B) noexcept {
  return -q_B.cross(q_B.cross(mu_B));  // (14)
}

Vec3 relative_acceleration_for(const VectorState& s, const Vec3& mu_B) noexcept {
  // (31) with u from (14): q_B × u = q_B × μ_B, so −q_B × (u − p) = −q_B × (μ_B − p).
  return -s.q_B.cross(mu_B - s.p_B);
}

namespace {

template <class Inertia>
Vec3 torque_for_inertia(const Inertia& J_B, const Vec3& omega_BI_B, const VectorState& s,
                        const Vec3& mu_B, const Vec3& extra_omega_BR_dot_B) noexcept {
  // (33): M_u = ω×(Jω) + J(ω_B^RI × ω_B^BR + Λ̃ ω̇_R^RI Λ) + J ω̇_B^BR(μ)
  const Vec3 omega_BR_dot_B = relative_acceleration_for(s, mu_B) + extra_omega_BR_dot_B;
  const Vec3 J_omega = J_B * omega_BI_B;
  return omega_BI_B.cross(J_omega) +
         J_B * Vec3(s.omega_RI_B.cross(s.omega_BR_B) + s.omega_RI_dot_B + omega_BR_dot_B);
}

}  // namespace

Vec3 torque_for(const Mat3& J_B, const Vec3& omega_BI_B, const VectorState& s, const Vec3& mu_B,
                const Vec3& extra_omega_BR_dot_B) noexcept {
  return torque_for_inertia(J_B, omega_BI_B, s, mu_B, extra_omega_BR_dot_B);
}

Vec3 torque_for(const Diag3& J_B, const Vec3& omega_BI_B, const VectorState& s, const Vec3& mu_B,
                const Vec3& extra_omega_BR_dot_B) noexcept {
  return torque_for_inertia(J_B, omega_BI_B, s, mu_B, extra_omega_BR_dot_B);
}

Vec3 relative_acceleration_from_torque(const Mat3& J_B, const Mat3& J_inv_B,
                                       const Vec3& omega_BI_B, const VectorState& s,
                                       const Vec3& torque_B) noexcept {
  // (25) solved for ω̇_B^BR.
  return J_inv_B * (torque_B - omega_BI_B.cross(J_B * omega_BI_B)) -
         s.omega_RI_B.cross(s.omega_BR_B) - s.omega_RI_dot_B;
}

Vec3 virtual_control_from_torque(const Mat3& J_B, const Mat3& J_inv_B, const Vec3& omega_BI_B,
                                 const VectorState& s, const Vec3& torque_B) noexcept {
  const Vec3 wdot = relative_acceleration_from_torque(J_B, J_inv_B, omega_BI_B, s, torque_B);
  return s.q_B.cross(wdot - s.q_B.cross(s.p_B));  // (30)
}

}  // namespace acs
