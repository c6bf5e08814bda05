// SPDX-License-Identifier: Apache-2.0
// Core math, part 2: the unit-vector derivatives (A1)/(A2) and the dynamic model of vector
// motion (20)–(33), each against an independent computation:
//  - (A1)/(A2) against finite differences of ξ(t)/‖ξ(t)‖;
//  - vector_state (20)–(24) against finite differences of a closed-form true motion
//    q_B(t) = Λ̃_RB(t) ∘ q_R(t) ∘ Λ_RB(t) (the closed form is itself checked against an odeint
//    integration of Λ̇ = ½ Λ ∘ ω_B^BR);
//  - torque_for (33) applied in the TRUE rigid-body dynamics (Euler's equation + quaternion
//    kinematics of body and reference frame), with q̈_B obtained (a) analytically from rotation
//    matrices, C̈ q_R + 2 Ċ q̇_R + C q̈_R, and (b) by finite differences of an odeint
//    propagation with the torque held constant.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdio>
#include <limits>

#include "acs/limits.hpp"
#include "acs/unit_vector.hpp"
#include "acs/vector_model.hpp"
#include "core_test_support.hpp"

namespace {

using namespace core_test;
using acs::Mat3;
using acs::Quat;
using acs::Status;
using acs::Vec3;
namespace odeint = boost::numeric::odeint;

// A smooth unit vector in spherical coordinates with closed-form derivatives:
// q = (cosθ cosφ, cosθ sinφ, sinθ), θ(t) = a0 + a1 t + a2 t² + A sin(W t), φ = b0 + b1 t + b2 t².
struct SphericalTarget {
  double a0 = 0.3, a1 = 0.0, a2 = 0.0, A = 0.2, W = 0.5;
  double b0 = 1.0, b1 = 0.3, b2 = -0.02;
  acs::TargetInRef at(double t) const {
    const double th = a0 + a1 * t + a2 * t * t + A * std::sin(W * t);
    const double thd = a1 + 2 * a2 * t + A * W * std::cos(W * t);
    const double thdd = 2 * a2 - A * W * W * std::sin(W * t);
    const double ph = b0 + b1 * t + b2 * t * t;
    const double phd = b1 + 2 * b2 * t;
    const double phdd = 2 * b2;
    const double ct = std::cos(th), st = std::sin(th), cp = std::cos(ph), sp = std::sin(ph);
    const Vec3 q(ct * cp, ct * sp, st);
    const Vec3 q_t(-st * cp, -st * sp, ct);
    const Vec3 q_p(-ct * sp, ct * cp, 0);
    const Vec3 q_tt(-ct * cp, -ct * sp, -st);
    const Vec3 q_pp(-ct * cp, -ct * sp, 0);
    const Vec3 q_tp(st * sp, -st * cp, 0);
    acs::TargetInRef r;
    r.q_R = q;
    r.q_R_dot = q_t * thd + q_p * phd;
    r.q_R_ddot = q_tt * thd * thd + 2.0 * q_tp * thd * phd + q_pp * phd * phd + q_t * thdd +
                 q_p * phdd;
    return r;
  }
};

// =========================================================================================
// (A1)/(A2): unit_vector_motion
// =========================================================================================
struct XiSample {
  Vec3 x, xd, xdd;
};
XiSample xi_of(double t) {
  XiSample r;
  r.x = Vec3(1.5 + 0.3 * std::sin(1.1 * t), 0.5 * t * t - t + 0.2 * std::cos(2 * t),
             2 + 0.1 * t * t * t - 0.4 * t);
  r.xd = Vec3(0.33 * std::cos(1.1 * t), t - 1 - 0.4 * std::sin(2 * t), 0.3 * t * t - 0.4);
  r.xdd = Vec3(-0.363 * std::sin(1.1 * t), 1 - 0.8 * std::cos(2 * t), 0.6 * t);
  return r;
}

TEST(CoreUnitVector, DerivativesMatchFiniteDifferencesOfNormalizedVector) {
  const double h = 1e-3;
  for (double t : {-1.3, 0.0, 0.7, 2.1, 3.4, 5.0}) {
    auto q_of = [](double tt) -> Vec3 {
      const Vec3 x = xi_of(tt).x;
      return x / x.norm();
    };
    auto d_of = [](double tt) -> Vec3 { return Vec3(xi_of(tt).x.norm(), 0, 0); };
    // The same motion with ξ in other units (×1e7): the direction is unit-free.
    for (double unit : {1.0, 1e7, 1e-5}) {
      const XiSample s = xi_of(t);
      acs::UnitVectorMotion m;
      ASSERT_EQ(acs::unit_vector_motion(unit * s.x, unit * s.xd, unit * s.xdd, m), Status::kOk);
      EXPECT_TRUE(near_rel(m.q, q_of(t), 1e-15)) << t;
      EXPECT_TRUE(near_rel(m.q_dot, fd1(q_of, t, h), 1e-9)) << "t=" << t << " unit=" << unit;
      EXPECT_TRUE(near_rel(m.q_ddot, fd2(q_of, t, h), 1e-7)) << "t=" << t << " unit=" << unit;
      EXPECT_NEAR(m.delta, unit * s.x.norm(), 1e-14 * unit * s.x.norm());
      EXPECT_NEAR(m.delta_dot, unit * fd1(d_of, t, h).x(), 1e-9 * unit * s.xd.norm());
      // Identities of a unit vector: qᵀq̇ = 0, qᵀq̈ = −‖q̇‖².
      EXPECT_NEAR(m.q.dot(m.q_dot), 0.0, 1e-15 * unit * s.xd.norm() / m.delta);
      EXPECT_NEAR(m.q.dot(m.q_ddot), -m.q_dot.squaredNorm(), 1e-14 * m.q_ddot.norm());
    }
  }
}

TEST(CoreUnitVector, RejectsZeroAndNonFiniteInputsAndLeavesOutputUntouched) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  acs::UnitVectorMotion sentinel;
  sentinel.q = Vec3(0.6, 0.8, 0.0);
  sentinel.q_dot = Vec3(1, 2, 3);
  sentinel.q_ddot = Vec3(4, 5, 6);
  sentinel.delta = 7.0;
  sentinel.delta_dot = 8.0;
  auto unchanged = [&](const acs::UnitVectorMotion& m) {
    return m.q == sentinel.q && m.q_dot == sentinel.q_dot && m.q_ddot == sentinel.q_ddot &&
           m.delta == sentinel.delta && m.delta_dot == sentinel.delta_dot;
  };
  const Vec3 one = Vec3(1, 2, 3);
  for (const Vec3& zero : {Vec3(Vec3::Zero()), Vec3(1e-13, 0, 0), Vec3(0, -3e-13, 5e-13)}) {
    acs::UnitVectorMotion m = sentinel;
    EXPECT_EQ(acs::unit_vector_motion(zero, one, one, m), Status::kZeroVector);
    EXPECT_TRUE(unchanged(m));
  }
  for (int arg = 0; arg < 3; ++arg) {
    for (double bad : {nan, inf, -inf}) {
      for (int c = 0; c < 3; ++c) {
        Vec3 v[3] = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
        v[arg][c] = bad;
        acs::UnitVectorMotion m = sentinel;
        EXPECT_EQ(acs::unit_vector_motion(v[0], v[1], v[2], m), Status::kNonFinite)
            << "arg " << arg << " comp " << c;
        EXPECT_TRUE(unchanged(m));
      }
    }
  }
}

