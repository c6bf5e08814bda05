// SPDX-License-Identifier: Apache-2.0
// Tests of the simulator's actuator model (sim/engine/src/actuator.cpp): per-axis clip,
// first-order lag (the applied torque over an interval is the interval mean of the exact
// exponential response), command timeout.
//
// The lag is checked against closed-form integrals written here and against an independent
// numerical solution (RK4 + Simpson's rule), never against the model's own update formula.
#include "acs_sim/actuator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace {

using acs::sim::Actuator;
using acs::sim::ActuatorConfig;
using acs::sim::Vec3;

constexpr double kDt = 0.1;

Actuator configured(const ActuatorConfig& c) {
  Actuator a;
  std::string err;
  EXPECT_TRUE(a.configure(c, &err)) << err;
  return a;
}

// Time on the control grid, formed as the simulation forms it.
double t_of(int k) { return static_cast<double>(k) * kDt; }

// Ideal by default (no lag, no timeout) within a physical default limit of 10 N·m per axis
// (it was 1e9 N·m, which let any controller's torque through; issue 12).
TEST(Actuator, DefaultIsIdealWithinAPhysicalLimit) {
  Actuator a = configured(ActuatorConfig{});
  const Vec3 cmds[] = {Vec3(0.1, -0.2, 0.3), Vec3(-5.0, 7.0, 1e-9), Vec3(10.0, -10.0, 0.0)};
  int k = 0;
  for (int rep = 0; rep < 10; ++rep) {
    for (const Vec3& c : cmds) {
      const Vec3 m = a.apply(t_of(k++), kDt, true, c);
      ASSERT_EQ(m, c);
      ASSERT_EQ(a.lag_state(), c);
    }
  }
  EXPECT_EQ(a.apply(t_of(k++), kDt, true, Vec3(1e6, -1e6, 0.0)), Vec3(10.0, -10.0, 0.0));
  EXPECT_FALSE(a.timed_out());
  EXPECT_EQ(a.timeouts(), 0u);
}

TEST(Actuator, ClipsPerAxis) {
  ActuatorConfig c;
  c.torque_limit_Nm = Vec3(0.1, 0.2, 0.3);
  Actuator a = configured(c);
  EXPECT_EQ(a.apply(0.0, kDt, true, Vec3(1.0, -1.0, 0.05)), Vec3(0.1, -0.2, 0.05));
  EXPECT_EQ(a.apply(0.1, kDt, true, Vec3(-0.5, 0.15, -0.3)), Vec3(-0.1, 0.15, -0.3));  // at the limit
  EXPECT_EQ(a.apply(0.2, kDt, true, Vec3(0.0999, -0.2001, 1e9)), Vec3(0.0999, -0.2, 0.3));
  // Per axis, not by scaling the vector: the direction changes.
  const Vec3 m = a.apply(0.3, kDt, true, Vec3(1.0, 1.0, 0.0));
  EXPECT_EQ(m, Vec3(0.1, 0.2, 0.0));
}

TEST(Actuator, ClipIsAppliedBeforeTheLag) {
  // With a lag the output approaches the clipped command, never beyond it.
  ActuatorConfig c;
  c.torque_limit_Nm = Vec3(0.1, 0.2, 0.3);
  c.lag_time_constant_s = 0.3;
  Actuator a = configured(c);
  Vec3 m;
  for (int k = 0; k < 300; ++k) {
    m = a.apply(t_of(k), kDt, true, Vec3(5.0, -5.0, 5.0));
    ASSERT_TRUE((m.cwiseAbs().array() <= c.torque_limit_Nm.array()).all()) << k;
  }
  EXPECT_NEAR((m - Vec3(0.1, -0.2, 0.3)).norm(), 0.0, 1e-15);
}

