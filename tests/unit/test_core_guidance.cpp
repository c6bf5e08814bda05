// SPDX-License-Identifier: Apache-2.0
// Core math, part 3: ground-station guidance (45)–(58) with the corrections to (45), (48) and
// (57) of docs/errata.md. The truth is an orbit propagated with odeint in the INERTIAL frame
// (two-body, Example 1's elements, converted with the test's own Kepler→Cartesian), turned into
// the Greenwich frame G with θ(t) = θ̇ t; the line of sight q_G(t) = (s_G − r_G)/‖·‖ is then
// differentiated numerically.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "acs/guidance.hpp"
#include "acs/quaternion.hpp"
#include "acs/vector_model.hpp"
#include "core_test_support.hpp"

namespace {

using namespace core_test;
using acs::Mat3;
using acs::Quat;
using acs::Status;
using acs::Vec3;
namespace odeint = boost::numeric::odeint;

constexpr double kPi = std::numbers::pi;
constexpr double kMu = 3.986005e14;
constexpr double kEarthRate = 7.292115e-5;

// Rz(θ): active rotation about z. G is I turned by +θ: v_G = Rz(θ)ᵀ v_I.
Mat3 rz(double th) {
  Mat3 m;
  m << std::cos(th), -std::sin(th), 0, std::sin(th), std::cos(th), 0, 0, 0, 1;
  return m;
}

// ---- Orbit truth ---------------------------------------------------------------------------
struct Elements {
  double a = 7028e3, e = 0.001, i = 1.439897, raan = 1.523599, argp = 0.0, M = 1.23;
};
struct RV {
  Vec3 r, v;
};
RV kepler_to_cartesian(const Elements& el, double mu) {
  double E = el.M;
  for (int k = 0; k < 50; ++k) E -= (E - el.e * std::sin(E) - el.M) / (1 - el.e * std::cos(E));
  const double nu = 2 * std::atan2(std::sqrt(1 + el.e) * std::sin(E / 2),
                                   std::sqrt(1 - el.e) * std::cos(E / 2));
  const double p = el.a * (1 - el.e * el.e);
  const double r = el.a * (1 - el.e * std::cos(E));
  const Vec3 r_pf(r * std::cos(nu), r * std::sin(nu), 0);
  const Vec3 v_pf = std::sqrt(mu / p) * Vec3(-std::sin(nu), el.e + std::cos(nu), 0);
  const double cO = std::cos(el.raan), sO = std::sin(el.raan), ci = std::cos(el.i),
               si = std::sin(el.i), cw = std::cos(el.argp), sw = std::sin(el.argp);
  Mat3 Q;
  Q << cO * cw - sO * sw * ci, -cO * sw - sO * cw * ci, sO * si,  //
      sO * cw + cO * sw * ci, -sO * sw + cO * cw * ci, -cO * si,  //
      sw * si, cw * si, ci;
  return {Q * r_pf, Q * v_pf};
}

// Inertial two-body propagation, stored every second (fixed-step RK7(8), dt = 0.5 s, so that
// every stored sample lies on one and the same numerical trajectory).
class InertialOrbit {
 public:
  static constexpr int kSeconds = 3200;
  InertialOrbit() {
    using State = std::array<double, 6>;
    const RV rv0 = kepler_to_cartesian(Elements{}, kMu);
    State x = {rv0.r.x(), rv0.r.y(), rv0.r.z(), rv0.v.x(), rv0.v.y(), rv0.v.z()};
    auto sys = [](const State& s, State& d, double) {
      const Vec3 r(s[0], s[1], s[2]);
      const Vec3 a = -kMu / std::pow(r.norm(), 3) * r;
      d = {s[3], s[4], s[5], a.x(), a.y(), a.z()};
    };
    odeint::runge_kutta_fehlberg78<State> st;
    samples_.reserve(kSeconds + 1);
    double t = 0.0;
    for (int k = 0; k <= kSeconds; ++k) {
      samples_.push_back({Vec3(x[0], x[1], x[2]), Vec3(x[3], x[4], x[5])});
      for (int j = 0; j < 2; ++j, t += 0.5) st.do_step(sys, x, t, 0.5);
    }
  }
  // t must be an integer number of seconds in [0, kSeconds].
  const RV& at(double t) const { return samples_.at(static_cast<std::size_t>(std::lround(t))); }

