// SPDX-License-Identifier: Apache-2.0
// Core math, part 4: Theorem 2's reorientation plan (61)–(80), with (66) and (73) as corrected
// in docs/errata.md.
// Checks: boundary conditions on x, ẋ and on q̂, dq̂/dt; ẋ, τ, dq̂/dt and û against finite
// differences of the plan's own x and q̂; the cubic against an independent Hermite cubic;
// delta_min against a brute-force dense search; rejections; near-antipodal repair.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "../support/example2_boundary.hpp"
#include "acs/reorientation.hpp"
#include "core_test_support.hpp"

namespace {

using namespace core_test;
using acs::BoundaryConditions;
using acs::CubicSegment;
using acs::PlanPoint;
using acs::PlannerLimits;
using acs::ReorientationPlan;
using acs::Status;
using acs::Vec3;
using acs::test::example2_boundary;

constexpr double kPi = std::numbers::pi;

PlanPoint at(const ReorientationPlan& p, double t) {
  PlanPoint pt;
  const Status st = p.evaluate(t, pt);
  EXPECT_EQ(st, Status::kOk) << "evaluate(" << t << ")";
  return pt;
}

// The four boundary conditions on x, ẋ (62)–(63) and on q̂, dq̂/dt.
void expect_boundary_conditions(const ReorientationPlan& p, const BoundaryConditions& bc) {
  const PlanPoint a = at(p, bc.t0_s);
  const PlanPoint b = at(p, bc.t1_s);
  const Vec3 q0 = bc.q_B_t0.normalized(), q1 = bc.q_B_t1.normalized();
  EXPECT_TRUE(near_rel(a.x, q0, 0, 1e-12));
  EXPECT_TRUE(near_rel(a.x_dot, bc.q_B_dot_t0, 0, 1e-12));
  EXPECT_TRUE(near_rel(b.x, q1, 0, 1e-12));
  EXPECT_TRUE(near_rel(b.x_dot, bc.q_B_dot_t1, 0, 1e-12));
  EXPECT_TRUE(near_rel(a.qhat_B, q0, 0, 1e-12));
  EXPECT_TRUE(near_rel(a.qhat_B_dot, bc.q_B_dot_t0, 0, 1e-12));
  EXPECT_TRUE(near_rel(b.qhat_B, q1, 0, 1e-12));
  EXPECT_TRUE(near_rel(b.qhat_B_dot, bc.q_B_dot_t1, 0, 1e-12));
  EXPECT_NEAR(a.delta, 1.0, 1e-12);
  EXPECT_NEAR(b.delta, 1.0, 1e-12);
}

// ẋ = d x/dt, τ = d ẋ/dt, dq̂/dt = d q̂/dt, û = d (dq̂/dt)/dt at t (stencil inside one segment).
void expect_derivatives_consistent(const ReorientationPlan& p, double t, double h) {
  const PlanPoint m = at(p, t);
  auto x = [&](double s) -> Vec3 { return at(p, s).x; };
  auto xd = [&](double s) -> Vec3 { return at(p, s).x_dot; };
  auto qh = [&](double s) -> Vec3 { return at(p, s).qhat_B; };
  auto qhd = [&](double s) -> Vec3 { return at(p, s).qhat_B_dot; };
  // x is a cubic and ẋ a quadratic: the 4th-order stencil is exact up to rounding.
  EXPECT_TRUE(near_rel(m.x_dot, fd1(x, t, h), 1e-9, 1e-15)) << t;
  EXPECT_TRUE(near_rel(m.tau, fd1(xd, t, h), 1e-8, 1e-17)) << t;
  EXPECT_TRUE(near_rel(m.qhat_B_dot, fd1(qh, t, h), 1e-8, 1e-15)) << t;
  EXPECT_TRUE(near_rel(m.uhat_B, fd1(qhd, t, h), 1e-6, 1e-15)) << t;
  EXPECT_NEAR(m.qhat_B.norm(), 1.0, 1e-15);
  EXPECT_NEAR(m.delta, m.x.norm(), 1e-15);
  EXPECT_TRUE(near_rel(m.qhat_B, m.x / m.x.norm(), 1e-15));
}

// Independent dense minimum of ‖x‖: fine grid, then ternary refinement around the best sample.
double brute_min_delta(const ReorientationPlan& p, int n = 400000) {
  const double t0 = p.t0_s(), t1 = p.t1_s();
  auto f = [&](double t) { return at(p, t).x.norm(); };
  double best = std::numeric_limits<double>::infinity();
  int kbest = 0;
  for (int k = 0; k <= n; ++k) {
    const double v = f(t0 + (t1 - t0) * k / n);
    if (v < best) {
      best = v;
      kbest = k;
    }
  }
  double lo = t0 + (t1 - t0) * std::max(0, kbest - 1) / n;
  double hi = t0 + (t1 - t0) * std::min(n, kbest + 1) / n;
  for (int it = 0; it < 200; ++it) {
    const double a = lo + (hi - lo) / 3, b = hi - (hi - lo) / 3;
    if (f(a) < f(b)) hi = b; else lo = a;
  }
  return std::min(best, f(0.5 * (lo + hi)));
}

// ---- Example 2 -----------------------------------------------------------------------------
TEST(CoreReorientation, Example2PlanMeetsBoundaryConditions) {
  const BoundaryConditions bc = example2_boundary();
  ReorientationPlan p;
  ASSERT_EQ(p.build(bc, PlannerLimits{}), Status::kOk);
  EXPECT_TRUE(p.valid());
  EXPECT_EQ(p.segments(), 1);
  EXPECT_EQ(p.t0_s(), 0.0);
  EXPECT_EQ(p.t1_s(), 1000.0);
  expect_boundary_conditions(p, bc);
  // Clamped outside [t0, t1].
  EXPECT_TRUE(near_rel(at(p, -50.0).x, at(p, 0.0).x, 0, 0));
  EXPECT_TRUE(near_rel(at(p, 1e6).x, at(p, 1000.0).x, 0, 0));
}

TEST(CoreReorientation, Example2DerivativesMatchFiniteDifferences) {
  ReorientationPlan p;
  ASSERT_EQ(p.build(example2_boundary(), PlannerLimits{}), Status::kOk);
  for (double t : {3.0, 100.0, 250.5, 500.0, 777.0, 996.0}) {
    expect_derivatives_consistent(p, t, 1.0);
  }
  // Sampled: unit q̂ and finite values.
  for (int k = 0; k <= 1000; ++k) {
    const PlanPoint m = at(p, k * 1.0);
    ASSERT_NEAR(m.qhat_B.norm(), 1.0, 1e-15);
    ASSERT_TRUE(m.uhat_B.allFinite());
  }
}

TEST(CoreReorientation, Example2DeltaMinMatchesBruteForce) {
  ReorientationPlan p;
  ASSERT_EQ(p.build(example2_boundary(), PlannerLimits{}), Status::kOk);
  const double brute = brute_min_delta(p);
  EXPECT_NEAR(p.delta_min(), brute, 1e-9);
  EXPECT_NEAR(at(p, p.t_delta_min_s()).x.norm(), p.delta_min(), 1e-15);
  std::printf("  Example 2: delta_min = %.15f at t = %.3f s (brute force %.15f)\n",
              p.delta_min(), p.t_delta_min_s(), brute);
}

// ---- The cubic segment against an independent Hermite cubic -------------------------------
TEST(CoreReorientation, CubicSegmentFitHitsRandomBoundaryStates) {
  std::mt19937_64 g(0x5eed4001);
  std::uniform_real_distribution<double> U(-1, 1);
  auto rv = [&](double s) { return Vec3(s * U(g), s * U(g), s * U(g)); };
  for (int n = 0; n < 500; ++n) {
    const double t0 = 100 * U(g);
    const double T = std::pow(10.0, 2.5 * (U(g) + 1.0)) * 0.3;  // 0.3 s … 30 000 s
    const Vec3 x0 = rv(2), x1 = rv(2), v0 = rv(3.0 / T), v1 = rv(3.0 / T);
    const CubicSegment c = CubicSegment::fit(t0, T, x0, v0, x1, v1);
    const double scale = x0.norm() + x1.norm() + T * (v0.norm() + v1.norm());
    Vec3 x, xd, tau;
    c.evaluate(t0, x, xd, tau);
    EXPECT_TRUE(near_rel(x, x0, 0, 1e-13 * scale));
    EXPECT_TRUE(near_rel(xd, v0, 0, 1e-13 * scale / T));
    c.evaluate(t0 + T, x, xd, tau);
    EXPECT_TRUE(near_rel(x, x1, 0, 1e-13 * scale)) << "T=" << T;
    EXPECT_TRUE(near_rel(xd, v1, 0, 1e-13 * scale / T)) << "T=" << T;
    // The cubic with these four boundary values is unique: the cubic Hermite interpolant.
    for (double s : {0.1, 0.37, 0.5, 0.81}) {
      const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
      const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
      const double d00 = 6 * s * s - 6 * s, d10 = 3 * s * s - 4 * s + 1;
      const double d01 = -6 * s * s + 6 * s, d11 = 3 * s * s - 2 * s;
      const double e00 = 12 * s - 6, e10 = 6 * s - 4, e01 = -12 * s + 6, e11 = 6 * s - 2;
      const Vec3 hx = h00 * x0 + h10 * T * v0 + h01 * x1 + h11 * T * v1;
      const Vec3 hxd = (d00 * x0 + d10 * T * v0 + d01 * x1 + d11 * T * v1) / T;
      const Vec3 hxdd = (e00 * x0 + e10 * T * v0 + e01 * x1 + e11 * T * v1) / (T * T);
      c.evaluate(t0 + s * T, x, xd, tau);
      EXPECT_TRUE(near_rel(x, hx, 0, 1e-13 * scale));
      EXPECT_TRUE(near_rel(xd, hxd, 0, 1e-13 * scale / T));
      EXPECT_TRUE(near_rel(tau, hxdd, 0, 1e-12 * scale / (T * T)));
    }
    // min_norm against a dense search.
    double dmin = 0, tmin = 0;
    c.min_norm(dmin, tmin);
    double brute = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 20000; ++k) {
      c.evaluate(t0 + T * k / 20000.0, x, xd, tau);
      brute = std::min(brute, x.norm());
    }
    EXPECT_LE(dmin, brute + 1e-12);
    c.evaluate(tmin, x, xd, tau);
    EXPECT_NEAR(x.norm(), dmin, 1e-14 * scale);
  }
}