// Step response of ẋ = (c − x)/T from x(0) = 0: x(t) = c(1 − e^{−t/T}), and the interval mean
// (1/Δt) ∫_{nΔt}^{(n+1)Δt} x dt = c [1 − (T/Δt)(e^{−nΔt/T} − e^{−(n+1)Δt/T})].
TEST(Actuator, LagStepResponseIsTheExactIntervalMean) {
  constexpr double kT = 0.5;
  ActuatorConfig cfg;
  cfg.lag_time_constant_s = kT;
  Actuator a = configured(cfg);
  const Vec3 c(1.0, -2.0, 0.5);
  double impulse_model = 0.0;
  for (int n = 0; n < 60; ++n) {
    const double t0 = n * kDt;
    const double t1 = (n + 1) * kDt;
    const Vec3 m = a.apply(t_of(n), kDt, true, c);
    const double integral = (t1 - t0) - kT * (std::exp(-t0 / kT) - std::exp(-t1 / kT));
    const double mean = integral / kDt;
    for (int i = 0; i < 3; ++i) {
      ASSERT_NEAR(m[i], c[i] * mean, 1e-12) << "step " << n << " axis " << i;
      // State at the end of n+1 steps: the step response itself.
      ASSERT_NEAR(a.lag_state()[i], c[i] * (1.0 - std::exp(-t1 / kT)), 1e-12) << n;
    }
    impulse_model += m.x() * kDt;
    // The impulse delivered so far is the integral of the response from 0.
    ASSERT_NEAR(impulse_model, t1 - kT * (1.0 - std::exp(-t1 / kT)), 1e-12) << n;
  }
  // The first interval: well below the command (an instantaneous model would give c).
  Actuator b = configured(cfg);
  EXPECT_NEAR(b.apply(0.0, kDt, true, c).x(), 1.0 - (kT / kDt) * (1.0 - std::exp(-kDt / kT)), 1e-15);
}

// Independent solution for a piecewise-constant command: RK4 with N substeps per interval and
// the interval mean by composite Simpson's rule on the substep nodes. With h = Δt/N = 5e-5 s
// and T = 0.2 s both errors are < 1e-15.
struct ReferenceLag {
  double T;
  double x = 0.0;
  double step(double c, double dt, int N = 2000) {
    const double h = dt / N;
    auto f = [&](double y) { return (c - y) / T; };
    double simpson = x;  // weight 1 at the first node
    for (int j = 1; j <= N; ++j) {
      const double k1 = f(x);
      const double k2 = f(x + 0.5 * h * k1);
      const double k3 = f(x + 0.5 * h * k2);
      const double k4 = f(x + h * k3);
      x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      simpson += (j == N ? 1.0 : (j % 2 == 1 ? 4.0 : 2.0)) * x;
    }
    return simpson * h / 3.0 / dt;
  }
};

TEST(Actuator, LagMatchesIndependentIntegrationForVaryingCommands) {
  constexpr double kT = 0.2;
  ActuatorConfig cfg;
  cfg.lag_time_constant_s = kT;
  Actuator a = configured(cfg);
  ReferenceLag ref[3] = {{kT}, {kT}, {kT}};
  for (int k = 0; k < 80; ++k) {
    // Steps up, down, sign changes and holds on different axes.
    const Vec3 c((k / 10) % 2 == 0 ? 1.0 : -0.5, std::sin(0.37 * k), k < 40 ? 0.2 : 0.0);
    const Vec3 m = a.apply(t_of(k), kDt, true, c);
    for (int i = 0; i < 3; ++i) {
      const double expect = ref[i].step(c[i], kDt);
      ASSERT_NEAR(m[i], expect, 1e-12) << "step " << k << " axis " << i;
      ASSERT_NEAR(a.lag_state()[i], ref[i].x, 1e-12) << "step " << k << " axis " << i;
    }
  }
}

TEST(Actuator, LagIsAccurateForStepsMuchShorterThanTheTimeConstant) {
  // Δt/T = x = 1e-6: the interval mean from 0 is 1 − e^{−nx} g(x) with
  // g(x) = (1 − e^{−x})/x = 1 − x/2 + x²/6 − x³/24 + O(x⁴) (series: no cancellation). The model
  // must not lose digits in 1 − e^{−x} (absolute 1e-16 error there is 1e-10 after the 1/x).
  constexpr double kT = 100.0;
  constexpr double kStep = 1.0e-4;
  constexpr double x = kStep / kT;
  ActuatorConfig cfg;
  cfg.lag_time_constant_s = kT;
  Actuator a = configured(cfg);
  const double g = 1.0 - x / 2.0 + x * x / 6.0 - x * x * x / 24.0;
  for (int n = 0; n < 1000; ++n) {
    const double m = a.apply(n * kStep, kStep, true, Vec3(1.0, 0.0, 0.0)).x();
    const double expect = 1.0 - std::exp(-n * x) * g;
    ASSERT_NEAR(m, expect, 1e-12) << "step " << n;
    ASSERT_NEAR(a.lag_state().x(), -std::expm1(-(n + 1) * x), 1e-12) << "step " << n;
  }
}