 private:
  std::vector<RV> samples_;
};

const InertialOrbit& orbit() {
  static const InertialOrbit o;
  return o;
}

// Spacecraft position and velocity relative to G, in G axes.
RV to_greenwich(const RV& in, double t) {
  const Mat3 c = rz(kEarthRate * t).transpose();
  const Vec3 w(0, 0, kEarthRate);
  return {c * in.r, c * (in.v - w.cross(in.r))};
}

Vec3 station_G() { return acs::geodetic_to_ecef(kPi / 4, kPi / 3, 0.0); }

// Example 1's Λ_IB(t0), normalized.
TQ example1_lambda_IB() {
  TQ q{0.670900566645541, -0.077273729904976, -0.1628015368791540, -0.719316939833235};
  return scale(q, 1.0 / qnorm(q));
}

// ---- WGS84 ---------------------------------------------------------------------------------
TEST(CoreGuidance, GeodeticToEcefKnownValues) {
  const double a = 6378137.0;
  const double b = 6356752.314245;  // a (1 − f)
  EXPECT_TRUE(near_rel(acs::geodetic_to_ecef(0, 0, 0), Vec3(a, 0, 0), 0, 1e-9));
  EXPECT_TRUE(near_rel(acs::geodetic_to_ecef(kPi / 2, 0, 0), Vec3(0, 0, b), 0, 1e-6));
  EXPECT_TRUE(near_rel(acs::geodetic_to_ecef(-kPi / 2, 1.0, 0), Vec3(0, 0, -b), 0, 1e-6));
  EXPECT_TRUE(near_rel(acs::geodetic_to_ecef(0, kPi / 2, 0), Vec3(0, a, 0), 0, 1e-9));
  EXPECT_TRUE(near_rel(acs::geodetic_to_ecef(0, kPi, 100.0), Vec3(-(a + 100.0), 0, 0), 0, 1e-8));
  // 45° N, 0° E (tabulated: N(45°) = 6388838.2901 m).
  EXPECT_TRUE(near_rel(acs::geodetic_to_ecef(kPi / 4, 0, 0), Vec3(4517590.8788, 0, 4487348.4088),
                       0, 1e-3));
  // The station of Example 1 against the reduced-latitude form: tan β = (b/a) tan φ,
  // x = a cos β cos λ, y = a cos β sin λ, z = b sin β.
  for (double lat : {kPi / 4, 0.3, -1.2, 1.5}) {
    for (double lon : {kPi / 3, -2.0}) {
      const double beta = std::atan((b / a) * std::tan(lat));
      const Vec3 want(a * std::cos(beta) * std::cos(lon), a * std::cos(beta) * std::sin(lon),
                      b * std::sin(beta));
      EXPECT_TRUE(near_rel(acs::geodetic_to_ecef(lat, lon, 0.0), want, 0, 2e-6)) << lat;
      // Height is along the ellipsoid normal (cos φ cos λ, cos φ sin λ, sin φ).
      const Vec3 n = (acs::geodetic_to_ecef(lat, lon, 1000.0) - acs::geodetic_to_ecef(lat, lon, 0.0)) / 1000.0;
      EXPECT_TRUE(near_rel(n, Vec3(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon),
                                   std::sin(lat)),
                           0, 1e-9));
    }
  }
}

