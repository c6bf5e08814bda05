// SPDX-License-Identifier: Apache-2.0
// Core math, part 5: actuator limits and spin damping (include/acs/limits.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "acs/limits.hpp"

namespace {

using acs::Vec3;

TEST(CoreLimits, SaturationKeepsDirectionAndRespectsEveryAxisLimit) {
  std::mt19937_64 g(0x5eed5001);
  std::uniform_real_distribution<double> U(-1, 1);
  std::uniform_real_distribution<double> L(0.01, 2.0);
  int n_sat = 0, n_free = 0;
  for (int n = 0; n < 20000; ++n) {
    const Vec3 lim(L(g), L(g), L(g));
    const double mag = std::pow(10.0, 2.0 * U(g));  // 0.01 … 100 × the limits' scale
    const Vec3 m = Vec3(U(g), U(g), U(g)) * mag;
    const bool over = (m.cwiseAbs().array() > lim.array()).any();
    bool sat = !over;  // must be overwritten
    const Vec3 out = acs::saturate_direction_preserving(m, lim, sat);
    EXPECT_EQ(sat, over) << m.transpose() << " / " << lim.transpose();
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::fabs(out[i]), lim[i]);
    if (!over) {
      ++n_free;
      EXPECT_EQ(out, m);  // untouched
    } else {
      ++n_sat;
      // Same direction: parallel and same sense, and shorter.
      EXPECT_LE(out.cross(m).norm(), 1e-14 * out.norm() * m.norm());
      EXPECT_GT(out.dot(m), 0.0);
      EXPECT_LT(out.norm(), m.norm());
      // The binding axis is at its limit (largest scaling, not over-conservative).
      const double ratio = (m.cwiseAbs().array() / lim.array()).maxCoeff();
      EXPECT_NEAR(out.norm(), m.norm() / ratio, 1e-14 * m.norm());
    }
  }
  EXPECT_GT(n_sat, 1000);
  EXPECT_GT(n_free, 1000);
}

TEST(CoreLimits, SaturationEdgeCases) {
  const Vec3 lim(0.1, 0.2, 0.3);
  bool sat = true;
  // Exactly at the limit: not saturated, unchanged.
  EXPECT_EQ(acs::saturate_direction_preserving(Vec3(0.1, -0.2, 0.3), lim, sat), Vec3(0.1, -0.2, 0.3));
  EXPECT_FALSE(sat);
  sat = true;
  EXPECT_EQ(acs::saturate_direction_preserving(Vec3::Zero(), lim, sat), Vec3::Zero());
  EXPECT_FALSE(sat);
  // One axis over: everything scaled by the same factor.
  sat = false;
  const Vec3 out = acs::saturate_direction_preserving(Vec3(0.4, 0.1, -0.05), lim, sat);
  EXPECT_TRUE(sat);
  EXPECT_NEAR(out.x(), 0.1, 1e-17);
  EXPECT_NEAR(out.y(), 0.025, 1e-17);
  EXPECT_NEAR(out.z(), -0.0125, 1e-17);
  // Non-finite torque: zero and flagged.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Vec3& bad : {Vec3(nan, 0, 0), Vec3(0, inf, 0), Vec3(0.01, 0.01, -inf),
                          Vec3(nan, nan, nan)}) {
    sat = false;
    EXPECT_EQ(acs::saturate_direction_preserving(bad, lim, sat), Vec3::Zero());
    EXPECT_TRUE(sat);
  }
  // Huge but finite torque.
  sat = false;
  const Vec3 big = acs::saturate_direction_preserving(Vec3(1e300, -1e300, 1e299), lim, sat);
  EXPECT_TRUE(sat);
  EXPECT_TRUE(big.allFinite());
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::fabs(big[i]), lim[i]);
  EXPECT_NEAR(big.x(), 0.1, 1e-16);
  EXPECT_NEAR(big.y(), -0.1, 1e-16);
}

TEST(CoreLimits, SpinDampingIsAlongQAndOffForZeroGain) {
  // An inertial target (R = I, q_I fixed): ω_B^BR = ω_B^BI, q̇_B = −ω × q_B, and the damping
  // is the plain −k (q_Bᵀω) q_B. (With R turning it also cancels the frame's coupling into
  // the inertial spin: tests/unit/test_core_vector_model.cpp, test_core_laws.cpp.)
  std::mt19937_64 g(0x5eed5002);
  std::normal_distribution<double> N(0, 1);
  for (int n = 0; n < 2000; ++n) {
    Vec3 q(N(g), N(g), N(g));
    q.normalize();
    const Vec3 w = Vec3(N(g), N(g), N(g)) * 0.05;
    const double k = 0.5 * std::fabs(N(g));
    acs::VectorState s;
    s.q_B = q;
    s.omega_BR_B = w;
    s.q_B_dot = -w.cross(q);
    const Vec3 a = acs::spin_damping_acceleration(s, w, k);
    EXPECT_LE(a.cross(q).norm(), 1e-16);                 // parallel to q_B
    EXPECT_NEAR(a.dot(q), -k * q.dot(w), 1e-15 * std::fabs(k * q.dot(w)) + 1e-17);  // −k (qᵀω)
    EXPECT_LE(a.dot(q) * q.dot(w), 0.0);                  // opposes the spin
    EXPECT_EQ(acs::spin_damping_acceleration(s, w, 0.0), Vec3::Zero());
  }
}

}  // namespace
