// SPDX-License-Identifier: Apache-2.0
// The control laws as flown by acs::Controller, against the test's own rigid-body truth
// (issue 13, item 5):
//  - Theorem 1 (34) and Theorem 2 (83) (the printed (75) corrected: + û): the torque M_u of
//    one Controller::step, held constant in the TRUE dynamics (Euler's equation
//    J ω̇ = −ω×Jω + M_u, the quaternion kinematics Λ̇_IB = ½ Λ_IB ∘ ω, the orbit and the
//    Earth's rotation for a ground station), gives by finite differences a q̈_B whose part
//    perpendicular to q_B equals the μ_B of the law computed here from the paper's formula,
//    with q_B, q̇_B from the test's own kinematics and, for Theorem 2, q̂, dq̂/dt, û from the
//    test's own Hermite cubic (finite differences of x/‖x‖). Nothing of the project's
//    remapping (20)–(33), guidance or planner is called on the independent side.
//  - The t1 boundary of Theorem 2: the hold after t1 is equally good for every t1.
//  - The spin damping removes the INERTIAL spin about q_B, q_Bᵀω_B^BI (a documented choice,
//    docs/errata.md "Spin about q_B"): ṡ = −k s by finite differences, and s → 0 in closed
//    loop while the spin relative to the Greenwich frame does not.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "acs/controller.hpp"
#include "core_test_support.hpp"

