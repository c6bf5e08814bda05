// SPDX-License-Identifier: Apache-2.0
// Core math, part 1: quaternion and frame helpers (include/acs/quaternion.hpp) against an
// explicit scalar-first Hamilton product written out in the tests (core_test_support.hpp),
// closed-form rotations and finite differences. Nothing here calls the core to check the core.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>

#include "acs/quaternion.hpp"
#include "core_test_support.hpp"

namespace {

using namespace core_test;
using acs::Quat;
using acs::Status;
using acs::Vec3;

constexpr double kPi = std::numbers::pi;

// ---- Hamilton product ----------------------------------------------------------------------
TEST(CoreQuaternion, HamiltonBasisIdentities) {
  const Quat one(1, 0, 0, 0), i(0, 1, 0, 0), j(0, 0, 1, 0), k(0, 0, 0, 1);
  auto expect_eq = [](const Quat& got, double w, double x, double y, double z) {
    EXPECT_EQ(got.w(), w);
    EXPECT_EQ(got.x(), x);
    EXPECT_EQ(got.y(), y);
    EXPECT_EQ(got.z(), z);
  };
  expect_eq(acs::hamilton(i, j), 0, 0, 0, 1);    // ij = k
  expect_eq(acs::hamilton(j, i), 0, 0, 0, -1);   // ji = −k
  expect_eq(acs::hamilton(j, k), 0, 1, 0, 0);    // jk = i
  expect_eq(acs::hamilton(k, i), 0, 0, 1, 0);    // ki = j
  expect_eq(acs::hamilton(i, i), -1, 0, 0, 0);   // i² = −1
  expect_eq(acs::hamilton(one, k), 0, 0, 0, 1);
}

TEST(CoreQuaternion, HamiltonMatchesExplicitProduct) {
  Rng rng(0x5eed0001);
  double worst = 0.0;
  for (int n = 0; n < 2000; ++n) {
    // Not necessarily unit: the product is bilinear.
    const TQ a{rng.uni(-3, 3), rng.uni(-3, 3), rng.uni(-3, 3), rng.uni(-3, 3)};
    const TQ b{rng.uni(-3, 3), rng.uni(-3, 3), rng.uni(-3, 3), rng.uni(-3, 3)};
    const TQ got = from_core(acs::hamilton(to_core(a), to_core(b)));
    const double err = max_abs_diff(got, mul(a, b)) / (qnorm(a) * qnorm(b));
    worst = std::max(worst, err);
  }
  EXPECT_LE(worst, 1e-15);
}

// ---- to_body / to_ref ----------------------------------------------------------------------
TEST(CoreQuaternion, ToBodyKnownValue) {
  // Λ_RB = rotation of B by +90° about z of R: x_R seen in B is −y_B.
  const double c = std::cos(kPi / 4), s = std::sin(kPi / 4);
  const Vec3 v_B = acs::to_body(Quat(c, 0, 0, s), Vec3::UnitX());
  EXPECT_NEAR(v_B.x(), 0.0, 1e-15);
  EXPECT_NEAR(v_B.y(), -1.0, 1e-15);
  EXPECT_NEAR(v_B.z(), 0.0, 1e-15);
}

TEST(CoreQuaternion, ToBodyMatchesExplicitSandwich) {
  Rng rng(0x5eed0002);
  double worst = 0.0;
  double worst_scalar = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const TQ lam = rng.unit_quat();
    const Vec3 v = rng.vec3(-10, 10);
    const TQ full = mul(mul(conj(lam), pure(v)), lam);
    worst_scalar = std::max(worst_scalar, std::fabs(full.w) / v.norm());
    const Vec3 got = acs::to_body(to_core(lam), v);
    worst = std::max(worst, (got - vec(full)).norm() / v.norm());
    EXPECT_NEAR(got.norm(), v.norm(), 1e-14 * v.norm());
  }
  EXPECT_LE(worst, 2e-15);
  EXPECT_LE(worst_scalar, 2e-15);
}

TEST(CoreQuaternion, ToRefMatchesExplicitSandwichAndInvertsToBody) {
  Rng rng(0x5eed0003);
  double worst = 0.0;
  double worst_roundtrip = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const TQ lam = rng.unit_quat();
    const Vec3 v = rng.vec3(-10, 10);
    const Vec3 got = acs::to_ref(to_core(lam), v);
    worst = std::max(worst, (got - sandwich_to_ref(lam, v)).norm() / v.norm());
    const Vec3 back = acs::to_ref(to_core(lam), acs::to_body(to_core(lam), v));
    worst_roundtrip = std::max(worst_roundtrip, (back - v).norm() / v.norm());
  }
  EXPECT_LE(worst, 2e-15);
  EXPECT_LE(worst_roundtrip, 3e-15);
}