// Contract check: for any FINITE input the function either reports an error or returns a
// unit q and finite derivatives. Eigen's norm()/squaredNorm() overflow for components above
// ~1.3e154 (sqrt(DBL_MAX)); the core then returns kOk with q = 0, or with NaN/Inf in q̈.
TEST(CoreUnitVector, LargeFiniteInputNeverReturnsOkWithNonUnitOrNonFiniteOutput) {
  struct Case {
    const char* what;
    Vec3 xi, xi_dot, xi_ddot;
  };
  const Case cases[] = {
      {"xi = (1e200, 0, 0)", Vec3(1e200, 0, 0), Vec3::Zero(), Vec3::Zero()},
      {"xi = (1e155, 1e155, 0)", Vec3(1e155, 1e155, 0), Vec3::Zero(), Vec3::Zero()},
      {"xi_dot = (0, 1e160, 0)", Vec3(1, 0, 0), Vec3(0, 1e160, 0), Vec3::Zero()},
  };
  for (const Case& c : cases) {
    acs::UnitVectorMotion m;
    const Status st = acs::unit_vector_motion(c.xi, c.xi_dot, c.xi_ddot, m);
    if (st == Status::kOk) {
      EXPECT_NEAR(m.q.norm(), 1.0, 1e-12)
          << c.what << ": q = " << m.q.transpose() << " returned with kOk";
      EXPECT_TRUE(m.q_dot.allFinite() && m.q_ddot.allFinite() && std::isfinite(m.delta) &&
                  std::isfinite(m.delta_dot))
          << c.what << ": q_dot = " << m.q_dot.transpose() << ", q_ddot = "
          << m.q_ddot.transpose() << ", delta = " << m.delta << " returned with kOk";
    }
  }
}