namespace {

using namespace core_test;
using acs::Controller;
using acs::ControllerInputs;
using acs::ControllerOutputs;
using acs::ControllerParams;
using acs::Mat3;
using acs::Status;
using acs::Vec3;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kMu = 3.986005e14;          // paper, Example 1
constexpr double kEarthRate = 7.292115e-5;   // rad/s, the controller's default
constexpr std::int64_t kPeriod_ns = 100'000'000;  // 10 Hz, config/acs*.toml

// ---- The test's truth: rigid body, orbit, Earth ------------------------------------------

struct Truth {
  double t_s = 0.0;
  TQ l_IB;              // Λ_IB, scalar first
  Vec3 w_BI_B = Vec3::Zero();
  Vec3 r_I = Vec3::Zero();  // m (ground-station cases)
  Vec3 v_I = Vec3::Zero();  // m/s
};

struct World {
  Mat3 J = Mat3::Identity();
  Mat3 J_inv = Mat3::Identity();
  bool ground = false;
  Vec3 q_I = Vec3::UnitX();   // inertial target
  Vec3 s_G = Vec3::Zero();    // station, Earth-fixed
};

// Rz(a) v: active rotation by a about z.
Vec3 rot_z(double a, const Vec3& v) {
  const double c = std::cos(a), s = std::sin(a);
  return Vec3(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
}

struct Deriv {
  TQ dl;
  Vec3 dw, dr, dv;
};

Deriv deriv(const World& w, const Truth& x, const Vec3& M) {
  Deriv d;
  d.dl = scale(mul(x.l_IB, pure(x.w_BI_B)), 0.5);                  // Λ̇ = ½ Λ ∘ ω
  d.dw = w.J_inv * (M - x.w_BI_B.cross(w.J * x.w_BI_B));            // Euler
  d.dr = x.v_I;
  d.dv = -kMu * x.r_I / std::pow(x.r_I.norm(), 3);                  // two-body, inertial
  return d;
}

Truth add(const Truth& x, const Deriv& d, double h) {
  Truth y = x;
  y.t_s = x.t_s + h;
  y.l_IB = core_test::add(x.l_IB, scale(d.dl, h));
  y.w_BI_B = x.w_BI_B + h * d.dw;
  y.r_I = x.r_I + h * d.dr;
  y.v_I = x.v_I + h * d.dv;
  return y;
}

// Classical RK4 with the torque held constant, n substeps over dt (dt may be negative).
Truth propagate(const World& w, Truth x, const Vec3& M, double dt, int n) {
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const Deriv k1 = deriv(w, x, M);
    const Deriv k2 = deriv(w, add(x, k1, 0.5 * h), M);
    const Deriv k3 = deriv(w, add(x, k2, 0.5 * h), M);
    const Deriv k4 = deriv(w, add(x, k3, h), M);
    Deriv s;
    s.dl = scale(core_test::add(core_test::add(k1.dl, scale(k2.dl, 2.0)),
                                core_test::add(scale(k3.dl, 2.0), k4.dl)),
                 1.0 / 6.0);
    s.dw = (k1.dw + 2.0 * k2.dw + 2.0 * k3.dw + k4.dw) / 6.0;
    s.dr = (k1.dr + 2.0 * k2.dr + 2.0 * k3.dr + k4.dr) / 6.0;
    s.dv = (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv) / 6.0;
    const double t_end = x.t_s + h;
    x = add(x, s, h);
    x.t_s = t_end;
  }
  x.l_IB = scale(x.l_IB, 1.0 / qnorm(x.l_IB));
  return x;
}

// The target direction in I: fixed, or the line of sight to the station (ξ = s − r).
Vec3 target_I(const World& w, const Truth& x) {
  if (!w.ground) return w.q_I;
  const Vec3 xi = rot_z(kEarthRate * x.t_s, w.s_G) - x.r_I;
  return xi / xi.norm();
}

// q_B = Λ̃_IB ∘ q_I ∘ Λ_IB with the test's own product.
Vec3 q_body(const World& w, const Truth& x) { return sandwich_to_body(x.l_IB, target_I(w, x)); }

// Spin about q_B, inertial (q_Bᵀ ω_B^BI) and relative to G (q_Bᵀ ω_B^BG, ω_B^BG = ω_B^BI − ω_B^GI).
double spin_inertial(const World& w, const Truth& x) { return q_body(w, x).dot(x.w_BI_B); }
double spin_greenwich(const World& w, const Truth& x) {
  const Vec3 w_GI_B = sandwich_to_body(x.l_IB, Vec3(0.0, 0.0, kEarthRate));
  return q_body(w, x).dot(x.w_BI_B - w_GI_B);
}

// The controller's sample of the truth (ideal sensors, navigation in G: r_G = Rz(−θ) r_I,
// v_G = Rz(−θ)(v_I − ω_e × r_I)).
ControllerInputs sample(const Truth& x, std::int64_t t_ns) {
  ControllerInputs in;
  in.t_ns = t_ns;
  in.omega_BI_B = x.w_BI_B;
  in.lambda_IB = to_core(x.l_IB);
  const double th = kEarthRate * x.t_s;
  in.r_G_m = rot_z(-th, x.r_I);
  in.v_G_m_s = rot_z(-th, x.v_I - Vec3(0.0, 0.0, kEarthRate).cross(x.r_I));
  in.q_B_meas = Vec3::UnitX();
  in.omega_valid = in.attitude_valid = in.nav_valid = true;
  return in;
}

// WGS84 geodetic → Earth-fixed (the test's own formula).
Vec3 station_G(double lat, double lon) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
  const double n = a / std::sqrt(1.0 - e2 * std::sin(lat) * std::sin(lat));
  return Vec3(n * std::cos(lat) * std::cos(lon), n * std::cos(lat) * std::sin(lon),
              n * (1.0 - e2) * std::sin(lat));
}

// Example 1's orbit (paper, item 2; Ω in rad): Kepler's equation by Newton, then the
// perifocal state rotated by R3(Ω) R1(i) R3(ω).
void example1_orbit(Vec3& r, Vec3& v) {
  const double a = 7028.0e3, e = 0.001, inc = 1.439897, raan = 1.523599, argp = 0.0, m = 1.23;
  double E = m;
  for (int i = 0; i < 20; ++i) E -= (E - e * std::sin(E) - m) / (1.0 - e * std::cos(E));
  const double nu =
      2.0 * std::atan2(std::sqrt(1 + e) * std::sin(E / 2), std::sqrt(1 - e) * std::cos(E / 2));
  const double p = a * (1 - e * e), rad = a * (1 - e * std::cos(E));
  const Vec3 r_pf(rad * std::cos(nu), rad * std::sin(nu), 0.0);
  const Vec3 v_pf = std::sqrt(kMu / p) * Vec3(-std::sin(nu), e + std::cos(nu), 0.0);
  auto rot = [&](const Vec3& u) {
    const Vec3 a1 = rot_z(argp, u);
    const Vec3 a2(a1.x(), std::cos(inc) * a1.y() - std::sin(inc) * a1.z(),
                  std::sin(inc) * a1.y() + std::cos(inc) * a1.z());
    return rot_z(raan, a2);
  };
  r = rot(r_pf);
  v = rot(v_pf);
}