// ---- body_from_ref_matrix -----------------------------------------------------------------
TEST(CoreQuaternion, BodyFromRefMatrixIsTheMatrixOfTheSandwich) {
  Rng rng(0x5eed000a);
  double worst = 0.0, worst_orth = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const TQ lam = rng.unit_quat();
    const acs::Mat3 c = acs::body_from_ref_matrix(to_core(lam));
    for (int i = 0; i < 3; ++i) {
      // Column i is the image of the i-th basis vector of R under v_B = Λ̃ v_R Λ.
      worst = std::max(worst, (c.col(i) - sandwich_to_body(lam, Vec3::Unit(i))).norm());
    }
    const Vec3 v = rng.vec3(-3, 3);
    worst = std::max(worst, (c * v - sandwich_to_body(lam, v)).norm() / v.norm());
    worst_orth = std::max(worst_orth, (c * c.transpose() - acs::Mat3::Identity()).norm());
    EXPECT_NEAR(c.determinant(), 1.0, 1e-14);
  }
  EXPECT_LE(worst, 3e-15);
  EXPECT_LE(worst_orth, 6e-15);
}

// ---- compose -------------------------------------------------------------------------------
TEST(CoreQuaternion, ComposeChainsTheMappings) {
  Rng rng(0x5eed0004);
  double worst_map = 0.0;
  double worst_prod = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const TQ ab = rng.unit_quat();
    const TQ bc = rng.unit_quat();
    const Vec3 v_A = rng.vec3(-5, 5);
    const Quat ac = acs::compose(to_core(ab), to_core(bc));
    // v_C through A→B then B→C, with the test's own sandwich...
    const Vec3 v_C_two_steps = sandwich_to_body(bc, sandwich_to_body(ab, v_A));
    // ...equals v_C through the composed Λ_AC.
    const Vec3 v_C_one_step = sandwich_to_body(from_core(ac), v_A);
    worst_map = std::max(worst_map, (v_C_two_steps - v_C_one_step).norm() / v_A.norm());
    worst_prod = std::max(worst_prod, max_abs_diff(from_core(ac), mul(ab, bc)));
  }
  EXPECT_LE(worst_map, 4e-15);
  EXPECT_LE(worst_prod, 1e-15);
}

// ---- kinematics_rate -----------------------------------------------------------------------
TEST(CoreQuaternion, KinematicsRateMatchesFiniteDifferenceOfConstantRateMotion) {
  // Λ(t) = Λ0 ∘ exp(ω t/2) is the exact motion under a constant body rate ω_B^BR.
  Rng rng(0x5eed0005);
  const double h = 1e-3;
  double worst = 0.0;
  for (int n = 0; n < 200; ++n) {
    const TQ lam0 = rng.unit_quat();
    const Vec3 w = rng.unit3() * rng.uni(0.05, 1.5);
    const double t = rng.uni(-20, 20);
    auto lam = [&](double tt) { return mul(lam0, exp_half(w, tt)); };
    // 4th-order central difference, component by component.
    const TQ a = lam(t - 2 * h), b = lam(t - h), c = lam(t + h), d = lam(t + 2 * h);
    auto fd = [&](double TQ::*m) { return (a.*m - 8 * (b.*m) + 8 * (c.*m) - d.*m) / (12 * h); };
    const TQ fd_rate{fd(&TQ::w), fd(&TQ::x), fd(&TQ::y), fd(&TQ::z)};
    const TQ got = from_core(acs::kinematics_rate(to_core(lam(t)), w));
    worst = std::max(worst, max_abs_diff(got, fd_rate) / (0.5 * w.norm()));
  }
  EXPECT_LE(worst, 1e-10);
}