// =========================================================================================
// vector_state (20)–(24) against a closed-form true motion
// =========================================================================================
// Λ_RB(t) = Λc ∘ exp(n1 φ1(t)/2) ∘ exp(n2 φ2(t)/2): a genuinely time-varying ω_B^BR(t).
struct ClosedFormAttitude {
  TQ lc;
  Vec3 n1, n2;
  double phi1(double t, int d) const {
    if (d == 0) return 0.4 + 0.25 * t + 0.1 * std::sin(0.9 * t);
    if (d == 1) return 0.25 + 0.09 * std::cos(0.9 * t);
    return -0.081 * std::sin(0.9 * t);
  }
  double phi2(double t, int d) const {
    if (d == 0) return -0.7 + 0.12 * t + 0.03 * t * t;
    if (d == 1) return 0.12 + 0.06 * t;
    return 0.06;
  }
  // exp(n φ/2) and its first two time derivatives.
  static void expd(const Vec3& n, double p, double pd, double pdd, TQ& e, TQ& ed, TQ& edd) {
    const double c = std::cos(p / 2), s = std::sin(p / 2);
    e = {c, s * n.x(), s * n.y(), s * n.z()};
    const TQ de{-s, c * n.x(), c * n.y(), c * n.z()};      // d e / d(φ/2)
    const TQ dde{-c, -s * n.x(), -s * n.y(), -s * n.z()};  // d² e / d(φ/2)²
    ed = scale(de, pd / 2);
    edd = add(scale(de, pdd / 2), scale(dde, (pd / 2) * (pd / 2)));
  }
  void eval(double t, TQ& l, TQ& ld, TQ& ldd) const {
    TQ a, ad, add_, b, bd, bdd;
    expd(n1, phi1(t, 0), phi1(t, 1), phi1(t, 2), a, ad, add_);
    expd(n2, phi2(t, 0), phi2(t, 1), phi2(t, 2), b, bd, bdd);
    l = mul(lc, mul(a, b));
    ld = mul(lc, add(mul(ad, b), mul(a, bd)));
    ldd = mul(lc, add(add(mul(add_, b), scale(mul(ad, bd), 2.0)), mul(a, bdd)));
  }
  TQ lambda(double t) const {
    TQ l, ld, ldd;
    eval(t, l, ld, ldd);
    return l;
  }
  // Λ̇ = ½ Λ ∘ ω  ⇒  ω = 2 vec(Λ̃ ∘ Λ̇);  ω̇ = 2 vec(Λ̃ ∘ Λ̈) (Λ̃̇ ∘ Λ̇ is a scalar).
  Vec3 omega(double t) const {
    TQ l, ld, ldd;
    eval(t, l, ld, ldd);
    return 2.0 * vec(mul(conj(l), ld));
  }
  Vec3 omega_dot(double t) const {
    TQ l, ld, ldd;
    eval(t, l, ld, ldd);
    return 2.0 * vec(mul(conj(l), ldd));
  }
};