TEST(CoreGuidance, EarthRotationAngle) {
  acs::EarthModel e;
  EXPECT_EQ(e.rate_rad_s, kEarthRate);
  EXPECT_EQ(e.mu_m3_s2, kMu);
  EXPECT_DOUBLE_EQ(acs::earth_rotation_angle(1000.0, e), kEarthRate * 1000.0);
  e.theta0_rad = 0.5;
  EXPECT_DOUBLE_EQ(acs::earth_rotation_angle(-10.0, e), 0.5 - kEarthRate * 10.0);
}

// ---- The orbit truth itself ----------------------------------------------------------------
TEST(CoreGuidance, OdeintOrbitAgreesWithKeplerClosedForm) {
  Elements el;
  const double n = std::sqrt(kMu / (el.a * el.a * el.a));
  for (double t : {1000.0, 3200.0}) {
    Elements et = el;
    et.M = el.M + n * t;
    const RV want = kepler_to_cartesian(et, kMu);
    EXPECT_TRUE(near_rel(orbit().at(t).r, want.r, 0, 1e-3)) << t;
    EXPECT_TRUE(near_rel(orbit().at(t).v, want.v, 0, 1e-6)) << t;
  }
}

// ---- Corrected (48) ------------------------------------------------------------------------
TEST(CoreGuidance, TwoBodyAccelRotatingMatchesDerivativeOfGreenwichVelocity) {
  const acs::EarthModel earth;
  const double h = 2.0;
  for (double t : {10.0, 700.0, 1800.0, 3100.0}) {
    auto rg = [&](double s) -> Vec3 { return to_greenwich(orbit().at(s), s).r; };
    auto vg = [&](double s) -> Vec3 { return to_greenwich(orbit().at(s), s).v; };
    const RV g = to_greenwich(orbit().at(t), t);
    EXPECT_TRUE(near_rel(fd1(rg, t, h), g.v, 1e-10)) << t;  // the test's own conversion
    const Vec3 a = acs::two_body_accel_rotating(g.r, g.v, earth);
    EXPECT_TRUE(near_rel(a, fd1(vg, t, h), 1e-9)) << t;
  }
}

