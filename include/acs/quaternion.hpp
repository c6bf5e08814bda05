// SPDX-License-Identifier: Apache-2.0
// Quaternion and frame helpers in the paper's convention.
//
//   Λ = λ0 + λ, scalar first, Hamilton product ∘.
//   Λ_RB maps components from frame R to frame B:  v_B = Λ̃_RB ∘ v_R ∘ Λ_RB   (eq. 21).
//   Kinematics:  Λ̇_RB = ½ Λ_RB ∘ ω_B^BR.    Composition:  Λ_RB = Λ_RI ∘ Λ_IB.
//
// Eigen's q * v rotates v actively (q v q̃), so v_B = Λ̃_RB v_R Λ_RB is
// lambda_RB.conjugate() * v_R; every use goes through to_body()/to_ref() below.
#pragma once

#include "acs/status.hpp"
#include "acs/types.hpp"

namespace acs {

// Hamilton product written out component by component (reference for tests, and the core's
// own product so that the convention is explicit in one place).
Quat hamilton(const Quat& a, const Quat& b) noexcept;

// v_B = Λ̃_RB ∘ v_R ∘ Λ_RB  (lambda_RB must be unit).
Vec3 to_body(const Quat& lambda_RB, const Vec3& v_R) noexcept;

// The matrix C_BR with C_BR v_R == to_body(lambda_RB, v_R), for mapping several vectors.
Mat3 body_from_ref_matrix(const Quat& lambda_RB) noexcept;

// v_R = Λ_RB ∘ v_B ∘ Λ̃_RB, the inverse of to_body().
Vec3 to_ref(const Quat& lambda_RB, const Vec3& v_B) noexcept;

// Λ_AC = Λ_AB ∘ Λ_BC.
Quat compose(const Quat& lambda_AB, const Quat& lambda_BC) noexcept;

// Λ̇_RB = ½ Λ_RB ∘ ω_B^BR  (returned as a non-unit quaternion of rates, 1/s).
Quat kinematics_rate(const Quat& lambda_RB, const Vec3& omega_BR_B) noexcept;

// Λ_IG for a frame G turned by angle theta_rad about the z axis of I:
// Λ_IG = cos(θ/2) + sin(θ/2)·k.
Quat about_z(double theta_rad) noexcept;

// Unit-norm handling for a quaternion from a sensor or a caller:
//  - non-finite: kNonFinite;
//  - | ‖Λ‖ − 1 | <= renorm_tol: renormalized in place, kOk;
//  - otherwise: kNotUnit (left untouched).
Status normalize_checked(Quat& lambda, double renorm_tol) noexcept;

// The same for a unit vector; a vector whose norm is below 1e-12 is kZeroVector.
Status normalize_checked(Vec3& v, double renorm_tol) noexcept;

// True if every component is finite.
bool all_finite(const Vec3& v) noexcept;
bool all_finite(const Quat& q) noexcept;
bool all_finite(const Mat3& m) noexcept;
bool all_finite(const Vec3& a, const Vec3& b) noexcept;                 // both
bool all_finite(const Vec3& a, const Vec3& b, const Vec3& c) noexcept;  // all three

// Angle between two unit vectors (rad) as atan2(‖a×b‖, a·b): accurate near 0 and π, where
// acos loses digits, and never outside [0, π]. A non-finite input (or an overflow) gives π,
// the worst case, so a bad value never reads as "pointed".
// The atan2 is the core's own (fdlibm's algorithm, quaternion.cpp; no libm call): within
// 2 ulp of glibc's atan2.
double angle_between(const Vec3& a_unit, const Vec3& b_unit) noexcept;

// The side of a threshold in [π/2, π) the angle between two unit vectors lies on, without
// the atan2 of angle_between(): +1 above, −1 below, 0 when that is not clear cheaply (then ask
// angle_between()): near the threshold (within (π − threshold)⁵/5 + 1e-12 rad below 135°,
// 1e-6 rad for a threshold of 175°; up to 0.2 rad around 135°, where cheap atan bounds are
// loosest), an input or the threshold not finite.
// A nonzero answer is the one angle_between() would give.
int angle_side(const Vec3& a_unit, const Vec3& b_unit, double threshold_rad) noexcept;

// s = ‖a×b‖ (>= 0) and c = a·b of two unit vectors: what angle_between() and angle_side()
// compute from them, for a caller that asks both about the same pair (then once).
struct AngleArgs {
  double s = 0.0;
  double c = 1.0;
};
AngleArgs angle_args(const Vec3& a_unit, const Vec3& b_unit) noexcept;
double angle_between(const AngleArgs& sc) noexcept;            // angle_between(a, b)
int angle_side(const AngleArgs& sc, double threshold_rad) noexcept;  // angle_side(a, b, ·)

}  // namespace acs
