// SPDX-License-Identifier: Apache-2.0 AND SunPro AND MIT
// (sin_cos, asin: after fdlibm 5.3, Sun's notice below, in the form of musl's libm, MIT)
#include "acs/guidance.hpp"

#include <bit>
#include <cmath>
#include <cstdint>

#include "acs/quaternion.hpp"
#include "acs/unit_vector.hpp"

namespace acs {

Vec3 geodetic_to_ecef(double lat_rad, double lon_rad, double height_m) noexcept {
  const double e2 = kWgs84F * (2.0 - kWgs84F);
  const double sl = std::sin(lat_rad);
  const double cl = std::cos(lat_rad);
  const double n = kWgs84A_m / std::sqrt(1.0 - e2 * sl * sl);
  return Vec3((n + height_m) * cl * std::cos(lon_rad), (n + height_m) * cl * std::sin(lon_rad),
              (n * (1.0 - e2) + height_m) * sl);
}

Vec3 geodetic_up(double lat_rad, double lon_rad) noexcept {
  const double cl = std::cos(lat_rad);
  return Vec3(cl * std::cos(lon_rad), cl * std::sin(lon_rad), std::sin(lat_rad));
}

namespace {

// The elevation's asin after fdlibm 5.3 (e_asin.c; the notice at sin_cos() below), no errno,
// no library call but the square root: against glibc's asin on 6·10⁷ arguments over [−1, 1]
// (and near 0 and ±1) at most 1 ulp apart, 2.8 % of them 1 ulp.

// fdlibm's rational approximation of (asin √z − √z)/√z³.
double asin_rational(double z) noexcept {
  constexpr double pS0 = 1.66666666666666657415e-01, pS1 = -3.25565818622400915405e-01,
                   pS2 = 2.01212532134862925881e-01, pS3 = -4.00555345006794114027e-02,
                   pS4 = 7.91534994289814532176e-04, pS5 = 3.47933107596021167570e-05,
                   qS1 = -2.40339491173441421878e+00, qS2 = 2.02094576023350569471e+00,
                   qS3 = -6.88283971605453293030e-01, qS4 = 7.70381505559019352791e-02;
  const double p = z * (pS0 + z * (pS1 + z * (pS2 + z * (pS3 + z * (pS4 + z * pS5)))));
  const double q = 1.0 + z * (qS1 + z * (qS2 + z * (qS3 + z * qS4)));
  return p / q;
}

// asin x for x in [−1, 1] (fdlibm e_asin.c in musl's form; outside, the library's).
double asin_unit(double x) noexcept {
  constexpr double kPio2Hi = 1.57079632679489655800e+00;
  constexpr double kPio2Lo = 6.12323399573676603587e-17;
  constexpr double kHigh = std::bit_cast<double>(0x3fef333300000000ULL);  // ~0.975
  const double ax = std::fabs(x);
  if (ax < 0.5) {
    if (ax < 0x1p-26) {
      return x;
    }
    return x + x * asin_rational(x * x);
  }
  if (!(ax < 1.0)) {
    return ax == 1.0 ? x * kPio2Hi + x * kPio2Lo : std::asin(x);
  }
  const double z = (1.0 - ax) * 0.5;
  const double s = std::sqrt(z);
  const double r = asin_rational(z);
  double y = 0.0;
  if (ax >= kHigh) {
    y = kPio2Hi - (2.0 * (s + s * r) - kPio2Lo);
  } else {
    // s with its low 32 bits cleared: f² exact.
    const double f =
        std::bit_cast<double>(std::bit_cast<std::uint64_t>(s) & 0xffffffff00000000ULL);
    const double c = (z - f * f) / (s + f);
    y = 0.5 * kPio2Hi - (2.0 * s * r - (kPio2Lo - 2.0 * c) - (0.5 * kPio2Hi - 2.0 * f));
  }
  return std::signbit(x) ? -y : y;
}

}  // namespace

Status station_visibility(const Vec3& s_G, const Vec3& up_G, const Vec3& r_G, const Vec3& v_G,
                          double elevation_mask_rad, double min_range_m,
                          StationVisibility& out) noexcept {
  if (!all_finite(s_G, up_G, r_G) || !all_finite(v_G) || !std::isfinite(elevation_mask_rad)) {
    return Status::kNonFinite;
  }
  const Vec3 los_G = r_G - s_G;  // station → spacecraft
  const double range = los_G.norm();
  if (!std::isfinite(range)) {
    return Status::kNonFinite;  // finite inputs whose difference overflows
  }
  if (!(range >= min_range_m)) {
    return Status::kZeroVector;  // no direction to speak of (never divides by ~0)
  }
  station_visibility_of_los(up_G, los_G, range, v_G, elevation_mask_rad, out);
  return Status::kOk;
}

void station_visibility_of_los(const Vec3& up_G, const Vec3& los_G, double range_m,
                               const Vec3& v_G, double elevation_mask_rad,
                               StationVisibility& out) noexcept {
  // fmin(1, fmax(−1, x)) without the library calls: the same for every x, NaN included (−1).
  const double x = up_G.dot(los_G) / range_m;
  const double sin_el = x >= -1.0 ? (x <= 1.0 ? x : 1.0) : -1.0;
  out.elevation_rad = asin_unit(sin_el);
  out.range_m = range_m;
  out.range_rate_m_s = los_G.dot(v_G) / range_m;
  out.visible = out.elevation_rad >= elevation_mask_rad;
}

double earth_rotation_angle(double t_s, const EarthModel& earth) noexcept {
  return earth.theta0_rad + earth.rate_rad_s * t_s;
}

namespace {

// sin and cos of the Earth angle's half (one reduction for both), after fdlibm 5.3 and musl
// (__rem_pio2's medium case, the kernels __sin and __cos; fdlibm's notice:
//   Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//   Developed at SunSoft, a Sun Microsystems, Inc. business.
//   Permission to use, copy, modify, and distribute this software is freely granted,
//   provided that this notice is preserved.)
// for |x| < 2^20 π/2 (θ/2 up to 1.6·10⁶ rad: 1400 years at the Earth rate), the library's
// beyond. No errno, no floating-point environment, no library call: against glibc's sin and
// cos on 2.8·10⁷ arguments (up to 2^20.6, near every multiple of π/2 below 3·10⁵, and the
// step's own θ/2 to 2^53 ns) at most 1 ulp apart, 4 % of them 1 ulp.

int biased_exponent(double x) noexcept {
  return static_cast<int>((std::bit_cast<std::uint64_t>(x) >> 52) & 0x7ffU);
}

// fdlibm __kernel_sin(x, y, 1) on [−π/4, π/4], x + y the reduced argument.
double kernel_sin(double x, double y) noexcept {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double z = x * x;
  const double w = z * z;
  const double r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
  const double v = z * x;
  return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}

// fdlibm __kernel_cos(x, y) in musl's form.
double kernel_cos(double x, double y) noexcept {
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = x * x;
  const double w = z * z;
  const double r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
  const double hz = 0.5 * z;
  const double u = 1.0 - hz;
  return u + (((1.0 - u) - hz) + (z * r - x * y));
}

// sin x and cos x.
void sin_cos(double x, double& s, double& c) noexcept {
  // x − n π/2 in two parts y0 + y1, π/2 in three 33-bit pieces and a remainder (fdlibm).
  constexpr double kInvPio2 = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;
  constexpr double kPio2_1t = 6.07710050650619224932e-11;
  constexpr double kPio2_2 = 6.07710050630396597660e-11;
  constexpr double kPio2_2t = 2.02226624879595063154e-21;
  constexpr double kPio2_3 = 2.02226624871116645580e-21;
  constexpr double kPio2_3t = 8.47842766036889956997e-32;
  constexpr double kToInt = 0x1.8p52;
  const double ax = std::fabs(x);
  double y0 = x;
  double y1 = 0.0;
  unsigned n = 0;
  if (!(ax < 0x1.921fb54442d18p20)) {  // 2^20 π/2, or not finite
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  if (ax > 0x1.921fb54442d18p-1) {  // π/4
    const double fn = x * kInvPio2 + kToInt - kToInt;
    n = static_cast<unsigned>(static_cast<int>(fn));
    double r = x - fn * kPio2_1;
    double w = fn * kPio2_1t;
    y0 = r - w;
    const int ex = biased_exponent(x);
    if (ex - biased_exponent(y0) > 16) {
      double t = r;
      w = fn * kPio2_2;
      r = t - w;
      w = fn * kPio2_2t - ((t - r) - w);
      y0 = r - w;
      if (ex - biased_exponent(y0) > 49) {
        t = r;
        w = fn * kPio2_3;
        r = t - w;
        w = fn * kPio2_3t - ((t - r) - w);
        y0 = r - w;
      }
    }
    y1 = (r - y0) - w;
  }
  const double ks = kernel_sin(y0, y1);
  const double kc = kernel_cos(y0, y1);
  switch (n & 3U) {
    case 0: s = ks; c = kc; break;
    case 1: s = kc; c = -ks; break;
    case 2: s = -ks; c = -kc; break;
    default: s = -kc; c = ks; break;
  }
}

// Corrected (48) with ‖r_G‖ known and ω = (0, 0, θ̇) written out: the operations of the cross
// products in two_body_accel_rotating() without their products by zero (same results).
//   −ω×(ω×r) = (θ̇(θ̇ r_x), θ̇(θ̇ r_y), 0),   −2 ω×v = (2θ̇ v_y, −2θ̇ v_x, 0)
Vec3 two_body_accel_z(const Vec3& r_G, double r, const Vec3& v_G, const EarthModel& earth) noexcept {
  const double w = earth.rate_rad_s;
  const double k = -earth.mu_m3_s2 / (r * r * r);
  return Vec3(k * r_G.x() + w * (w * r_G.x()) + 2.0 * (w * v_G.y()),
              k * r_G.y() + w * (w * r_G.y()) - 2.0 * (w * v_G.x()), k * r_G.z());
}

}  // namespace

Vec3 two_body_accel_rotating(const Vec3& r_G, const Vec3& v_G, const EarthModel& earth) noexcept {
  return two_body_accel_z(r_G, r_G.norm(), v_G, earth);
}

void inertial_guidance(const Vec3& q_I, const Quat& lambda_IB, GuidanceOutput& out) noexcept {
  out.lambda_RB = lambda_IB;
  out.frame = ReferenceFrameMotion{};
  out.target.q_R = q_I;
  out.target.q_R_dot = Vec3::Zero();
  out.target.q_R_ddot = Vec3::Zero();
  out.range_m = 0.0;
}

Status ground_station_guidance(const Vec3& s_G, const Vec3& r_G, const Vec3& v_G, double t_s,
                               const EarthModel& earth, const Quat& lambda_IB,
                               double min_range_m, GuidanceOutput& out) noexcept {
  if (!all_finite(s_G, r_G, v_G) || !std::isfinite(t_s)) {
    return Status::kNonFinite;
  }
  const double r = r_G.norm();
  if (!(r >= 1000.0)) {
    return Status::kZeroVector;
  }
  const Vec3 xi_G = s_G - r_G;                                      // (45), corrected
  const double range = xi_G.norm();
  if (!(range >= min_range_m)) {
    return Status::kZeroVector;
  }
  return ground_station_guidance_of_finite(xi_G, range, r_G, r, v_G, t_s, earth, lambda_IB, out);
}

Status ground_station_guidance_of_finite(const Vec3& xi_G, double range_m, const Vec3& r_G,
                                         double r_m, const Vec3& v_G, double t_s,
                                         const EarthModel& earth, const Quat& lambda_IB,
                                         GuidanceOutput& out) noexcept {
  const Vec3 xi_dot_G = -v_G;                                       // (46)
  const Vec3 xi_ddot_G = -two_body_accel_z(r_G, r_m, v_G, earth);   // (47), (48)
  UnitVectorMotion m;                                               // (49), (56)–(58)
  const Status st = unit_vector_motion_of_finite(xi_G, range_m, xi_dot_G, xi_ddot_G, m);
  if (st != Status::kOk) {
    return st;
  }
  // Λ_GB = Λ_GI ∘ Λ_IB with Λ_GI = Λ̃_IG = cos θ/2 − sin θ/2 k (one sincos): the Hamilton
  // product with the two zero components of Λ_GI left out.
  double sn = 0.0;
  double c = 1.0;
  sin_cos(0.5 * earth_rotation_angle(t_s, earth), sn, c);
  const Quat& b = lambda_IB;
  out.lambda_RB = Quat(c * b.w() + sn * b.z(), c * b.x() + sn * b.y(), c * b.y() - sn * b.x(),
                       c * b.z() - sn * b.w());
  out.frame.omega_RI_R = Vec3(0.0, 0.0, earth.rate_rad_s);
  out.frame.omega_RI_R_dot = Vec3::Zero();
  out.target.q_R = m.q;
  out.target.q_R_dot = m.q_dot;
  out.target.q_R_ddot = m.q_ddot;
  out.range_m = m.delta;
  return Status::kOk;
}

}  // namespace acs