// ---- (45)–(58): the target and its derivatives in G; Λ_GB; the full chain in B -----------
TEST(CoreGuidance, GroundStationTargetDerivativesMatchFiniteDifferences) {
  const acs::EarthModel earth;
  const Vec3 s_G = station_G();
  const TQ l_IB0 = example1_lambda_IB();
  std::mt19937_64 g(0x5eed3001);
  std::uniform_real_distribution<double> U(-2e-3, 2e-3);
  const double h = 2.0;
  for (double t : {20.0, 600.0, 1500.0, 2900.0}) {
    for (const Vec3& w_BI : {Vec3(0, 0.001, 0), Vec3(U(g), U(g), U(g))}) {
      // Body attitude under a constant body rate (closed form).
      auto l_IB = [&](double s) { return mul(l_IB0, exp_half(w_BI, s)); };
      auto q_G = [&](double s) -> Vec3 {
        const Vec3 xi = s_G - to_greenwich(orbit().at(s), s).r;
        return xi / xi.norm();
      };
      auto q_I = [&](double s) -> Vec3 {
        const Vec3 xi = rz(kEarthRate * s) * s_G - orbit().at(s).r;
        return xi / xi.norm();
      };
      auto q_B = [&](double s) -> Vec3 { return sandwich_to_body(l_IB(s), q_I(s)); };

      const RV gs = to_greenwich(orbit().at(t), t);
      acs::GuidanceOutput out;
      ASSERT_EQ(acs::ground_station_guidance(s_G, gs.r, gs.v, t, earth, to_core(l_IB(t)), 1000.0,
                                             out),
                Status::kOk);
      EXPECT_TRUE(near_rel(out.target.q_R, q_G(t), 1e-14)) << t;
      EXPECT_TRUE(near_rel(out.target.q_R_dot, fd1(q_G, t, h), 1e-8)) << t;
      EXPECT_TRUE(near_rel(out.target.q_R_ddot, fd2(q_G, t, h), 1e-6)) << t;
      EXPECT_NEAR(out.range_m, (s_G - gs.r).norm(), 1e-9 * out.range_m);
      EXPECT_EQ(out.frame.omega_RI_R, Vec3(0, 0, kEarthRate));
      EXPECT_EQ(out.frame.omega_RI_R_dot, Vec3::Zero());

      // Λ_RB = Λ_GB maps the G direction to the same body vector as Λ_IB maps the inertial one.
      const Vec3 via_G = sandwich_to_body(from_core(out.lambda_RB), q_G(t));
      const Vec3 via_I = sandwich_to_body(l_IB(t), q_I(t));
      EXPECT_TRUE(near_rel(via_G, via_I, 1e-13)) << t;
      EXPECT_TRUE(near_rel(acs::to_body(out.lambda_RB, q_G(t)), acs::to_body(to_core(l_IB(t)), q_I(t)),
                           1e-13));
      EXPECT_NEAR(out.lambda_RB.norm(), 1.0, 1e-15);

      // Whole chain in B: vector_state with the guidance output reproduces the true motion of
      // q_B(t) = Λ̃_IB(t) q_I(t) Λ_IB(t), which never uses G.
      const acs::VectorState vs = acs::vector_state(out.lambda_RB, w_BI, out.frame, out.target);
      EXPECT_TRUE(near_rel(vs.q_B, q_B(t), 1e-13));
      EXPECT_TRUE(near_rel(vs.q_B_dot, fd1(q_B, t, h), 1e-8)) << t;
      // ω_B^BI constant ⇒ ω̇_B^BR = −(ω_B^RI × ω_B^BR) (ω̇_G^GI = 0).
      const Vec3 wdot_BR = -vs.omega_RI_B.cross(vs.omega_BR_B);
      EXPECT_TRUE(near_rel(-wdot_BR.cross(vs.q_B) + vs.p_B, fd2(q_B, t, h), 1e-6)) << t;
    }
  }
}

// The entry points past the checks (the controller's, sharing one line of sight) give the
// checked functions' results to the last bit; the Earth angle's sin and cos (the core's own,
// no libm call) keep Λ_GB the composition Λ_GI ∘ Λ_IB to rounding over 2^53 ns.
TEST(CoreGuidance, UncheckedEntryPointsMatchTheCheckedFunctions) {
  const acs::EarthModel earth;
  const Vec3 s_G = station_G();
  const Vec3 up_G = acs::geodetic_up(0.25 * std::numbers::pi, std::numbers::pi / 3.0);
  const Quat l_IB = to_core(example1_lambda_IB());
  double worst_lambda = 0.0;
  for (double t = 0.0; t < 9.0e6; t = t * 1.37 + 0.1) {
    const double t_orbit = std::fmod(std::floor(t), 3200.0);  // a stored sample (any will do)
    const RV gs = to_greenwich(orbit().at(t_orbit), t_orbit);
    acs::GuidanceOutput a, b;
    ASSERT_EQ(acs::ground_station_guidance(s_G, gs.r, gs.v, t, earth, l_IB, 1000.0, a),
              Status::kOk);
    const Vec3 los_G = gs.r - s_G;
    ASSERT_EQ(acs::ground_station_guidance_of_finite(-los_G, los_G.norm(), gs.r, gs.r.norm(),
                                                     gs.v, t, earth, l_IB, b),
              Status::kOk);
    ASSERT_EQ(a.lambda_RB.coeffs(), b.lambda_RB.coeffs());
    ASSERT_EQ(a.target.q_R, b.target.q_R);
    ASSERT_EQ(a.target.q_R_dot, b.target.q_R_dot);
    ASSERT_EQ(a.target.q_R_ddot, b.target.q_R_ddot);
    ASSERT_EQ(a.range_m, b.range_m);
    // Λ_GB = Λ_GI ∘ Λ_IB, Λ_GI = about_z(θ)~ (libm's sin and cos).
    const Quat l_GB = acs::compose(acs::about_z(acs::earth_rotation_angle(t, earth)).conjugate(),
                                   l_IB);
    worst_lambda = std::max(worst_lambda, (a.lambda_RB.coeffs() - l_GB.coeffs()).norm());

    acs::StationVisibility v1, v2;
    ASSERT_EQ(acs::station_visibility(s_G, up_G, gs.r, gs.v, 0.1, 1000.0, v1), Status::kOk);
    acs::station_visibility_of_los(up_G, los_G, los_G.norm(), gs.v, 0.1, v2);
    ASSERT_EQ(v1.elevation_rad, v2.elevation_rad);
    ASSERT_EQ(v1.range_m, v2.range_m);
    ASSERT_EQ(v1.range_rate_m_s, v2.range_rate_m_s);
    ASSERT_EQ(v1.visible, v2.visible);
  }
  EXPECT_LE(worst_lambda, 1e-15);
  std::printf("  Λ_GB against Λ_GI ∘ Λ_IB with libm's sin and cos: worst %.2e\n", worst_lambda);
}