// ---- about_z -------------------------------------------------------------------------------
TEST(CoreQuaternion, AboutZMapsLikeRzOfMinusTheta) {
  Rng rng(0x5eed0006);
  const double thetas[] = {0.0, 0.3, -1.1, kPi / 2, kPi, 2.5 * kPi, -7.0, 12345.678};
  for (double th : thetas) {
    const Quat q = acs::about_z(th);
    EXPECT_NEAR(q.w(), std::cos(th / 2), 1e-15);
    EXPECT_EQ(q.x(), 0.0);
    EXPECT_EQ(q.y(), 0.0);
    EXPECT_NEAR(q.z(), std::sin(th / 2), 1e-15);
    const double c = std::cos(th), s = std::sin(th);
    for (int n = 0; n < 20; ++n) {
      const Vec3 v_I = rng.vec3(-1, 1);
      const Vec3 rz_minus(c * v_I.x() + s * v_I.y(), -s * v_I.x() + c * v_I.y(), v_I.z());
      EXPECT_LE((sandwich_to_body(from_core(q), v_I) - rz_minus).norm(), 1e-14) << th;
      EXPECT_LE((acs::to_body(q, v_I) - rz_minus).norm(), 1e-14) << th;
    }
  }
}

// ---- normalize_checked ---------------------------------------------------------------------
TEST(CoreQuaternion, NormalizeCheckedQuaternion) {
  Rng rng(0x5eed0007);
  const double tol = 1e-3;
  for (int n = 0; n < 200; ++n) {
    const TQ u = rng.unit_quat();
    for (double f : {1.0 + 5e-4, 1.0 - 9e-4, 1.0 + 0.999e-3, 1.0}) {
      Quat q = to_core(scale(u, f));
      ASSERT_EQ(acs::normalize_checked(q, tol), Status::kOk) << f;
      EXPECT_NEAR(q.norm(), 1.0, 5e-16);
      EXPECT_LE(max_abs_diff(from_core(q), u), 5e-16);  // same direction
    }
    for (double f : {1.0 + 2e-3, 1.0 - 2e-3, 10.0, 0.0}) {
      const Quat orig = to_core(scale(u, f));
      Quat q = orig;
      EXPECT_EQ(acs::normalize_checked(q, tol), Status::kNotUnit) << f;
      EXPECT_EQ(q.coeffs(), orig.coeffs());  // left untouched
    }
  }
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (double b : bad) {
    for (int c = 0; c < 4; ++c) {
      Quat q(1, 0, 0, 0);
      q.coeffs()[c] = b;
      EXPECT_EQ(acs::normalize_checked(q, tol), Status::kNonFinite);
    }
  }
}

TEST(CoreQuaternion, NormalizeCheckedVector) {
  Rng rng(0x5eed0008);
  const double tol = 1e-3;
  for (int n = 0; n < 200; ++n) {
    const Vec3 u = rng.unit3();
    for (double f : {1.0 + 5e-4, 1.0 - 9e-4, 1.0}) {
      Vec3 v = u * f;
      ASSERT_EQ(acs::normalize_checked(v, tol), Status::kOk);
      EXPECT_NEAR(v.norm(), 1.0, 5e-16);
      EXPECT_LE((v - u).norm(), 5e-16);
    }
    for (double f : {1.0 + 2e-3, 1.0 - 2e-3, 0.5, 1e-6}) {
      const Vec3 orig = u * f;
      Vec3 v = orig;
      EXPECT_EQ(acs::normalize_checked(v, tol), Status::kNotUnit) << f;
      EXPECT_EQ(v, orig);
    }
    for (double f : {0.0, 1e-13}) {
      Vec3 v = u * f;
      EXPECT_EQ(acs::normalize_checked(v, tol), Status::kZeroVector) << f;
      // Even with a huge tolerance a zero vector is never "renormalized".
      Vec3 w = u * f;
      EXPECT_EQ(acs::normalize_checked(w, 10.0), Status::kZeroVector) << f;
    }
  }
  for (int c = 0; c < 3; ++c) {
    Vec3 v = Vec3::UnitX();
    v[c] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(acs::normalize_checked(v, tol), Status::kNonFinite);
    v = Vec3::UnitX();
    v[c] = -std::numeric_limits<double>::infinity();
    EXPECT_EQ(acs::normalize_checked(v, tol), Status::kNonFinite);
  }
}

// ---- all_finite ----------------------------------------------------------------------------
TEST(CoreQuaternion, AllFiniteDetectsNaNAndInfOnly) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double finite[] = {0.0, -0.0, 1.0, -1e308, std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::denorm_min(),
                           -std::numeric_limits<double>::min()};
  for (double f : finite) {
    EXPECT_TRUE(acs::all_finite(Vec3(f, 1, -f))) << f;
    EXPECT_TRUE(acs::all_finite(Quat(f, f, 0.5, -f))) << f;
    acs::Mat3 m = acs::Mat3::Constant(f);
    EXPECT_TRUE(acs::all_finite(m)) << f;
  }
  for (double b : {nan, inf, -inf, -nan}) {
    for (int i = 0; i < 3; ++i) {
      Vec3 v(1, 2, 3);
      v[i] = b;
      EXPECT_FALSE(acs::all_finite(v)) << i;
    }
    for (int i = 0; i < 4; ++i) {
      Quat q(1, 0, 0, 0);
      q.coeffs()[i] = b;
      EXPECT_FALSE(acs::all_finite(q)) << i;
    }
    for (int i = 0; i < 9; ++i) {
      acs::Mat3 m = acs::Mat3::Identity();
      m(i / 3, i % 3) = b;
      EXPECT_FALSE(acs::all_finite(m)) << i;
    }
  }
}