const TQ kLambda0{0.670900566645541, -0.077273729904976, -0.1628015368791540, -0.719316939833235};
const Vec3 kEB(0.25, 0.433012701892219, -0.866025403784439);
const Vec3 kQ0(-0.162161484770419, 0.635129976541619, -0.755191078969618);
const Vec3 kQd0 = Vec3(0.296186315679564, -0.828484883752114, -0.760371266945204) * 1e-4;

// config/acs.toml and config/acs-example2.toml, written out.
ControllerParams example_params(bool ground) {
  ControllerParams p;
  p.J_B = Vec3(195.0, 121.0, 189.0).asDiagonal();
  p.e_B = kEB;
  p.stabilization.k1 = Vec3::Constant(4.0e-4);
  p.stabilization.k2 = Vec3::Constant(4.0e-2);
  p.tracking.k1 = Vec3::Constant(3.6e-3);
  p.tracking.k2 = Vec3::Constant(1.2e-1);
  p.torque_limit_B_Nm = Vec3::Constant(2.0);
  if (ground) {
    p.guidance.kind = acs::GuidanceKind::kGroundStation;
    p.guidance.station_lat_rad = 45.0 * kDeg;
    p.guidance.station_lon_rad = 60.0 * kDeg;
  } else {
    p.guidance.kind = acs::GuidanceKind::kInertialDirection;
    // q_I = Λ_IB(t0) ∘ q_B(t0) ∘ Λ̃_IB(t0): the direction Example 2's q_B(t0) is seen in.
    p.guidance.q_I = sandwich_to_ref(kLambda0, kQ0);
  }
  return p;
}

World make_world(const ControllerParams& p) {
  World w;
  w.J = p.J_B;
  w.J_inv = p.J_B.inverse();
  w.ground = p.guidance.kind == acs::GuidanceKind::kGroundStation;
  w.q_I = p.guidance.q_I.normalized();
  w.s_G = station_G(45.0 * kDeg, 60.0 * kDeg);
  return w;
}

Truth example1_truth() {
  Truth x;
  x.l_IB = scale(kLambda0, 1.0 / qnorm(kLambda0));
  x.w_BI_B = Vec3(0.0, 0.001, 0.0);
  example1_orbit(x.r_I, x.v_I);
  return x;
}

Truth example2_truth() {
  Truth x = example1_truth();
  x.w_BI_B = kQd0.cross(kQ0);  // the smallest rate that gives q̇_B(t0) (docs/errata.md)
  return x;
}