TEST(CoreGuidance, GroundStationRejectsBadInputsAndLeavesOutputUntouched) {
  const acs::EarthModel earth;
  const Vec3 s_G = station_G();
  const RV gs = to_greenwich(orbit().at(100.0), 100.0);
  const Quat l = to_core(example1_lambda_IB());
  acs::GuidanceOutput sentinel;
  sentinel.range_m = 42.0;
  sentinel.target.q_R = Vec3(0, 1, 0);
  auto untouched = [&](const acs::GuidanceOutput& o) {
    return o.range_m == 42.0 && o.target.q_R == Vec3(0, 1, 0) &&
           o.lambda_RB.coeffs() == Quat::Identity().coeffs();
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  {
    acs::GuidanceOutput o = sentinel;
    EXPECT_EQ(acs::ground_station_guidance(s_G, Vec3(nan, 0, 0), gs.v, 100.0, earth, l, 1000.0, o),
              Status::kNonFinite);
    EXPECT_TRUE(untouched(o));
  }
  {
    acs::GuidanceOutput o = sentinel;
    EXPECT_EQ(acs::ground_station_guidance(s_G, gs.r, Vec3(0, nan, 0), 100.0, earth, l, 1000.0, o),
              Status::kNonFinite);
    EXPECT_TRUE(untouched(o));
  }
  {
    acs::GuidanceOutput o = sentinel;
    EXPECT_EQ(acs::ground_station_guidance(s_G, gs.r, gs.v, nan, earth, l, 1000.0, o),
              Status::kNonFinite);
    EXPECT_TRUE(untouched(o));
  }
  {
    // Spacecraft 500 m from the station: below min_range.
    acs::GuidanceOutput o = sentinel;
    EXPECT_EQ(acs::ground_station_guidance(s_G, s_G + Vec3(300, 400, 0), gs.v, 100.0, earth, l,
                                           1000.0, o),
              Status::kZeroVector);
    EXPECT_TRUE(untouched(o));
  }
  {
    // r_G below 1 km.
    acs::GuidanceOutput o = sentinel;
    EXPECT_EQ(acs::ground_station_guidance(s_G, Vec3(10, 0, 0), gs.v, 100.0, earth, l, 1000.0, o),
              Status::kZeroVector);
    EXPECT_TRUE(untouched(o));
  }
}

// ---- Visibility from the station ------------------------------------------------------------
// The independent side: the station's east-north-up axes written out, elevation as
// atan2(up, horizontal) (not the asin of the code), range rate by central differences.
struct Enu {
  Vec3 e, n, u;
};
Enu enu(double lat, double lon) {
  return {Vec3(-std::sin(lon), std::cos(lon), 0.0),
          Vec3(-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat)),
          Vec3(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat))};
}
double elevation_enu(const Enu& f, const Vec3& d) {
  return std::atan2(f.u.dot(d), std::hypot(f.e.dot(d), f.n.dot(d)));
}

