// SPDX-License-Identifier: Apache-2.0 AND SunPro
// (the atan2 of angle_between: after fdlibm 5.3, Sun's notice below)
#include "acs/quaternion.hpp"

#include <cmath>

namespace acs {

namespace {

// atan and atan2 of angle_between() after fdlibm 5.3 (s_atan.c, e_atan2.c), whose notice:
//   Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//   Developed at SunSoft, a Sun Microsystems, Inc. business.
//   Permission to use, copy, modify, and distribute this software is freely granted,
//   provided that this notice is preserved.
// Its constants and reduction, the high-word tests written as comparisons of the value; no
// errno, no floating-point environment, no library call. Against glibc's atan2 (nearly
// correctly rounded) on 8·10⁷ arguments: at most 2 ulp apart, 13 % of them 1–2 ulp
// (docs/performance.md). The same operations on every target (newlib's atan2 and glibc's
// differ in the last bits).

// atan(x) for x >= 0 (not NaN).
double atan_nonneg(double x) noexcept {
  static constexpr double kAtanHi[4] = {4.63647609000806093515e-01, 7.85398163397448278999e-01,
                                        9.82793723247329054082e-01, 1.57079632679489655800e+00};
  static constexpr double kAtanLo[4] = {2.26987774529616870924e-17, 3.06161699786838301793e-17,
                                        1.39033110312309984516e-17, 6.12323399573676603587e-17};
  static constexpr double kAT[11] = {3.33333333333329318027e-01,  -1.99999999998764832476e-01,
                                     1.42857142725034663711e-01,  -1.11111104054623557880e-01,
                                     9.09088713343650656196e-02,  -7.69187620504482999495e-02,
                                     6.66107313738753120669e-02,  -5.83357013379057348645e-02,
                                     4.97687799461593236017e-02,  -3.65315727442169155270e-02,
                                     1.62858201153657823623e-02};
  int id = -1;
  if (x < 0.4375) {
    if (x < 0x1p-27) {
      return x;  // atan x = x to the last bit
    }
  } else if (x < 1.1875) {
    if (x < 0.6875) {
      id = 0;  // about atan(0.5)
      x = (2.0 * x - 1.0) / (2.0 + x);
    } else {
      id = 1;  // about atan(1)
      x = (x - 1.0) / (x + 1.0);
    }
  } else if (x < 2.4375) {
    id = 2;  // about atan(1.5)
    x = (x - 1.5) / (1.0 + 1.5 * x);
  } else if (x < 0x1p66) {
    id = 3;  // π/2 − atan(1/x)
    x = -1.0 / x;
  } else {
    return kAtanHi[3] + kAtanLo[3];
  }
  const double z = x * x;
  const double w = z * z;
  const double s1 =
      z * (kAT[0] + w * (kAT[2] + w * (kAT[4] + w * (kAT[6] + w * (kAT[8] + w * kAT[10])))));
  const double s2 = w * (kAT[1] + w * (kAT[3] + w * (kAT[5] + w * (kAT[7] + w * kAT[9]))));
  if (id < 0) {
    return x - x * (s1 + s2);
  }
  return kAtanHi[id] - ((x * (s1 + s2) - kAtanLo[id]) - x);
}

// atan2(y, x) for y >= 0 (+0 included) and x finite: fdlibm's cases for that half plane.
double atan2_upper(double y, double x) noexcept {
  constexpr double kPi = 3.1415926535897931160e+00;
  constexpr double kPiLo = 1.2246467991473531772e-16;  // π − kPi
  constexpr double kPiO2 = 1.5707963267948965580e+00;
  if (y == 0.0) {
    return std::signbit(x) ? kPi : y;  // atan2(+0, −0) = π, atan2(+0, +0) = +0
  }
  if (x == 0.0) {
    return kPiO2;
  }
  const double z = atan_nonneg(y / std::fabs(x));
  return x > 0.0 ? z : kPi - (z - kPiLo);
}

}  // namespace

Quat hamilton(const Quat& a, const Quat& b) noexcept {
  // (a0 + a)(b0 + b) = a0 b0 − a·b + a0 b + b0 a + a × b
  const double a0 = a.w();
  const double b0 = b.w();
  const Vec3 av(a.x(), a.y(), a.z());
  const Vec3 bv(b.x(), b.y(), b.z());
  const Vec3 v = a0 * bv + b0 * av + av.cross(bv);
  return Quat(a0 * b0 - av.dot(bv), v.x(), v.y(), v.z());
}

Vec3 to_body(const Quat& lambda_RB, const Vec3& v_R) noexcept {
  // Λ̃ ∘ v ∘ Λ: Eigen's conjugate() * v computes exactly that product for a unit quaternion.
  return lambda_RB.conjugate() * v_R;
}

Mat3 body_from_ref_matrix(const Quat& lambda_RB) noexcept {
  return lambda_RB.conjugate().toRotationMatrix();
}

Vec3 to_ref(const Quat& lambda_RB, const Vec3& v_B) noexcept { return lambda_RB * v_B; }

Quat compose(const Quat& lambda_AB, const Quat& lambda_BC) noexcept {
  return hamilton(lambda_AB, lambda_BC);
}

Quat kinematics_rate(const Quat& lambda_RB, const Vec3& omega_BR_B) noexcept {
  const Quat w(0.0, omega_BR_B.x(), omega_BR_B.y(), omega_BR_B.z());
  const Quat d = hamilton(lambda_RB, w);
  return Quat(0.5 * d.w(), 0.5 * d.x(), 0.5 * d.y(), 0.5 * d.z());
}

Quat about_z(double theta_rad) noexcept {
  const double h = 0.5 * theta_rad;
  return Quat(std::cos(h), 0.0, 0.0, std::sin(h));
}

// x·0 is ±0 for every finite x and NaN for ±Inf and NaN, so the sum of the products is ±0
// exactly when every component is finite: multiplies, adds and one compare, no branch per
// component (the step calls this a dozen times).
bool all_finite(const Vec3& v) noexcept {
  return v.x() * 0.0 + v.y() * 0.0 + v.z() * 0.0 == 0.0;
}

bool all_finite(const Quat& q) noexcept {
  return (q.w() * 0.0 + q.x() * 0.0) + (q.y() * 0.0 + q.z() * 0.0) == 0.0;
}

bool all_finite(const Mat3& m) noexcept {
  return all_finite(Vec3(m.col(0)), Vec3(m.col(1)), Vec3(m.col(2)));
}

bool all_finite(const Vec3& a, const Vec3& b) noexcept {
  return (a.x() * 0.0 + b.x() * 0.0) + (a.y() * 0.0 + b.y() * 0.0) + (a.z() * 0.0 + b.z() * 0.0) ==
         0.0;
}

bool all_finite(const Vec3& a, const Vec3& b, const Vec3& c) noexcept {
  return ((a.x() * 0.0 + b.x() * 0.0) + c.x() * 0.0) + ((a.y() * 0.0 + b.y() * 0.0) + c.y() * 0.0) +
             ((a.z() * 0.0 + b.z() * 0.0) + c.z() * 0.0) ==
         0.0;
}

Status normalize_checked(Quat& lambda, double renorm_tol) noexcept {
  if (!all_finite(lambda)) {
    return Status::kNonFinite;
  }
  const double n = lambda.norm();
  if (!(std::fabs(n - 1.0) <= renorm_tol)) {
    return Status::kNotUnit;
  }
  lambda.coeffs() /= n;
  return Status::kOk;
}

Status normalize_checked(Vec3& v, double renorm_tol) noexcept {
  if (!all_finite(v)) {
    return Status::kNonFinite;
  }
  const double n = v.norm();
  if (n < 1e-12) {
    return Status::kZeroVector;
  }
  if (!(std::fabs(n - 1.0) <= renorm_tol)) {
    return Status::kNotUnit;
  }
  v /= n;
  return Status::kOk;
}

AngleArgs angle_args(const Vec3& a_unit, const Vec3& b_unit) noexcept {
  return AngleArgs{a_unit.cross(b_unit).norm(), a_unit.dot(b_unit)};
}

double angle_between(const Vec3& a_unit, const Vec3& b_unit) noexcept {
  return angle_between(angle_args(a_unit, b_unit));
}

int angle_side(const Vec3& a_unit, const Vec3& b_unit, double threshold_rad) noexcept {
  return angle_side(angle_args(a_unit, b_unit), threshold_rad);
}

double angle_between(const AngleArgs& sc) noexcept {
  // atan2 of |a×b| and a·b is accurate near 0 and π, where acos loses digits.
  const double s = sc.s;
  const double c = sc.c;
  if (!std::isfinite(s) || !std::isfinite(c)) {
    return 3.14159265358979323846;  // undefined: report the worst case, never "aligned"
  }
  return atan2_upper(s, c);  // s = ‖a×b‖ >= 0
}

int angle_side(const AngleArgs& sc, double threshold_rad) noexcept {
  // With s = ‖a×b‖ and c = a·b (as angle_between), β = π − angle is compared with
  // x = π − threshold (angle > threshold ⇔ β < x) through bounds lo ≤ β ≤ hi from atan's
  // alternating series on [0, 1]: r − r³/3 ≤ atan r ≤ r − r³/3 + r⁵/5 for 0 ≤ r ≤ 1 (odd
  // in r), within r⁵/5 of each other: 1e-6 rad for a 5° cone.
  //   c < 0, s ≤ −c (angle ≥ 135°):  β = atan t,        t = s/(−c) ∈ [0, 1];
  //   s ≥ |c|     (45° … 135°):      β = π/2 + atan r,  r = c/s ∈ [−1, 1];
  //   c > s       (angle < 45°):     β > 3π/4.
  // The margin is far above the rounding of s, c, the atan2 and π − threshold.
  constexpr double kPi = 3.14159265358979323846;
  constexpr double kMargin = 1e-12;
  const double s = sc.s;
  const double c = sc.c;
  if (!(s * 0.0 + c * 0.0 == 0.0)) {
    return 0;  // not finite: angle_between() says π
  }
  const double x = kPi - threshold_rad;  // a NaN threshold answers 0 below
  double lo = 0.75 * kPi;
  double hi = kPi;
  if (c < 0.0 && s <= -c) {
    const double t = s / -c;
    const double t2 = t * t;
    lo = t - t * t2 / 3.0;
    hi = lo + t * t2 * t2 / 5.0;
  } else if (x + kMargin < 0.25 * kPi) {
    return -1;  // angle below 135°, β above π/4: far from a threshold near π (the usual case)
  } else if (s >= std::fabs(c)) {
    const double r = c / s;  // s > 0 here
    const double r2 = r * r;
    const double p3 = r - r * r2 / 3.0;
    const double p5 = p3 + r * r2 * r2 / 5.0;
    lo = 0.5 * kPi + std::fmin(p3, p5);
    hi = 0.5 * kPi + std::fmax(p3, p5);
  }
  if (hi + kMargin < x) {
    return 1;
  }
  return lo > x + kMargin ? -1 : 0;
}

}  // namespace acs