// ---- min_norm: the exact minimum against brute force ---------------------------------------
// ‖x‖ of one segment on a grid of n + 1 times; every local minimum of the samples, and a
// given hint, refined by golden-section search within a grid step on each side (and the
// hint within hint_halfwidth). The lowest value seen anywhere.
struct DenseMin {
  double fine = std::numeric_limits<double>::infinity();  // the lowest value found
  double lowest_sample = std::numeric_limits<double>::infinity();
};
DenseMin dense_min(const CubicSegment& c, int n, double hint_s, double hint_halfwidth) {
  const double T = c.duration_s;
  auto f = [&](double s) {
    Vec3 x, xd, tau;
    c.evaluate(c.t0_s + s, x, xd, tau);
    return x.norm();
  };
  DenseMin r;
  auto golden = [&](double lo, double hi) {
    lo = std::max(lo, 0.0);
    hi = std::min(hi, T);
    constexpr double kInvPhi = 0.6180339887498949;
    double a = hi - kInvPhi * (hi - lo), b = lo + kInvPhi * (hi - lo);
    double fa = f(a), fb = f(b);
    for (int it = 0; it < 120; ++it) {
      if (fa < fb) {
        hi = b; b = a; fb = fa; a = hi - kInvPhi * (hi - lo); fa = f(a);
      } else {
        lo = a; a = b; fa = fb; b = lo + kInvPhi * (hi - lo); fb = f(b);
      }
    }
    r.fine = std::min({r.fine, fa, fb});
  };
  const double h = T / n;
  std::vector<double> v(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    v[static_cast<std::size_t>(k)] = f(h * k);
    r.lowest_sample = std::min(r.lowest_sample, v[static_cast<std::size_t>(k)]);
  }
  r.fine = r.lowest_sample;
  for (int k = 1; k < n; ++k) {
    const double m = v[static_cast<std::size_t>(k)];
    if (m <= v[static_cast<std::size_t>(k - 1)] && m <= v[static_cast<std::size_t>(k + 1)]) {
      golden(h * (k - 1), h * (k + 1));
    }
  }
  if (hint_halfwidth > 0.0) {
    golden(hint_s - hint_halfwidth, hint_s + hint_halfwidth);
  }
  return r;
}