TEST(Actuator, TimeoutZeroesTorqueCountsOnceAndRecovers) {
  ActuatorConfig cfg;
  cfg.command_timeout_s = 1.0;
  Actuator a = configured(cfg);
  const Vec3 c1(0.01, -0.02, 0.03);
  const Vec3 c2(-0.04, 0.05, -0.06);
  int k = 0;
  // Commands at steps 0..9 (last at t = 0.9 s).
  for (; k < 10; ++k) {
    ASSERT_EQ(a.apply(t_of(k), kDt, true, c1), c1);
  }
  // No command: the last one is held while less than 1 s has passed (t = 1.0 … 1.8 s).
  for (; k < 19; ++k) {
    ASSERT_EQ(a.apply(t_of(k), kDt, false, Vec3::Zero()), c1) << k;
    ASSERT_FALSE(a.timed_out()) << k;
  }
  // t = 1.9 s: 1 s without commands → zero, one timeout.
  for (; k < 30; ++k) {
    ASSERT_EQ(a.apply(t_of(k), kDt, false, Vec3(9.0, 9.0, 9.0)), Vec3::Zero()) << k;
    ASSERT_TRUE(a.timed_out()) << k;
    ASSERT_EQ(a.timeouts(), 1u) << k;  // counted once, not once per step
  }
  // Commands return at t = 3.0 s.
  ASSERT_EQ(a.apply(t_of(k++), kDt, true, c2), c2);
  EXPECT_FALSE(a.timed_out());
  EXPECT_EQ(a.timeouts(), 1u);
  for (; k < 40; ++k) {
    ASSERT_EQ(a.apply(t_of(k), kDt, false, Vec3::Zero()), c2) << k;
  }
  // t = 4.0 s: a second timeout.
  ASSERT_EQ(a.apply(t_of(k++), kDt, false, Vec3::Zero()), Vec3::Zero());
  EXPECT_TRUE(a.timed_out());
  EXPECT_EQ(a.timeouts(), 2u);
}

TEST(Actuator, TimeoutWithLagDecaysFromTheHeldState) {
  constexpr double kT = 0.3;
  ActuatorConfig cfg;
  cfg.command_timeout_s = 0.5;
  cfg.lag_time_constant_s = kT;
  Actuator a = configured(cfg);
  for (int k = 0; k < 30; ++k) {
    a.apply(t_of(k), kDt, true, Vec3(1.0, 1.0, 1.0));  // last command at t = 2.9 s
  }
  for (int k = 30; k < 34; ++k) {  // t = 3.0 … 3.3: still driven towards 1
    a.apply(t_of(k), kDt, false, Vec3::Zero());
    ASSERT_FALSE(a.timed_out());
  }
  // From t = 3.4 s (0.5 s without commands) the command is zero: x decays as s e^{−τ/T}, the
  // interval mean is s (T/Δt)(1 − e^{−Δt/T}).
  for (int k = 34; k < 60; ++k) {
    const double s = a.lag_state().x();
    const double m = a.apply(t_of(k), kDt, false, Vec3::Zero()).x();
    ASSERT_TRUE(a.timed_out());
    ASSERT_NEAR(m, s * (kT / kDt) * (1.0 - std::exp(-kDt / kT)), 1e-14) << k;
    ASSERT_NEAR(a.lag_state().x(), s * std::exp(-kDt / kT), 1e-15) << k;
  }
  EXPECT_EQ(a.timeouts(), 1u);
}