// ---- angle_between -------------------------------------------------------------------------
TEST(CoreQuaternion, AngleBetweenAccurateNearZeroAndPi) {
  Rng rng(0x5eed0009);
  const double small[] = {0.0, 1e-12, 1e-9, 1e-7, 1e-5, 1e-3};
  for (int n = 0; n < 100; ++n) {
    const Vec3 a = rng.unit3();
    Vec3 m = rng.unit3();
    m = (m - a * a.dot(m)).normalized();  // unit, perpendicular to a
    for (double eps : small) {
      // b at angle eps from a, and c at angle π − eps.
      const Vec3 b = std::cos(eps) * a + std::sin(eps) * m;
      const Vec3 c = -std::cos(eps) * a + std::sin(eps) * m;
      const double ab = acs::angle_between(a, b);
      const double ac = acs::angle_between(a, c);
      ASSERT_TRUE(std::isfinite(ab) && std::isfinite(ac));
      // Absolute accuracy at the level of the rounding of b itself (acos would give ~1e-8).
      EXPECT_NEAR(ab, eps, 1e-15) << eps;
      EXPECT_NEAR(ac, kPi - eps, 2e-15) << eps;
    }
    // Slightly non-unit inputs (acos of an unclamped dot product would be NaN here).
    for (double f : {1.0 + 1e-9, 1.0 + 1e-6, 1.0 - 1e-9}) {
      const double same = acs::angle_between(a * f, a * (2.0 - f));
      const double opposite = acs::angle_between(a * f, -a * f);
      ASSERT_TRUE(std::isfinite(same) && std::isfinite(opposite));
      EXPECT_NEAR(same, 0.0, 1e-15);
      EXPECT_NEAR(opposite, kPi, 1e-15);
    }
  }
  // Well-conditioned angles against an acos reference.
  for (int n = 0; n < 1000; ++n) {
    const Vec3 a = rng.unit3();
    const Vec3 b = rng.unit3();
    const double ref = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
    if (ref > 0.1 && ref < kPi - 0.1) {
      EXPECT_NEAR(acs::angle_between(a, b), ref, 1e-14);
    }
  }
}

// angle_between()'s own atan2 (fdlibm's algorithm, no libm call) against the library's: within
// 2 ulp over [0, π] and at the edge cases of atan2's upper half plane; the AngleArgs overloads
// are the vector ones computed once.
TEST(CoreQuaternion, AngleBetweenWithinTwoUlpOfLibmAtan2) {
  auto ulps = [](double a, double b) {
    std::int64_t ia = 0, ib = 0;
    std::memcpy(&ia, &a, sizeof a);
    std::memcpy(&ib, &b, sizeof b);
    return ia > ib ? ia - ib : ib - ia;  // both >= +0 here
  };
  Rng rng(0x5eed000b);
  std::int64_t worst = 0;
  for (int n = 0; n < 200000; ++n) {
    const Vec3 a = rng.unit3();
    const Vec3 b = n % 4 == 0 ? Vec3((a + 1e-6 * rng.unit3()).normalized()) : rng.unit3();
    const acs::AngleArgs sc = acs::angle_args(a, b);
    const double got = acs::angle_between(sc);
    ASSERT_EQ(got, acs::angle_between(a, b));
    const double want = std::atan2(a.cross(b).norm(), a.dot(b));
    worst = std::max(worst, ulps(got, want));
    for (const double thr : {0.5 * kPi, kPi - 0.0872664625997165}) {
      ASSERT_EQ(acs::angle_side(sc, thr), acs::angle_side(a, b, thr));
    }
  }
  // Ratios s/|c| through every interval of the reduction and beyond, both signs of c.
  for (double e = -70.0; e <= 70.0; e += 0.01) {
    for (const double c : {1.0, -1.0, 0.3, -0.7}) {
      const double s = std::ldexp(1.0, 0) * std::pow(2.0, e) * std::fabs(c);
      worst = std::max(worst, ulps(acs::angle_between(acs::AngleArgs{s, c}), std::atan2(s, c)));
    }
  }
  EXPECT_LE(worst, 2);
  EXPECT_EQ(acs::angle_between(acs::AngleArgs{0.0, 1.0}), 0.0);
  EXPECT_EQ(acs::angle_between(acs::AngleArgs{0.0, 0.0}), 0.0);
  EXPECT_EQ(acs::angle_between(acs::AngleArgs{0.0, -0.0}), std::atan2(0.0, -0.0));
  EXPECT_EQ(acs::angle_between(acs::AngleArgs{0.0, -1.0}), std::atan2(0.0, -1.0));
  EXPECT_EQ(acs::angle_between(acs::AngleArgs{1.0, 0.0}), std::atan2(1.0, 0.0));
  EXPECT_EQ(acs::angle_between(acs::AngleArgs{1.0, -0.0}), std::atan2(1.0, -0.0));
  EXPECT_EQ(acs::angle_between(acs::AngleArgs{1e-300, 1.0}), 1e-300);
  EXPECT_EQ(acs::angle_between(acs::AngleArgs{1.0, 1.0}), std::atan2(1.0, 1.0));
  EXPECT_EQ(acs::angle_between(acs::AngleArgs{std::numeric_limits<double>::quiet_NaN(), 1.0}),
            kPi);
  std::printf("  angle_between vs libm atan2: worst %lld ulp\n", static_cast<long long>(worst));
}