// Random segments, a third of them general, two thirds built around a dip of known place and
// depth (down to 1e-7, mostly far narrower than the grid, a sixth through the origin): the
// minimum min_norm reports is attained (‖x‖ there equals it) and is no higher than any of
// the 20 001 samples, nor than any refined local minimum, within rounding; it equals the
// fine search within rounding.
TEST(CoreReorientation, MinNormIsExactAgainstDenseSearch) {
  std::mt19937_64 g(0x5eed4003);
  std::uniform_real_distribution<double> U(0, 1);
  auto unit = [&] {
    Vec3 v;
    do {
      v = Vec3(2 * U(g) - 1, 2 * U(g) - 1, 2 * U(g) - 1);
    } while (v.norm() < 0.1 || v.norm() > 1.0);
    return Vec3(v.normalized());
  };
  constexpr int kCases = 1500, kGrid = 20000;
  int narrow = 0;
  double worst_excess = 0.0;  // max (reported − fine search) / scale
  for (int n = 0; n < kCases; ++n) {
    const double t0 = 100.0 * (2 * U(g) - 1);
    const double T = std::pow(10.0, 5.0 * U(g));  // 1 s … 1e5 s
    Vec3 x0, v0, x1, v1;
    double hint = 0.0, hint_w = 0.0;
    if (n % 3 == 0) {
      x0 = 2.0 * unit();
      x1 = 2.0 * unit();
      v0 = unit() * (3.0 * U(g) / T);
      v1 = unit() * (3.0 * U(g) / T);
    } else {
      // x(s) = m + v τ + w τ² + z τ³ with τ = s − s*, v ⊥ m: ‖x‖ dips to about ‖m‖ at s*.
      const double s_star = T * (0.01 + 0.98 * U(g));
      const Vec3 m = n % 6 == 1 ? Vec3::Zero() : Vec3(unit() * std::pow(10.0, -7.0 + 6.0 * U(g)));
      Vec3 dir = unit();
      if (m.norm() > 0) {
        dir = (dir - dir.dot(m.normalized()) * m.normalized()).normalized();
      }
      const Vec3 v = dir * (std::pow(10.0, 2.0 * U(g)) / T);
      const Vec3 w = unit() * (U(g) / (T * T));
      const Vec3 z = unit() * (U(g) / (T * T * T));
      auto x_at = [&](double s) { const double u = s - s_star; return Vec3(m + v * u + w * (u * u) + z * (u * u * u)); };
      auto xd_at = [&](double s) { const double u = s - s_star; return Vec3(v + w * (2 * u) + z * (3 * u * u)); };
      x0 = x_at(0.0);
      v0 = xd_at(0.0);
      x1 = x_at(T);
      v1 = xd_at(T);
      hint = s_star;
      hint_w = std::max(4.0 * m.norm() / v.norm(), 1e-3 * T);
      if (4.0 * m.norm() / v.norm() < T / kGrid) {
        ++narrow;
      }
    }
    const CubicSegment c = CubicSegment::fit(t0, T, x0, v0, x1, v1);
    const double scale = c.x0.norm() + c.x0_dot.norm() * T + c.c2.norm() * T * T / 2 +
                         c.c1.norm() * T * T * T / 6;
    const double tol = 1e-14 * scale;
    double dmin = 0.0, tmin = 0.0;
    c.min_norm(dmin, tmin);
    ASSERT_TRUE(std::isfinite(dmin)) << "case " << n;
    ASSERT_GE(tmin, t0);
    ASSERT_LE(tmin, t0 + T);
    Vec3 x, xd, tau;
    c.evaluate(tmin, x, xd, tau);
    EXPECT_NEAR(x.norm(), dmin, tol) << "case " << n << ": attained where reported";
    const DenseMin b = dense_min(c, kGrid, hint, hint_w);
    EXPECT_LE(dmin, b.lowest_sample + tol) << "case " << n;
    EXPECT_LE(dmin, b.fine + tol) << "case " << n << ": a refined local minimum is lower";
    EXPECT_NEAR(dmin, b.fine, 1e-12 * scale) << "case " << n;
    worst_excess = std::max(worst_excess, (dmin - b.fine) / scale);
  }
  std::printf("  %d segments (%d with a dip narrower than the %d-sample grid): worst "
              "(min_norm - fine search) / scale %.2e\n",
              kCases, narrow, kGrid, worst_excess);
}