ClosedFormAttitude make_attitude(Rng& rng) {
  ClosedFormAttitude a;
  a.lc = rng.unit_quat();
  a.n1 = rng.unit3();
  a.n2 = rng.unit3();
  return a;
}

TEST(CoreVectorModel, ClosedFormAttitudeAgreesWithOdeintIntegrationOfKinematics) {
  // Self-check of the test's true motion: integrating Λ̇ = ½ Λ ∘ ω_B^BR(t) reproduces Λ_RB(t).
  Rng rng(0x5eed1001);
  const ClosedFormAttitude att = make_attitude(rng);
  using State = std::array<double, 4>;
  auto sys = [&](const State& x, State& dxdt, double t) {
    const TQ d = scale(mul(TQ{x[0], x[1], x[2], x[3]}, pure(att.omega(t))), 0.5);
    dxdt = {d.w, d.x, d.y, d.z};
  };
  const TQ l0 = att.lambda(0.0);
  State x = {l0.w, l0.x, l0.y, l0.z};
  odeint::integrate_adaptive(
      odeint::make_controlled<odeint::runge_kutta_fehlberg78<State>>(1e-13, 1e-13), sys, x,
      0.0, 6.0, 1e-3);
  const TQ l6 = att.lambda(6.0);
  EXPECT_NEAR(x[0], l6.w, 1e-10);
  EXPECT_NEAR(x[1], l6.x, 1e-10);
  EXPECT_NEAR(x[2], l6.y, 1e-10);
  EXPECT_NEAR(x[3], l6.z, 1e-10);
  // and ω̇ is the derivative of ω.
  for (double t : {0.5, 3.0}) {
    EXPECT_TRUE(near_rel(att.omega_dot(t), fd1([&](double s) { return att.omega(s); }, t, 1e-3),
                         1e-9));
  }
}

