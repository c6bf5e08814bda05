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

Vec3 geodetic_up(double lat_rad, double lon_rad) noexcept {
  const double cl = std::cos(lat_rad);
  return Vec3(cl * std::cos(lon_rad), cl * std::sin(lon_rad), std::sin(lat_rad));
}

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
  const double sin_el = std::fmin(1.0, std::fmax(-1.0, up_G.dot(los_G) / range));
  out.elevation_rad = std::asin(sin_el);
  out.range_m = range;
  out.range_rate_m_s = los_G.dot(v_G) / range;
  out.visible = out.elevation_rad >= elevation_mask_rad;
  return Status::kOk;
}

double earth_rotation_angle(double t_s, const EarthModel& earth) noexcept {
  return earth.theta0_rad + earth.rate_rad_s * t_s;
}

namespace {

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
  const Vec3 xi_dot_G = -v_G;                                       // (46)
  const Vec3 xi_ddot_G = -two_body_accel_z(r_G, r, v_G, earth);     // (47), (48)
  UnitVectorMotion m;                                               // (49), (56)–(58)
  const Status st = unit_vector_motion_of_finite(xi_G, range, xi_dot_G, xi_ddot_G, m);
  if (st != Status::kOk) {
    return st;
  }
  // Λ_GB = Λ_GI ∘ Λ_IB with Λ_GI = Λ̃_IG = cos θ/2 − sin θ/2 k (one sincos): the Hamilton
  // product with the two zero components of Λ_GI left out.
  const double h = 0.5 * earth_rotation_angle(t_s, earth);
  const double c = std::cos(h);
  const double sn = std::sin(h);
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