// ---- Rejections ----------------------------------------------------------------------------
TEST(CoreReorientation, BuildRejectsBadBoundaryConditions) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const PlannerLimits lim;
  struct Case {
    const char* what;
    BoundaryConditions bc;
    Status want;
  };
  std::vector<Case> cases;
  auto add = [&](const char* what, auto edit, Status want) {
    BoundaryConditions bc = example2_boundary();
    edit(bc);
    cases.push_back({what, bc, want});
  };
  add("t1 == t0", [](BoundaryConditions& b) { b.t1_s = b.t0_s; }, Status::kBadTimeSpan);
  add("t1 < t0", [](BoundaryConditions& b) { b.t1_s = -5.0; }, Status::kBadTimeSpan);
  add("too short", [](BoundaryConditions& b) { b.t1_s = 0.5; }, Status::kBadTimeSpan);
  add("too long", [](BoundaryConditions& b) { b.t1_s = 1e6; }, Status::kBadTimeSpan);
  add("q0 not unit", [](BoundaryConditions& b) { b.q_B_t0 *= 1.01; }, Status::kNotUnit);
  add("q1 not unit", [](BoundaryConditions& b) { b.q_B_t1 *= 0.9; }, Status::kNotUnit);
  add("q0 zero", [](BoundaryConditions& b) { b.q_B_t0.setZero(); }, Status::kZeroVector);
  add("q0 NaN", [=](BoundaryConditions& b) { b.q_B_t0.y() = nan; }, Status::kNonFinite);
  add("q1 Inf", [=](BoundaryConditions& b) { b.q_B_t1.z() = inf; }, Status::kNonFinite);
  add("q0dot NaN", [=](BoundaryConditions& b) { b.q_B_dot_t0.x() = nan; }, Status::kNonFinite);
  add("q1dot NaN", [=](BoundaryConditions& b) { b.q_B_dot_t1.z() = nan; }, Status::kNonFinite);
  add("t0 NaN", [=](BoundaryConditions& b) { b.t0_s = nan; }, Status::kNonFinite);
  add("t1 Inf", [=](BoundaryConditions& b) { b.t1_s = inf; }, Status::kNonFinite);
  add("radial rate at t0",
      [](BoundaryConditions& b) { b.q_B_dot_t0 += 1e-5 * b.q_B_t0; }, Status::kOutOfRange);
  add("radial rate at t1",
      [](BoundaryConditions& b) { b.q_B_dot_t1 = 2e-4 * b.q_B_t1; }, Status::kOutOfRange);
  add("rate above max_rate",
      [](BoundaryConditions& b) {
        b.q_B_dot_t0 = 2.0 * Vec3(0, 0, 1).cross(b.q_B_t0).normalized();
      },
      Status::kOutOfRange);
  for (const Case& c : cases) {
    ReorientationPlan p;
    ASSERT_EQ(p.build(example2_boundary(), lim), Status::kOk);  // a valid plan first...
    EXPECT_EQ(p.build(c.bc, lim), c.want) << c.what;
    EXPECT_FALSE(p.valid()) << c.what;                 // ...is invalidated by a failed build
    PlanPoint pt;
    pt.qhat_B = Vec3(0, 0, 1);
    EXPECT_EQ(p.evaluate(500.0, pt), Status::kNotInitialized) << c.what;
    EXPECT_TRUE(pt.qhat_B.allFinite() && pt.uhat_B.allFinite() && pt.x.allFinite()) << c.what;
  }
  // A radial rate at rounding level is accepted (and removed).
  BoundaryConditions bc = example2_boundary();
  bc.q_B_dot_t0 += 1e-13 * bc.q_B_t0;
  ReorientationPlan p;
  EXPECT_EQ(p.build(bc, lim), Status::kOk);
}