TEST(CoreVectorModel, VectorStateMatchesFiniteDifferencesOfTrueMotion) {
  Rng rng(0x5eed1002);
  const double h = 1e-3;
  for (int trial = 0; trial < 5; ++trial) {
    const ClosedFormAttitude att = make_attitude(rng);
    SphericalTarget tgt;
    tgt.a0 = rng.uni(-1, 1);
    tgt.a1 = rng.uni(-0.1, 0.1);
    tgt.A = rng.uni(0, 0.3);
    tgt.W = rng.uni(0.2, 1.0);
    tgt.b0 = rng.uni(-3, 3);
    tgt.b1 = rng.uni(-0.4, 0.4);
    tgt.b2 = rng.uni(-0.05, 0.05);
    // Test self-check: the closed-form target derivatives.
    EXPECT_TRUE(near_rel(tgt.at(1.0).q_R_dot, fd1([&](double s) { return tgt.at(s).q_R; }, 1.0, h),
                         1e-9));
    EXPECT_TRUE(near_rel(tgt.at(1.0).q_R_ddot,
                         fd2([&](double s) { return tgt.at(s).q_R; }, 1.0, h), 1e-7));
    // Reference-frame motion (any): it enters ω_B^BI only.
    const Vec3 w_ri0 = rng.vec3(-0.05, 0.05), w_ri1 = rng.vec3(-0.01, 0.01);

    auto q_B_true = [&](double t) -> Vec3 {
      return sandwich_to_body(att.lambda(t), tgt.at(t).q_R);
    };
    for (double t : {0.0, 1.7, 4.2, 9.9}) {
      const TQ lam = att.lambda(t);
      const Vec3 w_BR = att.omega(t);
      acs::ReferenceFrameMotion frame;
      frame.omega_RI_R = w_ri0 + w_ri1 * t;
      frame.omega_RI_R_dot = w_ri1;
      const Vec3 w_RI_B = sandwich_to_body(lam, frame.omega_RI_R);
      const Vec3 w_BI = w_BR + w_RI_B;
      const acs::TargetInRef target = tgt.at(t);

      const acs::VectorState s = acs::vector_state(to_core(lam), w_BI, frame, target);

      EXPECT_TRUE(near_rel(s.q_B, q_B_true(t), 1e-14));
      EXPECT_TRUE(near_rel(s.omega_BR_B, w_BR, 1e-14));
      EXPECT_TRUE(near_rel(s.omega_RI_B, w_RI_B, 1e-14));
      EXPECT_TRUE(near_rel(s.omega_RI_dot_B, sandwich_to_body(lam, w_ri1), 1e-14));
      EXPECT_TRUE(near_rel(s.q_tilde_dot_B, sandwich_to_body(lam, target.q_R_dot), 1e-14));
      EXPECT_TRUE(near_rel(s.q_tilde_ddot_B, sandwich_to_body(lam, target.q_R_ddot), 1e-14));
      // (20)
      const Vec3 qd_fd = fd1(q_B_true, t, h);
      EXPECT_TRUE(near_rel(s.q_B_dot, qd_fd, 1e-9)) << "trial " << trial << " t=" << t;
      // Corrected (22): q̈_B = −ω̇_B^BR × q_B + p.
      const Vec3 qdd_fd = fd2(q_B_true, t, h);
      const Vec3 wdot_BR = att.omega_dot(t);
      EXPECT_TRUE(near_rel(-wdot_BR.cross(s.q_B) + s.p_B, qdd_fd, 1e-7))
          << "trial " << trial << " t=" << t;
      // Corrected (27): q_Bᵀ p = −‖q̇_B‖².
      EXPECT_NEAR(s.q_B.dot(s.p_B), -s.q_B_dot.squaredNorm(), 1e-14 * s.p_B.norm());
      EXPECT_NEAR(s.q_B.dot(s.p_B), -qd_fd.squaredNorm(), 1e-8 * qd_fd.squaredNorm());

      // replace_body_direction with the same direction reproduces (20) and (23).
      acs::VectorState r = s;
      acs::replace_body_direction(r, s.q_B);
      EXPECT_EQ(r.q_B_dot, s.q_B_dot);
      EXPECT_EQ(r.p_B, s.p_B);
    }
  }
}

// =========================================================================================
// torque_for (33) in the true dynamics
// =========================================================================================
struct RandomCase {
  Mat3 J;
  Vec3 w_BI;         // ω_B^BI at t = 0
  TQ l_IR0, l_RB0;   // Λ_IR(0), Λ_RB(0)
  Vec3 w_ri0, w_ri1; // ω_R^RI(t) = w_ri0 + w_ri1 t
  SphericalTarget tgt;
  Vec3 mu;
};

RandomCase make_case(Rng& rng) {
  RandomCase c;
  const Mat3 r = dcm_to_body(rng.unit_quat());
  const Vec3 d(rng.uni(50, 300), rng.uni(50, 300), rng.uni(50, 300));
  c.J = r * d.asDiagonal() * r.transpose();
  c.J = 0.5 * (c.J + c.J.transpose()).eval();
  c.w_BI = rng.vec3(-0.05, 0.05);
  c.l_IR0 = rng.unit_quat();
  c.l_RB0 = rng.unit_quat();
  c.w_ri0 = rng.vec3(-0.01, 0.01);
  c.w_ri1 = rng.vec3(-1e-3, 1e-3);
  c.tgt.a0 = rng.uni(-1.2, 1.2);
  c.tgt.a1 = rng.uni(-0.02, 0.02);
  c.tgt.a2 = rng.uni(-1e-3, 1e-3);
  c.tgt.A = rng.uni(0, 0.05);
  c.tgt.W = rng.uni(0.05, 0.2);
  c.tgt.b0 = rng.uni(-3, 3);
  c.tgt.b1 = rng.uni(-0.02, 0.02);
  c.tgt.b2 = rng.uni(-1e-3, 1e-3);
  c.mu = rng.vec3(-1e-3, 1e-3);
  return c;
}

