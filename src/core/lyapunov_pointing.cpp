// SPDX-License-Identifier: Apache-2.0
#include "acs/lyapunov_pointing.hpp"

namespace acs {

TargetInertialMotion target_inertial_motion(const VectorState& s) noexcept {
  TargetInertialMotion m;
  const Vec3& w = s.omega_RI_B;
  m.q_dot_I_B = s.q_tilde_dot_B + w.cross(s.q_B);
  // 2 ω×q̃̇ + ω×(ω×q) = ω×(q̃̇ + (dq/dt)_I): one cross product fewer (as (23) in the model).
  m.q_ddot_I_B = s.q_tilde_ddot_B + s.omega_RI_dot_B.cross(s.q_B) +
                 w.cross(s.q_tilde_dot_B + m.q_dot_I_B);
  m.omega_t_B = s.q_B.cross(m.q_dot_I_B);
  m.omega_t_dot_B = s.q_B.cross(m.q_ddot_I_B);
  return m;
}

Vec3 lyapunov_error_acceleration(const Vec3& q_B, const Vec3& omega_err_B, const Vec3& a_B,
                                 const PdGains& gains, double spin_damping_per_s) noexcept {
  const double spin = a_B.dot(omega_err_B);
  const Vec3 omega_perp = omega_err_B - spin * a_B;           // P ω_err
  Vec3 acc = gains.k1.cwiseProduct(a_B.cross(q_B)) - gains.k2.cwiseProduct(omega_perp);
  if (spin_damping_per_s > 0.0) {
    acc -= spin_damping_per_s * spin * a_B;
  }
  return acc;
}

namespace {

template <class Inertia>
Vec3 lyapunov_torque_inertia(const Inertia& J_B, const Vec3& omega_BI_B, const VectorState& s,
                             const Vec3& a_B, const PdGains& gains,
                             double spin_damping_per_s) noexcept {
  const TargetInertialMotion m = target_inertial_motion(s);
  const Vec3 omega_err = omega_BI_B - m.omega_t_B;
  // Body-axis derivative of ω_t's components: ω̇_t (inertial) − ω_BI × ω_t.
  const Vec3 omega_BI_dot = lyapunov_error_acceleration(s.q_B, omega_err, a_B, gains,
                                                        spin_damping_per_s) +
                            m.omega_t_dot_B - omega_BI_B.cross(m.omega_t_B);
  const Vec3 J_omega = J_B * omega_BI_B;
  return J_B * omega_BI_dot + omega_BI_B.cross(J_omega);
}

}  // namespace

Vec3 lyapunov_pointing_torque(const Mat3& J_B, const Vec3& omega_BI_B, const VectorState& s,
                              const Vec3& a_B, const PdGains& gains,
                              double spin_damping_per_s) noexcept {
  return lyapunov_torque_inertia(J_B, omega_BI_B, s, a_B, gains, spin_damping_per_s);
}

Vec3 lyapunov_pointing_torque(const Diag3& J_B, const Vec3& omega_BI_B, const VectorState& s,
                              const Vec3& a_B, const PdGains& gains,
                              double spin_damping_per_s) noexcept {
  return lyapunov_torque_inertia(J_B, omega_BI_B, s, a_B, gains, spin_damping_per_s);
}

double lyapunov_function(const Vec3& q_B, const Vec3& omega_err_B, const Vec3& a_B,
                         const PdGains& gains) noexcept {
  const Vec3 omega_perp = omega_err_B - a_B.dot(omega_err_B) * a_B;
  return gains.k1.mean() * (1.0 - a_B.dot(q_B)) + 0.5 * omega_perp.squaredNorm();
}

}  // namespace acs