// ---- Near-antipodal boundary conditions ----------------------------------------------------
struct AntipodalCase {
  const char* what;
  BoundaryConditions bc;
};

std::vector<AntipodalCase> antipodal_cases() {
  std::vector<AntipodalCase> out;
  const Vec3 q0 = example2_boundary().q_B_t0.normalized();
  const Vec3 m = Vec3(1, 0, 0).cross(q0).normalized();  // ⟂ q0
  const double a = 0.1 * kPi / 180.0;
  BoundaryConditions bc = example2_boundary();
  bc.q_B_t0 = q0;
  bc.q_B_dot_t0.setZero();
  bc.q_B_dot_t1.setZero();
  bc.q_B_t1 = -std::cos(a) * q0 + std::sin(a) * m;  // −q0 turned by 0.1°
  out.push_back({"-q0 rotated 0.1 deg", bc});
  bc.q_B_t1 = -q0;
  out.push_back({"exactly antipodal", bc});
  // Along the unit axes too (any_perpendicular's choice).
  bc.q_B_t0 = Vec3::UnitZ();
  bc.q_B_t1 = -Vec3::UnitZ();
  out.push_back({"+z to -z", bc});
  return out;
}

TEST(CoreReorientation, NearAntipodalIsRepairedWithViaPoint) {
  const PlannerLimits lim;
  for (const AntipodalCase& c : antipodal_cases()) {
    SCOPED_TRACE(c.what);
    ReorientationPlan p;
    ASSERT_EQ(p.build(c.bc, lim), Status::kPlanRepaired);
    EXPECT_EQ(p.segments(), 2);
    EXPECT_GE(p.delta_min(), lim.delta_min);
    expect_boundary_conditions(p, c.bc);
    EXPECT_NEAR(p.delta_min(), brute_min_delta(p, 200000), 1e-9);

    // 10 000 samples: finite, unit q̂, δ ≥ delta_min; q̂ and dq̂/dt continuous (their sample
    // increments are bounded by the rates), τ and û may jump (at the via point).
    const int n = 10000;
    const double T = p.t1_s() - p.t0_s(), dt = T / n;
    PlanPoint prev = at(p, p.t0_s());
    double max_tau_jump = 0.0, t_jump = 0.0;
    for (int k = 1; k <= n; ++k) {
      const double t = p.t0_s() + k * dt;
      const PlanPoint m = at(p, t);
      ASSERT_TRUE(m.x.allFinite() && m.x_dot.allFinite() && m.tau.allFinite() &&
                  m.qhat_B.allFinite() && m.qhat_B_dot.allFinite() && m.uhat_B.allFinite() &&
                  std::isfinite(m.delta))
          << "t=" << t;
      ASSERT_NEAR(m.qhat_B.norm(), 1.0, 1e-15);
      ASSERT_GE(m.delta, p.delta_min() - 1e-12);
      const double qd_max = std::max(prev.qhat_B_dot.norm(), m.qhat_B_dot.norm());
      const double u_max = std::max(prev.uhat_B.norm(), m.uhat_B.norm());
      EXPECT_LE((m.qhat_B - prev.qhat_B).norm(), qd_max * dt + u_max * dt * dt + 1e-15)
          << "q̂ jumps at t=" << t;
      EXPECT_LE((m.qhat_B_dot - prev.qhat_B_dot).norm(), 1.5 * u_max * dt + 1e-15)
          << "dq̂ jumps at t=" << t;
      if ((m.tau - prev.tau).norm() > max_tau_jump) {
        max_tau_jump = (m.tau - prev.tau).norm();
        t_jump = t;
      }
      prev = m;
    }
    // Locate the τ discontinuity (the via point) by bisection, without assuming where the
    // planner put it: τ is linear on each side, so a point belongs to the left piece when τ
    // there lies on the line through two samples left of the jump.
    double lo = t_jump - dt, hi = t_jump;
    const Vec3 tau_a = at(p, lo - dt).tau, tau_b = at(p, lo).tau;
    auto on_left_line = [&](double t) {
      const Vec3 pred = tau_b + (tau_b - tau_a) * ((t - lo) / dt);
      return (at(p, t).tau - pred).norm() < 0.01 * max_tau_jump;
    };
    for (int it = 0; it < 80 && hi - lo > 0; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      if (on_left_line(mid)) lo = mid; else hi = mid;
    }
    const double tv = hi;
    const PlanPoint l = at(p, lo), r = at(p, hi);
    EXPECT_LE(hi - lo, 1e-12 * T);
    EXPECT_TRUE(near_rel(l.qhat_B, r.qhat_B, 0, 1e-12)) << "q̂ at the via point t=" << tv;
    EXPECT_TRUE(near_rel(l.qhat_B_dot, r.qhat_B_dot, 0, 1e-12)) << "dq̂ at the via point t=" << tv;
    EXPECT_TRUE(near_rel(l.x, r.x, 0, 1e-12));
    EXPECT_TRUE(near_rel(l.x_dot, r.x_dot, 0, 1e-12));
    std::printf("  %s: delta_min %.4f at t=%.1f s; via point at t=%.9f s: |tau| jumps by "
                "%.3e 1/s^2 (|tau| there %.3e), |û| by %.3e 1/s^2 (|û| %.3e)\n",
                c.what, p.delta_min(), p.t_delta_min_s(), tv, (l.tau - r.tau).norm(),
                l.tau.norm(), (l.uhat_B - r.uhat_B).norm(), l.uhat_B.norm());
    // Inside each segment the derivatives are those of q̂ and x.
    for (double f : {0.1, 0.3, 0.7, 0.93}) expect_derivatives_consistent(p, p.t0_s() + f * T, 0.5);
  }
}