acs::VectorState state_at_zero(const RandomCase& c, acs::ReferenceFrameMotion& frame) {
  frame.omega_RI_R = c.w_ri0;
  frame.omega_RI_R_dot = c.w_ri1;
  return acs::vector_state(to_core(c.l_RB0), c.w_BI, frame, c.tgt.at(0.0));
}

// Analytic, independent of (22)–(33): Euler's equation for ω̇_B^BI, the frame kinematics for
// ω̇_B^BR, and q_B = C_BR(t) q_R(t) differentiated twice with C' = −[ω_BR×] C.
struct TrueAccel {
  Vec3 w_BI_dot;
  Vec3 w_BR_dot;
  Vec3 q_B, q_B_dot, q_B_ddot;
};
TrueAccel true_accel(const RandomCase& c, const Vec3& M) {
  TrueAccel r;
  const Mat3 C = dcm_to_body(c.l_RB0);
  const Vec3 w_RI_B = C * c.w_ri0;
  const Vec3 w_BR = c.w_BI - w_RI_B;
  const Vec3 w_BI_dot = c.J.lu().solve(M - c.w_BI.cross(c.J * c.w_BI));
  // d/dt (C ω_R^RI) = Ċ ω_R^RI + C ω̇_R^RI = ω_RI_B × ω_BR + C ω̇_R^RI.
  r.w_BI_dot = w_BI_dot;
  r.w_BR_dot = w_BI_dot - (w_RI_B.cross(w_BR) + C * c.w_ri1);
  const Mat3 Cd = -skew(w_BR) * C;
  const Mat3 Cdd = -skew(r.w_BR_dot) * C - skew(w_BR) * Cd;
  const acs::TargetInRef t = c.tgt.at(0.0);
  r.q_B = C * t.q_R;
  r.q_B_dot = Cd * t.q_R + C * t.q_R_dot;
  r.q_B_ddot = Cdd * t.q_R + 2.0 * Cd * t.q_R_dot + C * t.q_R_ddot;
  return r;
}

// The paper's claim (13)+(14): q̈_B = u − ‖q̇_B‖² q_B with u = μ − (q_Bᵀμ) q_B.
Vec3 expected_q_ddot(const Vec3& q, const Vec3& q_dot, const Vec3& mu) {
  const Vec3 u = mu - q.dot(mu) * q;
  return u - q_dot.squaredNorm() * q;
}

TEST(CoreVectorModel, TorqueForRealizesMuInTrueDynamicsAnalytic) {
  Rng rng(0x5eed2001);
  double worst = 0.0, worst_wdot = 0.0, worst_inverse = 0.0, worst_u_perp = 0.0;
  for (int n = 0; n < 500; ++n) {
    const RandomCase c = make_case(rng);
    acs::ReferenceFrameMotion frame;
    const acs::VectorState s = state_at_zero(c, frame);
    const Vec3 M = acs::torque_for(c.J, c.w_BI, s, c.mu);
    const TrueAccel tr = true_accel(c, M);
    ASSERT_TRUE(near_rel(s.q_B, tr.q_B, 1e-14));
    ASSERT_TRUE(near_rel(s.q_B_dot, tr.q_B_dot, 1e-12));
    const Vec3 want = expected_q_ddot(tr.q_B, tr.q_B_dot, c.mu);
    worst = std::max(worst, (tr.q_B_ddot - want).norm() / want.norm());

    // (25) solved for ω̇_B^BR against Euler + frame kinematics.
    const Mat3 J_inv = c.J.inverse();
    const Vec3 wdot = acs::relative_acceleration_from_torque(c.J, J_inv, c.w_BI, s, M);
    worst_wdot = std::max(worst_wdot, (wdot - tr.w_BR_dot).norm() / tr.w_BR_dot.norm());

    // (30)∘(33) is the identity on u.
    const Vec3 u = acs::virtual_control(s.q_B, c.mu);
    const Vec3 u_back = acs::virtual_control_from_torque(c.J, J_inv, c.w_BI, s, M);
    worst_inverse = std::max(worst_inverse, (u_back - u).norm() / u.norm());
    // (12) q_Bᵀu = 0, and (14) is the projection of μ perpendicular to q_B.
    worst_u_perp = std::max(worst_u_perp, std::fabs(s.q_B.dot(u)) / c.mu.norm());
    EXPECT_TRUE(near_rel(u, c.mu - s.q_B.dot(c.mu) * s.q_B, 1e-14, 1e-18));
  }
  EXPECT_LE(worst, 1e-8);
  EXPECT_LE(worst_wdot, 1e-10);
  EXPECT_LE(worst_inverse, 1e-10);
  EXPECT_LE(worst_u_perp, 1e-15);
  std::printf("  analytic q̈_B rel err %.2e, ω̇_BR rel err %.2e, (30)∘(33) rel err %.2e\n", worst,
              worst_wdot, worst_inverse);
}