TEST(Actuator, NonFiniteCommandIsNoCommand) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  ActuatorConfig cfg;
  cfg.command_timeout_s = 1.0;
  {
    // Before any command: zero, and it is not a timeout (nothing timed out).
    Actuator a = configured(cfg);
    for (int k = 0; k < 30; ++k) {
      ASSERT_EQ(a.apply(t_of(k), kDt, true, Vec3(nan, 0.0, 0.0)), Vec3::Zero());
    }
    EXPECT_FALSE(a.timed_out());
    EXPECT_EQ(a.timeouts(), 0u);
  }
  // After a good command at t = 0.4 s, non-finite commands (even one bad component) hold it
  // like a missing command, and the timeout comes 1 s after the last good one.
  Actuator a = configured(cfg);
  const Vec3 good(0.1, 0.2, 0.3);
  const Vec3 bad[] = {Vec3(nan, 0.0, 0.0), Vec3(0.0, inf, 0.0), Vec3(0.0, 0.0, -inf), Vec3::Constant(nan)};
  int k = 0;
  for (; k < 5; ++k) {
    a.apply(t_of(k), kDt, true, good);
  }
  for (; k < 14; ++k) {
    const Vec3 m = a.apply(t_of(k), kDt, true, bad[k % 4]);
    ASSERT_TRUE(m.allFinite()) << k;
    ASSERT_EQ(m, good) << k;
  }
  ASSERT_EQ(a.apply(t_of(k), kDt, true, bad[0]), Vec3::Zero());  // t = 1.4 s
  EXPECT_TRUE(a.timed_out());
  EXPECT_EQ(a.timeouts(), 1u);
  // With a lag, a non-finite command never reaches the state.
  ActuatorConfig lag = cfg;
  lag.lag_time_constant_s = 0.2;
  Actuator b = configured(lag);
  b.apply(0.0, kDt, true, good);
  for (int j = 1; j < 5; ++j) {
    ASSERT_TRUE(b.apply(t_of(j), kDt, true, Vec3(nan, nan, nan)).allFinite());
    ASSERT_TRUE(b.lag_state().allFinite());
  }
}

TEST(Actuator, UnreceivedCommandIsIgnored) {
  Actuator a = configured(ActuatorConfig{});
  EXPECT_EQ(a.apply(0.0, kDt, false, Vec3(1.0, 2.0, 3.0)), Vec3::Zero());
  EXPECT_EQ(a.apply(0.1, kDt, true, Vec3(0.5, 0.5, 0.5)), Vec3(0.5, 0.5, 0.5));
  EXPECT_EQ(a.apply(0.2, kDt, false, Vec3(1.0, 2.0, 3.0)), Vec3(0.5, 0.5, 0.5));
  EXPECT_EQ(a.timeouts(), 0u);
}

TEST(Actuator, ConfigureRejectsInvalidValues) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<ActuatorConfig> bad;
  for (const Vec3& lim : {Vec3(0.0, 1.0, 1.0), Vec3(1.0, -1.0, 1.0), Vec3(1.0, 1.0, nan), Vec3(inf, 1.0, 1.0)}) {
    ActuatorConfig c;
    c.torque_limit_Nm = lim;
    bad.push_back(c);
  }
  for (double lag : {-0.1, -1e-300, nan, inf}) {
    ActuatorConfig c;
    c.lag_time_constant_s = lag;
    bad.push_back(c);
  }
  for (double timeout : {0.0, -1.0, nan, inf}) {
    ActuatorConfig c;
    c.command_timeout_s = timeout;
    bad.push_back(c);
  }
  for (std::size_t i = 0; i < bad.size(); ++i) {
    Actuator a;
    std::string err;
    EXPECT_FALSE(a.configure(bad[i], &err)) << "case " << i;
    EXPECT_FALSE(err.empty()) << "case " << i;
    EXPECT_FALSE(a.configure(bad[i], nullptr)) << "case " << i;
  }
  // Boundary values that are valid.
  ActuatorConfig ok;
  ok.torque_limit_Nm = Vec3(1e-6, 1e-6, 1e-6);
  ok.lag_time_constant_s = 0.0;
  ok.command_timeout_s = 1e-3;
  Actuator a;
  std::string err;
  EXPECT_TRUE(a.configure(ok, &err)) << err;
}

TEST(Actuator, ReconfigureResetsState) {
  ActuatorConfig cfg;
  cfg.lag_time_constant_s = 0.2;
  cfg.command_timeout_s = 0.3;
  Actuator a = configured(cfg);
  a.apply(0.0, kDt, true, Vec3(1.0, 1.0, 1.0));
  for (int k = 1; k < 10; ++k) {
    a.apply(t_of(k), kDt, false, Vec3::Zero());
  }
  ASSERT_TRUE(a.timed_out());
  ASSERT_EQ(a.timeouts(), 1u);
  std::string err;
  ASSERT_TRUE(a.configure(cfg, &err)) << err;
  EXPECT_FALSE(a.timed_out());
  EXPECT_EQ(a.timeouts(), 0u);
  EXPECT_EQ(a.lag_state(), Vec3::Zero());
  // Fresh: the first interval's mean is again the step response's, from zero.
  EXPECT_NEAR(a.apply(0.0, kDt, true, Vec3(1.0, 0.0, 0.0)).x(),
              1.0 - (0.2 / kDt) * (1.0 - std::exp(-kDt / 0.2)), 1e-15);
}

}  // namespace