TEST(CoreReorientation, NearAntipodalWithoutViaPointIsRefused) {
  PlannerLimits lim;
  lim.allow_via_point = false;
  for (const AntipodalCase& c : antipodal_cases()) {
    SCOPED_TRACE(c.what);
    ReorientationPlan p;
    EXPECT_EQ(p.build(c.bc, lim), Status::kPlanSingular);
    EXPECT_FALSE(p.valid());
    for (double t : {0.0, 250.0, 500.0, 1000.0}) {
      PlanPoint pt;
      const Status st = p.evaluate(t, pt);
      EXPECT_NE(st, Status::kOk);
      EXPECT_FALSE(acs::is_ok(st));
      EXPECT_TRUE(pt.x.allFinite() && pt.x_dot.allFinite() && pt.tau.allFinite() &&
                  pt.qhat_B.allFinite() && pt.qhat_B_dot.allFinite() && pt.uhat_B.allFinite() &&
                  std::isfinite(pt.delta));
    }
  }
}

// ---- Random boundary conditions: whatever build() accepts is well defined -----------------
TEST(CoreReorientation, RandomBoundaryConditionsAcceptedPlansAreWellDefined) {
  std::mt19937_64 g(0x5eed4002);
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(0, 1);
  auto unit = [&] {
    Vec3 v(N(g), N(g), N(g));
    return Vec3(v / v.norm());
  };
  const PlannerLimits lim;
  int counts[3] = {0, 0, 0};
  double worst_delta_err = 0.0;
  for (int n = 0; n < 150; ++n) {
    BoundaryConditions bc;
    bc.t0_s = 1000 * U(g);
    const double T = 10.0 + 2000.0 * U(g);
    bc.t1_s = bc.t0_s + T;
    bc.q_B_t0 = unit();
    bc.q_B_t1 = (n % 3 == 0) ? Vec3(-bc.q_B_t0 + 0.2 * U(g) * unit()).normalized() : unit();
    auto tangential = [&](const Vec3& q, double mag) {
      const Vec3 v = unit();
      return Vec3((v - q * q.dot(v)).normalized() * mag);
    };
    bc.q_B_dot_t0 = tangential(bc.q_B_t0, 4.0 * U(g) / T);
    bc.q_B_dot_t1 = tangential(bc.q_B_t1, 4.0 * U(g) / T);
    ReorientationPlan p;
    const Status st = p.build(bc, lim);
    if (st == Status::kOk || st == Status::kPlanRepaired) {
      ++counts[st == Status::kOk ? 0 : 1];
      EXPECT_GE(p.delta_min(), lim.delta_min);
      expect_boundary_conditions(p, bc);
      const double brute = brute_min_delta(p, 20000);
      worst_delta_err = std::max(worst_delta_err, std::fabs(brute - p.delta_min()));
      EXPECT_NEAR(p.delta_min(), brute, 1e-9) << "case " << n;
      for (int k = 0; k <= 500; ++k) {
        const PlanPoint m = at(p, bc.t0_s + T * k / 500.0);
        ASSERT_TRUE(m.qhat_B.allFinite() && m.qhat_B_dot.allFinite() && m.uhat_B.allFinite());
        ASSERT_GE(m.delta, lim.delta_min - 1e-12);
      }
    } else {
      ++counts[2];
      EXPECT_EQ(st, Status::kPlanSingular) << "case " << n;
      PlanPoint pt;
      EXPECT_NE(p.evaluate(bc.t0_s, pt), Status::kOk);
    }
  }
  std::printf("  random BCs: %d ok, %d repaired, %d refused; worst |delta_min - brute| %.2e\n",
              counts[0], counts[1], counts[2], worst_delta_err);
}

}  // namespace
