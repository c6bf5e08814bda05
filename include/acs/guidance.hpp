// SPDX-License-Identifier: Apache-2.0
// Guidance: the target direction q in a reference frame R, its derivatives, and R's motion.
//  (a) a direction fixed in the inertial frame (R = I);
//  (b) a ground station seen from the spacecraft, from on-board navigation in the Greenwich
//      frame G (eqs. 45–58, with the corrections (docs/errata.md) to (45), (48) and (57)); R = G.
#pragma once

#include "acs/status.hpp"
#include "acs/types.hpp"
#include "acs/vector_model.hpp"

namespace acs {

struct EarthModel {
  double mu_m3_s2 = 3.986005e14;      // gravitational parameter (paper)
  double rate_rad_s = 7.292115e-5;    // Earth rotation rate θ̇
  double theta0_rad = 0.0;            // Earth rotation angle at t = 0 (G = I by default)
};

// WGS84 ellipsoid.
inline constexpr double kWgs84A_m = 6378137.0;
inline constexpr double kWgs84F = 1.0 / 298.257223563;

// Geodetic latitude/longitude (rad) and ellipsoidal height (m) to Earth-fixed position (m).
Vec3 geodetic_to_ecef(double lat_rad, double lon_rad, double height_m) noexcept;

// θ(t) = θ0 + θ̇ t.
double earth_rotation_angle(double t_s, const EarthModel& earth) noexcept;

// Corrected (48): r̈_G = −μ r_G/‖r_G‖³ − ω×(ω×r_G) − 2 ω×ṙ_G, ω = ω_G^GI = (0, 0, θ̇).
Vec3 two_body_accel_rotating(const Vec3& r_G, const Vec3& v_G, const EarthModel& earth) noexcept;

// The spacecraft seen from a ground station: elevation above the station's local geodetic
// horizon (the plane normal to the ellipsoid's normal n_G at the station), range and range
// rate. visible: elevation >= the mask.
struct StationVisibility {
  double elevation_rad = 0.0;         // asin(n_G · (r_G − s_G) / ‖r_G − s_G‖), in [−π/2, π/2]
  double range_m = 0.0;               // ‖r_G − s_G‖
  double range_rate_m_s = 0.0;        // d‖r_G − s_G‖/dt (v_G: velocity relative to G)
  bool visible = false;
};

// The ellipsoid's outward unit normal at geodetic latitude/longitude (the station's "up").
Vec3 geodetic_up(double lat_rad, double lon_rad) noexcept;

// up_G: geodetic_up() of the station at s_G. kZeroVector if the range is below min_range_m
// (out unchanged), kNonFinite for a non-finite input.
Status station_visibility(const Vec3& s_G, const Vec3& up_G, const Vec3& r_G, const Vec3& v_G,
                          double elevation_mask_rad, double min_range_m,
                          StationVisibility& out) noexcept;

// station_visibility() past its checks, for a caller that has them already (the controller,
// which shares the line of sight with ground_station_guidance_of_finite()): los_G = r_G − s_G
// finite with range_m = ‖los_G‖ >= min_range_m, up_G and v_G finite. Always succeeds.
void station_visibility_of_los(const Vec3& up_G, const Vec3& los_G, double range_m,
                               const Vec3& v_G, double elevation_mask_rad,
                               StationVisibility& out) noexcept;

struct GuidanceOutput {
  Quat lambda_RB = Quat::Identity();
  ReferenceFrameMotion frame{};
  TargetInRef target{};
  double range_m = 0.0;               // ground station: δ = ‖ξ_G‖; inertial: 0
};

// (a) R = I: q_R = q_I constant, ω_R^RI = 0, Λ_RB = Λ_IB. q_I unit (validated by the caller).
void inertial_guidance(const Vec3& q_I, const Quat& lambda_IB, GuidanceOutput& out) noexcept;

// (b) R = G. s_G: station position; r_G, v_G: spacecraft position and velocity (m, m/s),
// t_s: time since the epoch of earth.theta0_rad. kZeroVector if the range is below
// min_range_m or r_G is below 1 km (out unchanged).
Status ground_station_guidance(const Vec3& s_G, const Vec3& r_G, const Vec3& v_G, double t_s,
                               const EarthModel& earth, const Quat& lambda_IB,
                               double min_range_m, GuidanceOutput& out) noexcept;

// ground_station_guidance() past its checks (the same results and statuses): xi_G = s_G − r_G
// with range_m = ‖xi_G‖ >= min_range_m, r_m = ‖r_G‖ >= 1 km, every input finite.
Status ground_station_guidance_of_finite(const Vec3& xi_G, double range_m, const Vec3& r_G,
                                         double r_m, const Vec3& v_G, double t_s,
                                         const EarthModel& earth, const Quat& lambda_IB,
                                         GuidanceOutput& out) noexcept;

}  // namespace acs
