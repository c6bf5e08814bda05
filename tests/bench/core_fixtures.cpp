// SPDX-License-Identifier: Apache-2.0
#include "core_fixtures.hpp"

#include <cmath>

#include "../support/example2_boundary.hpp"

namespace acs::bench {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
}

ControllerParams example1_params() {
  ControllerParams p;
  p.J_B = Vec3(195.0, 121.0, 189.0).asDiagonal();
  p.e_B = Vec3(0.25, 0.433012701892219, -0.866025403784439);
  p.guidance.kind = GuidanceKind::kGroundStation;
  p.guidance.station_lat_rad = 45.0 * kDeg;
  p.guidance.station_lon_rad = 60.0 * kDeg;
  p.torque_limit_B_Nm = Vec3::Constant(1.0);
  return p;
}

ControllerParams example2_params() {
  ControllerParams p = example1_params();
  p.guidance.kind = GuidanceKind::kInertialDirection;
  p.guidance.q_I = Vec3(0.3, -0.5, 0.812403840463596);
  return p;
}

ControllerInputs sample(std::int64_t i) {
  const double t = 0.1 * static_cast<double>(i);
  ControllerInputs in;
  in.t_ns = i * 100'000'000LL;
  in.omega_BI_B = Vec3(1e-3 * std::sin(1e-3 * t), 1e-3, -2e-4);
  in.lambda_IB = Quat(0.670900566645541, -0.077273729904976, -0.1628015368791540 + 1e-6 * t,
                      -0.719316939833235);
  in.lambda_IB.normalize();
  const double n = 1.07e-3 * t;
  in.r_G_m = Vec3(7.028e6 * std::cos(n), 7.028e6 * std::sin(n), 1.0e5);
  in.v_G_m_s = Vec3(-7.5e3 * std::sin(n), 7.5e3 * std::cos(n), 10.0);
  in.omega_valid = in.attitude_valid = in.nav_valid = true;
  return in;
}

BoundaryConditions example2_boundary() { return acs::test::example2_boundary(); }

}  // namespace acs::bench