double angle(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// ---- Finite differences of the truth with the torque held --------------------------------

// The q̈_B that M produces at the truth state x: fourth-order central differences of q_B(t)
// from RK4 propagations over ±h, ±2h (40 substeps per h).
struct Measured {
  Vec3 q_B, q_B_dot, q_B_ddot;
  double spin_I_dot = 0.0, spin_G_dot = 0.0;
};

Measured measure(const World& w, const Truth& x, const Vec3& M, double h) {
  std::array<Truth, 5> s;  // the truth at −2h, −h, 0, h, 2h
  for (int j = -2; j <= 2; ++j) {
    s[static_cast<std::size_t>(j + 2)] = j == 0 ? x : propagate(w, x, M, j * h, 40 * std::abs(j));
  }
  auto at = [&](double tau) -> const Truth& {
    return s[static_cast<std::size_t>(std::lround(tau / h) + 2)];
  };
  auto q_of = [&](double tau) { return q_body(w, at(tau)); };
  auto si_of = [&](double tau) {
    return Vec3(spin_inertial(w, at(tau)), spin_greenwich(w, at(tau)), 0.0);
  };
  Measured m;
  m.q_B = q_body(w, x);
  m.q_B_dot = fd1(q_of, 0.0, h);
  m.q_B_ddot = fd2(q_of, 0.0, h);
  const Vec3 sd = fd1(si_of, 0.0, h);
  m.spin_I_dot = sd.x();
  m.spin_G_dot = sd.y();
  return m;
}

// (I − q qᵀ) v.
Vec3 perp(const Vec3& q, const Vec3& v) { return v - q.dot(v) * q; }

// The finite-difference error budget of measure(), from the step h. Truncation of the
// fourth-order stencils (h⁴/90 |q⁽⁶⁾| for q̈) falls as h⁴: measured over the cases below, the
// worst |q̈⊥ − μ⊥|/|μ⊥| is 4.6e-7 at h = 2 s, 2.9e-8 at 1 s, 1.8e-9 at 0.5 s (÷16 per halving).
// Rounding of q_B (a few ulp of 1: the propagation and the sandwich product) enters q̈ through
// the stencil's (1+16+30+16+1)/12/h² ≈ 5.3/h² and grows as 1/h²: 2e-9 relative at 1/16 s,
// ~1e-10 at 0.25 s. At h = 0.25 s both are ~1e-10 (measured worst: 3.3e-10 over all cases);
// the tolerance, 2e-9 relative to ‖μ_B⊥‖ (μ of 1e-6 to 1e-3 1/s² here) plus 1e-15 1/s²,
// is six times that and 10⁵ times below the change a wrong law makes (the printed-(75)
// check below).
constexpr double kFdStep_s = 0.25;
constexpr double kAbsTol = 1e-15;
constexpr double kRelTol = 2e-9;

// ---- Theorem 1 (34) ----------------------------------------------------------------------

// μ_B = −K1 (q_B − e_B) − K2 q̇_B, from the test's own q_B and q̇_B.
Vec3 theorem1_mu(const ControllerParams& p, const Vec3& q, const Vec3& q_dot) {
  return -p.stabilization.k1.cwiseProduct(q - p.e_B) - p.stabilization.k2.cwiseProduct(q_dot);
}

void check_theorem1(bool ground, double spin_damping) {
  ControllerParams p = example_params(ground);
  p.torque_limit_B_Nm = Vec3::Constant(100.0);  // the law itself, not the limiter
  p.spin_damping_per_s = spin_damping;
  p.antipodal_cone_rad = 0.0;                   // no escape goal: (34) as printed
  const World w = make_world(p);
  Rng rng(ground ? 0x7e01 : 0x7e02);
  double worst = 0.0, worst_spin = 0.0;
  for (int n = 0; n < 24; ++n) {
    // A random attitude and rate at a random time on the 10 Hz grid of Example 1's orbit.
    const std::int64_t t_ns = kPeriod_ns * static_cast<std::int64_t>(rng.uni(0.0, 15000.0));
    Truth x = propagate(w, example1_truth(), Vec3::Zero(), acs::seconds_from_ns(t_ns), 60);
    x.t_s = acs::seconds_from_ns(t_ns);  // the sample's time exactly (θ = θ̇ t on both sides)
    x.l_IB = rng.unit_quat();
    x.w_BI_B = rng.vec3(-2e-3, 2e-3);
    Controller c;
    ASSERT_EQ(c.configure(p).status, Status::kOk);
    ControllerOutputs out;
    const Status st = c.step(sample(x, t_ns), out);
    ASSERT_EQ(st, Status::kOk) << n;
    ASSERT_FALSE(out.saturated);
    const Measured m = measure(w, x, out.torque_B_Nm, kFdStep_s);
    const Vec3 mu = theorem1_mu(p, m.q_B, m.q_B_dot);
    const Vec3 err = perp(m.q_B, m.q_B_ddot) - perp(m.q_B, mu);
    const double tol = kRelTol * perp(m.q_B, mu).norm() + kAbsTol;
    EXPECT_LE(err.norm(), tol) << "case " << n << " ground " << ground << ": q̈⊥ "
                               << perp(m.q_B, m.q_B_ddot).transpose() << " μ⊥ "
                               << perp(m.q_B, mu).transpose();
    // The radial part is the unit norm's: q_Bᵀ q̈_B = −‖q̇_B‖² (a check of the differences).
    EXPECT_NEAR(m.q_B.dot(m.q_B_ddot), -m.q_B_dot.squaredNorm(),
                kRelTol * m.q_B_ddot.norm() + kAbsTol);
    worst = std::max(worst, err.norm() / perp(m.q_B, mu).norm());
    if (spin_damping > 0.0) {
      // The inertial spin decays as ṡ = −k s (docs/errata.md, "Spin about q_B").
      const double s = spin_inertial(w, x);
      EXPECT_NEAR(m.spin_I_dot, -spin_damping * s, 1e-7 * std::fabs(spin_damping * s) + 1e-14)
          << n;
      worst_spin = std::max(worst_spin, std::fabs(m.spin_I_dot + spin_damping * s));
    }
  }
  std::printf("  Theorem 1 (%s, spin damping %.2f): worst |q̈⊥ − μ⊥|/|μ⊥| = %.2e%s",
              ground ? "ground station, R = G" : "inertial target, R = I", spin_damping, worst,
              spin_damping > 0.0 ? "" : "\n");
  if (spin_damping > 0.0) std::printf(", worst |ṡ + k s| = %.2e rad/s²\n", worst_spin);
}

TEST(CoreLaws, Theorem1TorqueGivesTheCommandedMuInTheTrueDynamics) {
  for (const bool ground : {false, true}) {
    for (const double k : {0.0, 0.05}) check_theorem1(ground, k);
  }
}

// ---- Theorem 2 (83) ----------------------------------------------------------------------

// The energy-optimal x(t) of ẍ = τ between (q0, q̇0) at t0 and (q1, q̇1) at t1 is the cubic
// Hermite interpolant (written here in the Hermite basis, not as (67)–(73)); q̂ = x/‖x‖ and
// its derivatives by finite differences of that function.
struct TestPlan {
  double t0, T;
  Vec3 q0, qd0, q1, qd1;
  Vec3 x(double t) const {
    const double s = (t - t0) / T, s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * q0 + (s3 - 2 * s2 + s) * T * qd0 + (-2 * s3 + 3 * s2) * q1 +
           (s3 - s2) * T * qd1;
  }
  Vec3 qhat(double t) const { return x(t) / x(t).norm(); }
};

void check_theorem2(bool ground, double spin_damping) {
  ControllerParams p = example_params(ground);
  p.torque_limit_B_Nm = Vec3::Constant(100.0);
  p.spin_damping_per_s = spin_damping;
  const World w = make_world(p);
  const double t1 = 1000.0;
  Rng rng(ground ? 0x7e03 : 0x7e04);
  double worst = 0.0, worst_printed = 1e300;
  for (int n = 0; n < 12; ++n) {
    // Plan at t0 = 0 from Example 2's state; the boundary seen by the test's kinematics.
    Truth x0 = example2_truth();
    Controller c;
    ASSERT_EQ(c.configure(p).status, Status::kOk);
    ASSERT_EQ(c.request_reorient(t1, kEB, Vec3::Zero()), Status::kOk);
    ControllerOutputs out;
    ASSERT_EQ(c.step(sample(x0, 0), out), Status::kOk);
    ASSERT_TRUE(c.plan().valid());
    ASSERT_EQ(c.plan().segments(), 1);
    const Measured m0 = measure(w, x0, out.torque_B_Nm, kFdStep_s);
    const TestPlan plan{0.0, t1, m0.q_B, m0.q_B_dot, kEB, Vec3::Zero()};

    // A later sample within the manoeuvre (the last one before t1 included): the body a few
    // degrees off the planned direction, with a rate near the planned one and a random spin.
    const std::int64_t k = n == 0 ? 9999 : static_cast<std::int64_t>(rng.uni(1.0, 9999.0));
    const std::int64_t t_ns = k * kPeriod_ns;
    const double t = acs::seconds_from_ns(t_ns);
    Truth x = propagate(w, x0, Vec3::Zero(), t, 60);
    x.t_s = t;
    auto qh = [&](double s) { return plan.qhat(s); };
    const Vec3 qhat = plan.qhat(t), qhat_dot = fd1(qh, t, 1.0), uhat = fd2(qh, t, 1.0);
    const Vec3 v = (qhat + 0.03 * rng.unit3()).normalized();  // the wanted q_B
    // Λ_IB = Λ_IB(x) ∘ δ with δ turning v onto the current q_B: then Λ̃ ∘ q_I ∘ Λ = v.
    const Vec3 qb = q_body(w, x);
    const Vec3 axis = v.cross(qb);
    const double ang = std::atan2(axis.norm(), v.dot(qb));
    const Vec3 ax = axis / axis.norm();
    const TQ delta{std::cos(ang / 2), std::sin(ang / 2) * ax.x(), std::sin(ang / 2) * ax.y(),
                   std::sin(ang / 2) * ax.z()};
    x.l_IB = mul(x.l_IB, delta);
    ASSERT_LT((q_body(w, x) - v).norm(), 1e-12);
    x.w_BI_B = v.cross(qhat_dot) + rng.uni(-1e-3, 1e-3) * v + rng.vec3(-2e-5, 2e-5);

    ASSERT_EQ(c.step(sample(x, t_ns), out), Status::kOk) << n;
    ASSERT_TRUE(out.plan_active) << "t = " << t;
    ASSERT_FALSE(out.saturated);
    const Measured m = measure(w, x, out.torque_B_Nm, kFdStep_s);
    // (83): μ_B = −K1 (q_B − q̂_B) − K2 (q̇_B − dq̂_B/dt) + û.
    const Vec3 mu = -p.tracking.k1.cwiseProduct(m.q_B - qhat) -
                    p.tracking.k2.cwiseProduct(m.q_B_dot - qhat_dot) + uhat;
    const Vec3 err = perp(m.q_B, m.q_B_ddot) - perp(m.q_B, mu);
    const double tol = kRelTol * perp(m.q_B, mu).norm() + kAbsTol;
    EXPECT_LE(err.norm(), tol) << "case " << n << " t " << t << ": q̈⊥ "
                               << perp(m.q_B, m.q_B_ddot).transpose() << " μ⊥ "
                               << perp(m.q_B, mu).transpose();
    worst = std::max(worst, err.norm() / perp(m.q_B, mu).norm());
    // The printed (75) (+ dû/dt instead of + û) is not what the loop does: its μ differs from
    // the measured q̈⊥ by ~‖û‖, far beyond the tolerance.
    const Vec3 uhat_dot = (fd2(qh, t + 1.0, 1.0) - fd2(qh, t - 1.0, 1.0)) / 2.0;
    const Vec3 mu_printed = mu - uhat + uhat_dot;
    const double err_printed = (perp(m.q_B, m.q_B_ddot) - perp(m.q_B, mu_printed)).norm();
    EXPECT_GT(err_printed, 100.0 * tol) << n;
    worst_printed = std::min(worst_printed, err_printed / tol);
    if (spin_damping > 0.0) {
      const double s = spin_inertial(w, x);
      EXPECT_NEAR(m.spin_I_dot, -spin_damping * s, 1e-7 * std::fabs(spin_damping * s) + 1e-14)
          << n;
    }
  }
  std::printf("  Theorem 2 (%s, spin damping %.2f): worst |q̈⊥ − μ⊥|/|μ⊥| = %.2e; the printed "
              "(75) misses by at least %.0f× the tolerance\n",
              ground ? "ground station, R = G" : "inertial target, R = I", spin_damping, worst,
              worst_printed);
}

TEST(CoreLaws, Theorem2TorqueGivesTheCommandedMuInTheTrueDynamics) {
  for (const bool ground : {false, true}) {
    for (const double k : {0.0, 0.05}) check_theorem2(ground, k);
  }
}

// ---- The t1 boundary ---------------------------------------------------------------------

// Example 2 (t0 = 0, q_B(t1) = e_B, q̇_B(t1) = 0) flown in closed loop against the test's
// rigid body at 10 Hz with a zero-order hold of the torque, for t1 on the sample grid; Ψ
// from q_B(t1) 100 s after t1.
double psi_after_t1(double t1_s, double after_s) {
  const ControllerParams p = example_params(false);
  const World w = make_world(p);
  Controller c;
  EXPECT_EQ(c.configure(p).status, Status::kOk);
  EXPECT_EQ(c.request_reorient(t1_s, kEB, Vec3::Zero()), Status::kOk);
  Truth x = example2_truth();
  const std::int64_t end = std::llround((t1_s + after_s) * 10.0);
  for (std::int64_t k = 0; k < end; ++k) {
    ControllerOutputs out;
    c.step(sample(x, k * kPeriod_ns), out);
    x = propagate(w, x, out.torque_B_Nm, 0.1, 1);
    x.t_s = acs::seconds_from_ns((k + 1) * kPeriod_ns);
  }
  return angle(q_body(w, x), kEB);
}

TEST(CoreLaws, TheHoldAfterT1IsEquallyGoodForEveryT1) {
  // Sample times are integer ns; t1 is a decimal. The controller used the plan for t <= t1
  // with t = t_ns · 1e-9, which rounds up for ~40 % of times (10^12 ns → 1000.0000000000001):
  // for t1 = 1000.0 the sample at t1 held q_B(t1), for t1 = 1000.1 or 1000.2 it came out equal
  // to t1 and used the plan's point at t1, whose feed-forward û(t1) ≠ 0 was then held for one
  // period past t1 (Ψ 100 s later 2.0e-4° instead of 1.6e-6°).
  std::vector<double> t1s;
  for (int k = 0; k <= 2000; k += 7) t1s.push_back((9000 + k) / 10.0);  // 900.0 … 1099.9
  for (const char* s : {"1000.0", "1000.1", "1000.2", "1000.3", "999.9"}) {
    t1s.push_back(std::strtod(s, nullptr));
  }
  double best = 1e300, worst = 0.0, worst_t1 = 0.0;
  std::vector<double> psi;
  for (const double t1 : t1s) {
    const double v = psi_after_t1(t1, 100.0);
    psi.push_back(v);
    best = std::min(best, v);
    if (v > worst) {
      worst = v;
      worst_t1 = t1;
    }
  }
  std::printf("  Ψ(t1 + 100 s) over %zu values of t1 in [900, 1100] s: best %.3e°, worst %.3e° "
              "(t1 = %.1f s), 1000.1 s: %.3e°, 1000.2 s: %.3e°\n",
              t1s.size(), best / kDeg, worst / kDeg, worst_t1, psi[psi.size() - 4] / kDeg,
              psi[psi.size() - 3] / kDeg);
  // Every t1 alike: within a factor 3 of the best, and below 1e-5° (the hold of a clean
  // boundary leaves ~1.6e-6°; one period of û(t1) leaves ~2e-4°).
  for (std::size_t i = 0; i < t1s.size(); ++i) {
    EXPECT_LE(psi[i], 3.0 * best) << "t1 = " << t1s[i];
    EXPECT_LE(psi[i], 1e-5 * kDeg) << "t1 = " << t1s[i];
  }
}

// The plan is used for samples before t1 only: the last one before t1 tracks it, the one at t1
// holds q_B(t1) (Theorem 1: no feed-forward, time to go 0).
TEST(CoreLaws, ThePlanIsUsedForSamplesBeforeT1Only) {
  for (const char* s : {"1000.0", "1000.1", "1000.2", "900.7", "1099.9"}) {
    const double t1 = std::strtod(s, nullptr);
    const std::int64_t k1 = std::llround(t1 * 10.0);  // the sample index of t1
    const ControllerParams p = example_params(false);
    Controller c;
    ASSERT_EQ(c.configure(p).status, Status::kOk);
    ASSERT_EQ(c.request_reorient(t1, kEB, Vec3::Zero()), Status::kOk);
    const Truth x = example2_truth();  // the state does not matter here
    ControllerOutputs out;
    ASSERT_EQ(c.step(sample(x, 0), out), Status::kOk);
    ASSERT_EQ(c.step(sample(x, (k1 - 1) * kPeriod_ns), out), Status::kOk);
    EXPECT_TRUE(out.plan_active) << s;
    EXPECT_GT(out.time_to_go_s, 0.0) << s;
    ASSERT_EQ(c.step(sample(x, k1 * kPeriod_ns), out), Status::kOk);
    EXPECT_FALSE(out.plan_active) << "t1 = " << s << ": the plan used at t1";
    EXPECT_EQ(out.time_to_go_s, 0.0) << s;
    // Theorem 1 towards q_B(t1) (= e_B in Example 2): μ = −K1 (q_B − q_B(t1)) − K2 q̇_B, with
    // q̇_B = −ω × q_B for an inertial target.
    const Vec3 q = q_body(make_world(p), x);
    const Vec3 mu = theorem1_mu(p, q, -x.w_BI_B.cross(q));
    EXPECT_LT((out.mu_B - mu).norm(), 1e-15) << s;
  }
}

// Sample time to seconds: the same double as the decimal the time is written in.
TEST(CoreLaws, SampleTimeInSecondsIsTheDecimal) {
  char buf[48];
  for (std::int64_t k = 0; k <= 200'000; ++k) {
    const std::int64_t t_ns = k * kPeriod_ns + (k % 3 == 0 ? 0 : k % 1000);  // grid and off-grid
    std::snprintf(buf, sizeof buf, "%lld.%09lld", static_cast<long long>(t_ns / 1'000'000'000),
                  static_cast<long long>(t_ns % 1'000'000'000));
    ASSERT_EQ(acs::seconds_from_ns(t_ns), std::strtod(buf, nullptr)) << buf;
  }
  // Three years into a mission, on the 0.1 s grid (t_ns is still exact as a double there).
  for (std::int64_t k = 0; k <= 20'000; ++k) {
    const std::int64_t t_ns = 100'000'000'000'000'000 + k * kPeriod_ns;
    std::snprintf(buf, sizeof buf, "%lld.%09lld", static_cast<long long>(t_ns / 1'000'000'000),
                  static_cast<long long>(t_ns % 1'000'000'000));
    ASSERT_EQ(acs::seconds_from_ns(t_ns), std::strtod(buf, nullptr)) << buf;
  }
}

// ---- Spin about q_B ----------------------------------------------------------------------

// Example 1 (ground station, R = G) in closed loop for 1500 s.
struct SpinRun {
  double spin_I = 0.0, spin_G = 0.0, psi = 0.0;
};
SpinRun example1_spin(double k) {
  ControllerParams p = example_params(true);
  p.spin_damping_per_s = k;
  const World w = make_world(p);
  Controller c;
  EXPECT_EQ(c.configure(p).status, Status::kOk);
  Truth x = example1_truth();
  for (std::int64_t i = 0; i < 15000; ++i) {
    ControllerOutputs out;
    EXPECT_EQ(c.step(sample(x, i * kPeriod_ns), out), Status::kOk);
    x = propagate(w, x, out.torque_B_Nm, 0.1, 1);
    x.t_s = acs::seconds_from_ns((i + 1) * kPeriod_ns);
  }
  return {spin_inertial(w, x), spin_greenwich(w, x), angle(q_body(w, x), p.e_B)};
}

TEST(CoreLaws, SpinDampingDrivesTheInertialSpinAboutQBToZero) {
  const SpinRun off = example1_spin(0.0);
  const SpinRun on = example1_spin(0.02);
  std::printf("  Example 1 at 1500 s: spin q_Bᵀω_BI %+.3e rad/s (damping off), %+.3e rad/s "
              "(k = 0.02/s); q_Bᵀω_BG %+.3e, %+.3e rad/s; Ψ %.2e°, %.2e°\n",
              off.spin_I, on.spin_I, off.spin_G, on.spin_G, off.psi / kDeg, on.psi / kDeg);
  // Off (the paper's law): a spin of the order of 1e-5 rad/s persists.
  EXPECT_GT(std::fabs(off.spin_I), 1e-5);
  // On: the inertial spin is gone (e^{−0.02·1500} of the initial 6e-4 rad/s, plus the hold)...
  EXPECT_LT(std::fabs(on.spin_I), 1e-9);
  // ...while the spin relative to G is then −q_Bᵀω_GI, of the order of the Earth rate.
  EXPECT_GT(std::fabs(on.spin_G), 1e-5);
  // Pointing is not disturbed.
  EXPECT_LT(on.psi, 1e-3 * kDeg);
  EXPECT_LT(std::fabs(on.psi - off.psi), 1e-4 * kDeg);
}

}  // namespace