// angle_side() (the antipodal-cone test without atan2): wherever it answers, it agrees with
// angle_between() against the threshold; it leaves unanswered only angles near the threshold
// (within 1e-4 rad for thresholds of 170° and more, the antipodal cone's); a non-finite
// input or threshold gives 0.
TEST(CoreQuaternion, AngleSideAgreesWithAngleBetween) {
  Rng rng(0x5eed000a);
  int answered = 0, total = 0;
  for (int n = 0; n < 200; ++n) {
    const Vec3 a = rng.unit3();
    Vec3 m = rng.unit3();
    m = (m - a * a.dot(m)).normalized();
    for (const double thr : {0.5 * kPi, 0.5 * kPi + 1e-3, 2.0 * kPi / 3.0, kPi - 0.1745329251994330,
                             kPi - 0.0872664625997165, kPi - 1e-6, kPi - 1e-11}) {
      // Angles all over [0, π], and right beside the threshold (down to 1e-13 rad from it).
      for (const double ang : {0.0, 0.3, 1.0, 0.5 * kPi, 2.0, 3.0, kPi, thr - 1e-3, thr + 1e-3,
                               thr - 1e-9, thr + 1e-9, thr - 1e-13, thr + 1e-13}) {
        if (!(ang >= 0.0 && ang <= kPi)) {
          continue;
        }
        const Vec3 b = std::cos(ang) * a + std::sin(ang) * m;
        const int side = acs::angle_side(a, b, thr);
        const double exact = acs::angle_between(a, b);
        ++total;
        if (side != 0) {
          ++answered;
          EXPECT_EQ(side > 0, exact > thr) << "angle " << ang << " threshold " << thr;
          EXPECT_EQ(side < 0, exact < thr) << "angle " << ang << " threshold " << thr;
        } else {
          // Unanswered only near the threshold: within 1e-4 rad of one of 170° or more (the
          // bounds' gap (π − threshold)⁵/5), within 0.3 rad of a smaller one (the looser
          // bounds around 135°).
          EXPECT_LT(std::fabs(exact - thr), thr >= kPi - 0.1745329251994331 ? 1e-4 : 0.3)
              << "angle " << ang << " threshold " << thr;
        }
      }
    }
  }
  EXPECT_GT(answered, total * 7 / 10);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vec3 x = Vec3::UnitX();
  EXPECT_EQ(acs::angle_side(Vec3(nan, 0, 0), x, 3.0), 0);
  EXPECT_EQ(acs::angle_side(Vec3(HUGE_VAL, 0, 0), -x, 3.0), 0);
  EXPECT_EQ(acs::angle_side(x, -x, nan), 0);
  EXPECT_EQ(acs::angle_side(x, -x, 3.0), 1);
  EXPECT_EQ(acs::angle_side(x, x, 3.0), -1);
  std::printf("  angle_side answered %d of %d (the rest near the threshold)\n",
              answered, total);
}

}  // namespace