// An inertia tensor in principal axes through the diagonal overload (the controller's path for
// a diagonal J_B): the same torques as the full matrix, to the last bit.
TEST(CoreVectorModel, TorqueForDiagonalInertiaIsTheFullMatrixProduct) {
  Rng rng(0x5eed2002);
  for (int n = 0; n < 500; ++n) {
    const RandomCase c = make_case(rng);
    acs::ReferenceFrameMotion frame;
    const acs::VectorState s = state_at_zero(c, frame);
    const Vec3 d(rng.uni(1e-3, 300), rng.uni(1e-3, 300), rng.uni(1e-3, 300));
    const Mat3 J = d.asDiagonal();
    const Vec3 extra = n % 2 == 0 ? Vec3::Zero() : Vec3(rng.vec3(-1e-3, 1e-3));
    const Vec3 full = acs::torque_for(J, c.w_BI, s, c.mu, extra);
    const Vec3 diag = acs::torque_for(acs::Diag3(d), c.w_BI, s, c.mu, extra);
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(diag[i], full[i]) << n << " " << i;
    }
  }
}

double tr_spin(const TrueAccel& a, const Vec3& w_BI) { return a.q_B.dot(w_BI); }

TEST(CoreVectorModel, SpinDampingAlongQDoesNotChangeQddotButChangesSpin) {
  Rng rng(0x5eed2002);
  for (int n = 0; n < 200; ++n) {
    const RandomCase c = make_case(rng);
    acs::ReferenceFrameMotion frame;
    const acs::VectorState s = state_at_zero(c, frame);
    const double k = rng.uni(0.01, 1.0);
    const Vec3 extra = acs::spin_damping_acceleration(s, c.w_BI, k);
    const Vec3 M0 = acs::torque_for(c.J, c.w_BI, s, c.mu);
    const Vec3 M1 = acs::torque_for(c.J, c.w_BI, s, c.mu, extra);
    const TrueAccel a0 = true_accel(c, M0);
    const TrueAccel a1 = true_accel(c, M1);
    EXPECT_TRUE(near_rel(a1.q_B_ddot, a0.q_B_ddot, 1e-9));
    // The extra torque acts on the spin only: Δω̇_BR ∥ q_B...
    const Vec3 dw = a1.w_BR_dot - a0.w_BR_dot;
    EXPECT_LE(dw.cross(s.q_B).norm(), 1e-9 * dw.norm() + 1e-18);
    // ...and makes the inertial spin s = q_Bᵀ ω_B^BI decay as ṡ = −k s in the true dynamics
    // (ṡ = q̇_Bᵀ ω_B^BI + q_Bᵀ ω̇_B^BI, with the frame R turning: docs/errata.md).
    const double spin = tr_spin(a1, c.w_BI);
    EXPECT_NEAR(a1.q_B_dot.dot(c.w_BI) + a1.q_B.dot(a1.w_BI_dot), -k * spin,
                1e-9 * (std::fabs(k * spin) + a1.w_BI_dot.norm() * c.w_BI.norm()) + 1e-18)
        << n;
    // Without it the inertial spin is not damped (the frame R turns in these cases).
    EXPECT_GT(std::fabs(a0.q_B_dot.dot(c.w_BI) + a0.q_B.dot(a0.w_BI_dot) + k * spin),
              1e-6 * std::fabs(k * spin));
  }
}