TEST(CoreGuidance, StationVisibilityMatchesTheLocalHorizonFrame) {
  std::mt19937_64 g(0x5eed3101);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double mask = 5.0 * kPi / 180.0;
  for (int k = 0; k < 200; ++k) {
    const double lat = 0.5 * kPi * U(g) * 0.999, lon = kPi * U(g), h = 2000.0 * (U(g) + 1.0);
    const Vec3 s = acs::geodetic_to_ecef(lat, lon, h);
    const Vec3 up = acs::geodetic_up(lat, lon);
    const Enu f = enu(lat, lon);
    ASSERT_NEAR((up - f.u).norm(), 0.0, 1e-15);
    // A spacecraft 400–8000 km from the station in any direction, at orbital speeds.
    const Vec3 dir = Vec3(U(g), U(g), U(g)).normalized();
    const Vec3 r = s + (400e3 + 3.8e6 * (U(g) + 1.0)) * dir;
    const Vec3 v = 7.5e3 * Vec3(U(g), U(g), U(g)).normalized();
    acs::StationVisibility vis;
    ASSERT_EQ(acs::station_visibility(s, up, r, v, mask, 1000.0, vis), Status::kOk);
    const double el = elevation_enu(f, r - s);
    EXPECT_NEAR(vis.elevation_rad, el, 1e-12) << k;
    EXPECT_NEAR(vis.range_m, (r - s).norm(), 1e-6);
    EXPECT_EQ(vis.visible, el >= mask) << k;
    const double dt = 1e-3;
    const double rate_fd = ((r + v * dt - s).norm() - (r - v * dt - s).norm()) / (2.0 * dt);
    EXPECT_NEAR(vis.range_rate_m_s, rate_fd, 1e-4) << k;
  }
  // Straight up the ellipsoid normal (not the geocentric radius): 90° exactly, closing speed.
  const double lat = 45.0 * kPi / 180.0, lon = 60.0 * kPi / 180.0;
  const Vec3 s = acs::geodetic_to_ecef(lat, lon, 0.0);
  const Vec3 up = acs::geodetic_up(lat, lon);
  acs::StationVisibility vis;
  ASSERT_EQ(acs::station_visibility(s, up, s + 550e3 * up, -100.0 * up, mask, 1000.0, vis),
            Status::kOk);
  EXPECT_NEAR(vis.elevation_rad, 0.5 * kPi, 1e-7);
  EXPECT_NEAR(vis.range_m, 550e3, 1e-6);
  EXPECT_NEAR(vis.range_rate_m_s, -100.0, 1e-9);
  EXPECT_TRUE(vis.visible);
  // On the horizon plane: elevation 0, below a 5° mask, above a −5° one.
  const Enu f = enu(lat, lon);
  ASSERT_EQ(acs::station_visibility(s, up, s + 2000e3 * f.e, Vec3::Zero(), mask, 1000.0, vis),
            Status::kOk);
  EXPECT_NEAR(vis.elevation_rad, 0.0, 1e-12);
  EXPECT_FALSE(vis.visible);
  ASSERT_EQ(acs::station_visibility(s, up, s + 2000e3 * f.e, Vec3::Zero(), -mask, 1000.0, vis),
            Status::kOk);
  EXPECT_TRUE(vis.visible);
}

