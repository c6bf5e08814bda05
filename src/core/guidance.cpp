#include "acs/guidance.hpp"

#include <cmath>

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

double earth_rotation_angle(double t_s, const EarthModel& earth) noexcept {
  return earth.theta0_rad + earth.rate_rad_s * t_s;
}

Vec3 two_body_accel_rotating(const Vec3& r_G, const Vec3& v_G, const EarthModel& earth) noexcept {
  const Vec3 w(0.0, 0.0, earth.rate_rad_s);
  const double r = r_G.norm();
  return -earth.mu_m3_s2 / (r * r * r) * r_G - w.cross(w.cross(r_G)) - 2.0 * w.cross(v_G);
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
  if (!all_finite(s_G) || !all_finite(r_G) || !all_finite(v_G) || !std::isfinite(t_s)) {
    return Status::kNonFinite;
  }
  if (!(r_G.norm() >= 1000.0)) {
    return Status::kZeroVector;
  }
  const Vec3 xi_G = s_G - r_G;                                      // (45), corrected
  const Vec3 xi_dot_G = -v_G;                                       // (46)
  const Vec3 xi_ddot_G = -two_body_accel_rotating(r_G, v_G, earth);  // (47), (48)
  if (!(xi_G.norm() >= min_range_m)) {
    return Status::kZeroVector;
  }
  UnitVectorMotion m;                                               // (49), (56)–(58)
  const Status st = unit_vector_motion(xi_G, xi_dot_G, xi_ddot_G, m);
  if (st != Status::kOk) {
    return st;
  }
  const Quat lambda_IG = about_z(earth_rotation_angle(t_s, earth));
  out.lambda_RB = compose(lambda_IG.conjugate(), lambda_IB);        // Λ_GB = Λ_GI ∘ Λ_IB
  out.frame.omega_RI_R = Vec3(0.0, 0.0, earth.rate_rad_s);
  out.frame.omega_RI_R_dot = Vec3::Zero();
  out.target.q_R = m.q;
  out.target.q_R_dot = m.q_dot;
  out.target.q_R_ddot = m.q_ddot;
  out.range_m = m.delta;
  return Status::kOk;
}

}  // namespace acs
