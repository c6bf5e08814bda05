// SPDX-License-Identifier: Apache-2.0
// The traditional uniaxial pointing law on Euler's equations: a peer of Theorem 1 for the
// benchmark (issue 6), selectable with ControllerParams::law = StabilizationLaw::kLyapunov.
//
// The body axis a_B (the pointed axis e_B, or the antipodal escape goal) is to be aligned
// with the target direction q_B. With the target line of sight's inertial angular rate
// ω_t = q × (dq/dt)_I and the relative rate ω_err = ω_B^BI − ω_t, q̇_B = −ω_err × q_B. The
// Lyapunov function
//     V = k1 (1 − a_Bᵀ q_B) + ½ ‖P ω_err‖²,     P = I − a_B a_Bᵀ (rate perpendicular to a_B)
// has V̇ = −k2 ‖P ω_err‖² ≤ 0 for the commanded relative acceleration
//     ω̇_err = k1 (a_B × q_B) − k2 P ω_err − c (a_Bᵀ ω_err) a_B       (c: spin damping, 0 = off)
// which the torque realizes on Euler's equation with gyroscopic and target-motion
// compensation:
//     M = J ω̇_BI + ω_BI × J ω_BI,   ω̇_BI = ω̇_err + q_B × (d²q/dt²)_I − ω_BI × ω_t   (B axes).
// Gains are diagonal per body axis (k1 ∘ ·, k2 ∘ ·); with equal gains the proof above holds.
//
// Tuning: linearized about the target (q_B = a_B + δ, δ ⊥ a_B), δ̇ = a_B × P ω_err and
// δ̈ = −k1 δ − k2 δ̇: the same second-order link as Theorem 1's ë = −k1 e − k2 ė, so the same
// k1 = ωn², k2 = 2ζωn give the same bandwidth and damping (measured in
// tests/unit/test_core_lyapunov.cpp on the true Euler equations).
#pragma once

#include "acs/stabilization.hpp"
#include "acs/types.hpp"
#include "acs/vector_model.hpp"

namespace acs {

// The target's motion seen in inertial space, in B axes, from the vector state (20)–(24).
struct TargetInertialMotion {
  Vec3 q_dot_I_B = Vec3::Zero();    // (dq/dt)_I mapped to B, 1/s
  Vec3 q_ddot_I_B = Vec3::Zero();   // (d²q/dt²)_I mapped to B, 1/s²
  Vec3 omega_t_B = Vec3::Zero();    // ω_t = q × (dq/dt)_I, rad/s
  Vec3 omega_t_dot_B = Vec3::Zero();  // inertial derivative of ω_t: q × (d²q/dt²)_I, rad/s²
};

// (dq/dt)_I = q̃̇ + ω_RI × q;  (d²q/dt²)_I = q̃̈ + ω̇_RI × q + 2 ω_RI × q̃̇ + ω_RI × (ω_RI × q).
TargetInertialMotion target_inertial_motion(const VectorState& s) noexcept;

// The law's commanded relative acceleration ω̇_err (rad/s², B axes). a_B unit.
Vec3 lyapunov_error_acceleration(const Vec3& q_B, const Vec3& omega_err_B, const Vec3& a_B,
                                 const PdGains& gains, double spin_damping_per_s) noexcept;

// The control torque M_u (N·m, B axes) of the law, before limits.
Vec3 lyapunov_pointing_torque(const Mat3& J_B, const Vec3& omega_BI_B, const VectorState& s,
                              const Vec3& a_B, const PdGains& gains,
                              double spin_damping_per_s) noexcept;
// The same for an inertia tensor in principal axes (J_B diagonal), the same results.
Vec3 lyapunov_pointing_torque(const Diag3& J_B, const Vec3& omega_BI_B, const VectorState& s,
                              const Vec3& a_B, const PdGains& gains,
                              double spin_damping_per_s) noexcept;

// V = k̄1 (1 − a_Bᵀ q_B) + ½ ‖P ω_err‖² with k̄1 the mean of k1 (for tests and telemetry).
double lyapunov_function(const Vec3& q_B, const Vec3& omega_err_B, const Vec3& a_B,
                         const PdGains& gains) noexcept;

}  // namespace acs