TEST(CoreGuidance, StationVisibilityRefusesBadInputsAndLeavesOutputUntouched) {
  const Vec3 s = station_G();
  const Vec3 up = acs::geodetic_up(kPi / 4, kPi / 3);
  acs::StationVisibility vis;
  vis.elevation_rad = 0.123;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(acs::station_visibility(s, up, Vec3(nan, 0, 0), Vec3::Zero(), 0.0, 1000.0, vis),
            Status::kNonFinite);
  EXPECT_EQ(acs::station_visibility(s, up, s + Vec3(7e6, 0, 0), Vec3(0, nan, 0), 0.0, 1000.0, vis),
            Status::kNonFinite);
  EXPECT_EQ(acs::station_visibility(s, up, s + Vec3(7e6, 0, 0), Vec3::Zero(), nan, 1000.0, vis),
            Status::kNonFinite);
  EXPECT_EQ(acs::station_visibility(s, up, s + Vec3(10, 0, 0), Vec3::Zero(), 0.0, 1000.0, vis),
            Status::kZeroVector);  // closer than min_range_m: no direction, no division
  EXPECT_EQ(acs::station_visibility(s, up, s, Vec3::Zero(), 0.0, 1000.0, vis), Status::kZeroVector);
  EXPECT_EQ(vis.elevation_rad, 0.123);
  // Overflowing but finite: no NaN out.
  ASSERT_EQ(acs::station_visibility(s, up, Vec3(1e300, 1e300, 1e300), Vec3::Zero(), 0.0, 1000.0, vis),
            Status::kNonFinite);
}

// Example 1's geometry (θ(t0) = 0, the station at 45° N 60° E) is below the station's horizon
// for the whole run: −7.7° at t0 and −55.9° at 1500 s, at 3 972 and 11 350 km (the figures of
// an independent audit, issue 13), so its antenna points through the Earth.
TEST(CoreGuidance, ExampleOnesStationIsBelowTheHorizonThroughoutTheRun) {
  const Vec3 s = station_G();
  const Vec3 up = acs::geodetic_up(kPi / 4, kPi / 3);
  double max_el = -kPi;
  for (int t = 0; t <= 1500; t += 10) {
    const RV g = to_greenwich(orbit().at(t), t);
    acs::StationVisibility vis;
    ASSERT_EQ(acs::station_visibility(s, up, g.r, g.v, 0.0, 1000.0, vis), Status::kOk);
    EXPECT_FALSE(vis.visible) << t;
    max_el = std::max(max_el, vis.elevation_rad);
    if (t == 0 || t == 1500) {
      std::printf("t = %4d s: elevation %.3f deg, range %.1f km, range rate %.1f m/s\n", t,
                  vis.elevation_rad * 180.0 / kPi, vis.range_m * 1e-3, vis.range_rate_m_s);
    }
    if (t == 0) {
      EXPECT_NEAR(vis.elevation_rad * 180.0 / kPi, -7.7, 0.05);
      EXPECT_NEAR(vis.range_m * 1e-3, 3972.0, 1.0);
    }
    if (t == 1500) {
      EXPECT_NEAR(vis.elevation_rad * 180.0 / kPi, -55.9, 0.05);
      EXPECT_NEAR(vis.range_m * 1e-3, 11350.0, 1.0);
    }
  }
  EXPECT_LT(max_el, 0.0);
}

TEST(CoreGuidance, InertialGuidanceIsTheIdentityFrame) {
  const TQ l = example1_lambda_IB();
  acs::GuidanceOutput out;
  out.range_m = 5.0;
  const Vec3 q_I = Vec3(1, 2, 2) / 3.0;
  acs::inertial_guidance(q_I, to_core(l), out);
  EXPECT_EQ(out.target.q_R, q_I);
  EXPECT_EQ(out.target.q_R_dot, Vec3::Zero());
  EXPECT_EQ(out.target.q_R_ddot, Vec3::Zero());
  EXPECT_EQ(out.frame.omega_RI_R, Vec3::Zero());
  EXPECT_EQ(out.frame.omega_RI_R_dot, Vec3::Zero());
  EXPECT_EQ(out.lambda_RB.coeffs(), to_core(l).coeffs());
  EXPECT_EQ(out.range_m, 0.0);
}

}  // namespace