// The same claim without any analytic derivative: propagate the true dynamics with odeint
// (attitude of B and of R, Euler's equation, torque held constant) and take finite
// differences of q_B(t) = Λ̃_RB(t) ∘ q_R(t) ∘ Λ_RB(t) around t = 0.
struct Propagated {
  const RandomCase& c;
  Vec3 M;
  using State = std::array<double, 11>;  // Λ_IB (4), ω_B^BI (3), Λ_IR (4)
  void operator()(const State& x, State& dxdt, double t) const {
    const TQ l_IB{x[0], x[1], x[2], x[3]};
    const Vec3 w(x[4], x[5], x[6]);
    const TQ l_IR{x[7], x[8], x[9], x[10]};
    const TQ d_IB = scale(mul(l_IB, pure(w)), 0.5);
    const Vec3 wd = c.J.lu().solve(M - w.cross(c.J * w));
    const TQ d_IR = scale(mul(l_IR, pure(c.w_ri0 + c.w_ri1 * t)), 0.5);
    dxdt = {d_IB.w, d_IB.x, d_IB.y, d_IB.z, wd.x(), wd.y(), wd.z(),
            d_IR.w, d_IR.x, d_IR.y, d_IR.z};
  }
  Vec3 q_B(double t_end) const {
    const TQ l_IB0 = mul(c.l_IR0, c.l_RB0);  // Λ_IB = Λ_IR ∘ Λ_RB
    State x = {l_IB0.w, l_IB0.x, l_IB0.y, l_IB0.z, c.w_BI.x(), c.w_BI.y(), c.w_BI.z(),
               c.l_IR0.w, c.l_IR0.x, c.l_IR0.y, c.l_IR0.z};
    odeint::runge_kutta_fehlberg78<State> stepper;
    const int steps = 8;
    const double dt = t_end / steps;
    double t = 0.0;
    for (int i = 0; i < steps && dt != 0.0; ++i, t += dt) stepper.do_step(*this, x, t, dt);
    TQ l_IB{x[0], x[1], x[2], x[3]};
    TQ l_IR{x[7], x[8], x[9], x[10]};
    l_IB = scale(l_IB, 1.0 / qnorm(l_IB));
    l_IR = scale(l_IR, 1.0 / qnorm(l_IR));
    const TQ l_RB = mul(conj(l_IR), l_IB);
    return sandwich_to_body(l_RB, c.tgt.at(t_end).q_R);
  }
};

TEST(CoreVectorModel, TorqueForRealizesMuInTrueDynamicsPropagated) {
  Rng rng(0x5eed2003);
  const double h = 0.05;
  double worst = 0.0;
  for (int n = 0; n < 40; ++n) {
    const RandomCase c = make_case(rng);
    acs::ReferenceFrameMotion frame;
    const acs::VectorState s = state_at_zero(c, frame);
    const double k = (n % 2 == 0) ? 0.0 : 0.5;  // every other case with spin damping
    const Vec3 extra = acs::spin_damping_acceleration(s, c.w_BI, k);
    const Propagated p{c, acs::torque_for(c.J, c.w_BI, s, c.mu, extra)};
    auto q_of = [&](double t) -> Vec3 { return p.q_B(t); };
    ASSERT_TRUE(near_rel(q_of(0.0), s.q_B, 1e-14));
    EXPECT_TRUE(near_rel(fd1(q_of, 0.0, h), s.q_B_dot, 1e-8)) << n;
    const Vec3 qdd_fd = fd2(q_of, 0.0, h);
    const Vec3 want = expected_q_ddot(s.q_B, s.q_B_dot, c.mu);
    EXPECT_TRUE(near_rel(qdd_fd, want, 1e-6)) << n;
    worst = std::max(worst, (qdd_fd - want).norm() / want.norm());
  }
  std::printf("  propagated q̈_B (FD) vs u − ‖q̇‖² q: worst rel err %.2e\n", worst);
}

}  // namespace
