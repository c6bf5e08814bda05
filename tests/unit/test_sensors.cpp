// SPDX-License-Identifier: Apache-2.0
// Tests of the simulator's sensor models (sim/engine/src/sensors.cpp).
//
// Every check is against an independent fact: the truth fed in, a distribution's known moments,
// or a schedule/delay computed here with integer arithmetic.
//
// Statistical bounds. All seeds are fixed, so every test is deterministic; the bounds are still
// chosen as if the seed were random, at 5 standard deviations of the estimator for the sample
// size used (a false failure would have probability ~6e-7 per check). For n independent
// N(0, σ²) samples:
//   sample mean                       sd = σ / √n
//   sample standard deviation s       sd(s) ≈ σ / √(2n)           (relative 1/√(2n))
//   sample correlation of two axes    sd ≈ 1 / √n
//   mean of z² (z ~ N(0,1))           sd = √(2/n)
//   binomial fraction with chance p   sd = √(p(1−p)/n)
// Rayleigh angle θ with parameter σ (2-D isotropic N(0, σ²) error): E θ = σ√(π/2),
// Var θ = (4−π)/2 σ², E θ² = 2σ², Var θ² = 4σ⁴, P(θ > kσ) = exp(−k²/2).
#include "acs_sim/sensors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace {

using acs::sim::Quat;
using acs::sim::SensorConfig;
using acs::sim::SensorSample;
using acs::sim::SensorSuite;
using acs::sim::TruthSnapshot;
using acs::sim::Vec3;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kDt = 0.1;  // control period (10 Hz) unless a test says otherwise

// Running mean / standard deviation (Welford) and cross-moment of pairs.
struct Stats {
  std::size_t n = 0;
  double mean = 0.0;
  double m2 = 0.0;
  void add(double x) {
    ++n;
    const double d = x - mean;
    mean += d / static_cast<double>(n);
    m2 += d * (x - mean);
  }
  double sd() const { return std::sqrt(m2 / static_cast<double>(n - 1)); }
};

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  Stats sa;
  Stats sb;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sa.add(a[i]);
    sb.add(b[i]);
  }
  double c = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    c += (a[i] - sa.mean) * (b[i] - sb.mean);
  }
  return c / static_cast<double>(a.size() - 1) / (sa.sd() * sb.sd());
}

// 5-sigma bounds of the estimators above.
double mean_bound(double sigma, std::size_t n) { return 5.0 * sigma / std::sqrt(double(n)); }
double rel_sd_bound(std::size_t n) { return 5.0 / std::sqrt(2.0 * double(n)); }
double fraction_bound(double p, std::size_t n) { return 5.0 * std::sqrt(p * (1.0 - p) / double(n)); }

// Random truth, from its own generator (independent of the suite's).
class TruthGen {
 public:
  explicit TruthGen(std::uint64_t seed) : rng_(seed) {}
  double n() { return normal_(rng_); }
  Vec3 unit() { return Vec3(n(), n(), n()).normalized(); }
  Quat attitude() { return Quat(n(), n(), n(), n()).normalized(); }
  TruthSnapshot next(double t_s) {
    TruthSnapshot tr;
    tr.t_s = t_s;
    tr.lambda_IB = attitude();
    tr.omega_BI_B = 0.05 * Vec3(n(), n(), n());
    tr.r_G_m = 7.0e6 * unit();
    tr.v_G_m_s = 7.5e3 * unit();
    tr.q_B = unit();
    return tr;
  }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// Truth that encodes the step index k in every field, so a measurement tells which step's truth
// it was made from (exactly: small integers are exact doubles).
TruthSnapshot indexed_truth(int k, double t_s) {
  TruthSnapshot tr;
  tr.t_s = t_s;
  const double a = 0.01 * k;  // attitude angle about a fixed axis
  const Vec3 axis = Vec3(1.0, 2.0, 2.0) / 3.0;
  tr.lambda_IB = Quat(Eigen::AngleAxisd(a, axis));
  tr.omega_BI_B = Vec3(double(k), -1.0 - double(k), 0.5);  // no −0.0 (0 + −0.0 = +0.0 bitwise)
  tr.r_G_m = Vec3(7.0e6 + k, 1.0, 2.0);
  tr.v_G_m_s = Vec3(1.0, 7.5e3 + k, 3.0);
  tr.q_B = Vec3(std::cos(a), std::sin(a), 0.0);
  return tr;
}

SensorSuite configured(const SensorConfig& c, std::uint64_t seed, double period = kDt) {
  SensorSuite s;
  std::string err;
  EXPECT_TRUE(s.configure(c, seed, period, &err)) << err;
  return s;
}

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }
bool same_bits(const Quat& a, const Quat& b) {
  return std::memcmp(a.coeffs().data(), b.coeffs().data(), sizeof(double) * 4) == 0;
}
bool same_sample(const SensorSample& a, const SensorSample& b) {
  return a.sequence == b.sequence && a.t_ns == b.t_ns && same_bits(a.omega_BI_B, b.omega_BI_B) &&
         same_bits(a.lambda_IB, b.lambda_IB) && same_bits(a.q_B, b.q_B) &&
         same_bits(a.r_G_m, b.r_G_m) && same_bits(a.v_G_m_s, b.v_G_m_s) &&
         a.omega_valid == b.omega_valid && a.attitude_valid == b.attitude_valid &&
         a.q_B_valid == b.q_B_valid && a.nav_valid == b.nav_valid;
}

// Small-angle error rotation of a measured attitude about the body axes:
// δΛ = Λ̃_true ∘ Λ_meas = exp(δθ/2) ⇒ δθ = 2 vec(δΛ) (sign chosen so that δλ0 >= 0), exact to
// O(|δθ|³) (2 sin(a/2) vs a: relative a²/24 ≈ 1e-8 at the sigmas used here).
Vec3 body_error_angle(const Quat& truth, const Quat& meas) {
  Quat d = truth.conjugate() * meas;
  if (d.w() < 0.0) {
    d.coeffs() = -d.coeffs();
  }
  return 2.0 * d.vec();
}

double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// ---------------------------------------------------------------------------------------------
// Ideal default configuration

TEST(SensorsIdeal, DefaultConfigReturnsTruthExactly) {
  SensorSuite s = configured(SensorConfig{}, 42);
  TruthGen gen(1);
  for (int k = 0; k < 500; ++k) {
    const TruthSnapshot tr = gen.next(12.345 + k * kDt);
    const SensorSample m = s.sample(tr);
    ASSERT_EQ(m.sequence, static_cast<std::uint64_t>(k + 1));
    ASSERT_EQ(m.t_ns, std::llround(tr.t_s * 1e9));
    ASSERT_TRUE(same_bits(m.omega_BI_B, tr.omega_BI_B)) << k;
    ASSERT_TRUE(same_bits(m.lambda_IB, tr.lambda_IB)) << k;
    ASSERT_TRUE(same_bits(m.q_B, tr.q_B)) << k;
    ASSERT_TRUE(same_bits(m.r_G_m, tr.r_G_m)) << k;
    ASSERT_TRUE(same_bits(m.v_G_m_s, tr.v_G_m_s)) << k;
    ASSERT_TRUE(m.omega_valid && m.attitude_valid && m.q_B_valid && m.nav_valid) << k;
  }
  EXPECT_EQ(s.counters().samples, 500u);
  EXPECT_EQ(s.counters().gyro_dropouts, 0u);
  EXPECT_EQ(s.counters().star_tracker_dropouts, 0u);
  EXPECT_EQ(s.counters().direction_dropouts, 0u);
  EXPECT_EQ(s.counters().direction_out_of_fov, 0u);
  EXPECT_EQ(s.counters().navigation_dropouts, 0u);
  EXPECT_TRUE(same_bits(s.gyro_bias(), Vec3::Zero()));
}

TEST(SensorsIdeal, TimeStampIsRoundedNanoseconds) {
  SensorSuite s = configured(SensorConfig{}, 1);
  TruthSnapshot tr;
  tr.t_s = 0.1 + 0.2;  // 0.30000000000000004
  EXPECT_EQ(s.sample(tr).t_ns, 300000000);
  tr.t_s = 1.0000000006;  // rounds up
  EXPECT_EQ(s.sample(tr).t_ns, 1000000001);
  tr.t_s = 1.0000000014;  // rounds down
  EXPECT_EQ(s.sample(tr).t_ns, 1000000001);
  tr.t_s = 86400.25;
  const SensorSample m = s.sample(tr);
  EXPECT_EQ(m.t_ns, 86400250000000);
  EXPECT_EQ(m.sequence, 4u);
}

TEST(SensorsIdeal, FullFieldOfViewAcceptsEveryDirection) {
  // Default half angle 3.2 rad > π: even the anti-boresight direction is valid.
  SensorSuite s = configured(SensorConfig{}, 1);
  TruthSnapshot tr;
  tr.q_B = -Vec3::UnitZ();
  EXPECT_TRUE(s.sample(tr).q_B_valid);
  EXPECT_EQ(s.counters().direction_out_of_fov, 0u);
}

// ---------------------------------------------------------------------------------------------
// Gyro

TEST(SensorsGyro, WhiteNoiseMeanSigmaAndIndependence) {
  constexpr double kSigma = 0.01;
  constexpr std::size_t kN = 40000;
  SensorConfig c;
  c.gyro.noise_sigma_rad_s = kSigma;
  SensorSuite s = configured(c, 2024);
  TruthGen gen(3);
  Stats st[3];
  std::vector<double> e[3];
  for (std::size_t k = 0; k < kN; ++k) {
    const TruthSnapshot tr = gen.next(k * kDt);
    const SensorSample m = s.sample(tr);
    ASSERT_TRUE(m.omega_valid);
    const Vec3 err = m.omega_BI_B - tr.omega_BI_B;
    for (int i = 0; i < 3; ++i) {
      st[i].add(err[i]);
      e[i].push_back(err[i]);
    }
  }
  // Bounds: mean 5σ/√n = 2.5e-4 rad/s, std 5/√(2n) = 1.77 % relative, correlation 5/√n = 0.025.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(st[i].mean, 0.0, mean_bound(kSigma, kN)) << "axis " << i;
    EXPECT_NEAR(st[i].sd() / kSigma, 1.0, rel_sd_bound(kN)) << "axis " << i;
  }
  EXPECT_NEAR(correlation(e[0], e[1]), 0.0, 5.0 / std::sqrt(double(kN)));
  EXPECT_NEAR(correlation(e[1], e[2]), 0.0, 5.0 / std::sqrt(double(kN)));
  EXPECT_NEAR(correlation(e[0], e[2]), 0.0, 5.0 / std::sqrt(double(kN)));
  // Successive samples are independent (white): lag-1 autocorrelation, same bound.
  std::vector<double> a(e[0].begin(), e[0].end() - 1);
  std::vector<double> b(e[0].begin() + 1, e[0].end());
  EXPECT_NEAR(correlation(a, b), 0.0, 5.0 / std::sqrt(double(kN - 1)));
}

TEST(SensorsGyro, ConstantBiasIsTheMeanError) {
  const Vec3 bias(2.0e-3, -1.0e-3, 5.0e-4);
  {
    // Without noise the error is the bias, to rounding.
    SensorConfig c;
    c.gyro.bias_rad_s = bias;
    SensorSuite s = configured(c, 5);
    TruthGen gen(6);
    for (int k = 0; k < 100; ++k) {
      const TruthSnapshot tr = gen.next(k * kDt);
      const Vec3 err = s.sample(tr).omega_BI_B - tr.omega_BI_B;
      ASSERT_LT((err - bias).cwiseAbs().maxCoeff(), 1e-16) << k;
    }
    EXPECT_TRUE(same_bits(s.gyro_bias(), bias));
  }
  // With noise σ = 0.01 over n = 40 000 samples the mean error is the bias within
  // 5σ/√n = 2.5e-4 rad/s (the smallest bias component is 2 bounds away from 0).
  constexpr double kSigma = 0.01;
  constexpr std::size_t kN = 40000;
  SensorConfig c;
  c.gyro.bias_rad_s = bias;
  c.gyro.noise_sigma_rad_s = kSigma;
  SensorSuite s = configured(c, 7);
  TruthGen gen(8);
  Stats st[3];
  for (std::size_t k = 0; k < kN; ++k) {
    const TruthSnapshot tr = gen.next(k * kDt);
    const Vec3 err = s.sample(tr).omega_BI_B - tr.omega_BI_B;
    for (int i = 0; i < 3; ++i) {
      st[i].add(err[i]);
    }
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(st[i].mean, bias[i], mean_bound(kSigma, kN)) << "axis " << i;
    EXPECT_NEAR(st[i].sd() / kSigma, 1.0, rel_sd_bound(kN)) << "axis " << i;
  }
}

// Bias random walk over many seeds: after T seconds each component of b(T) − b(0) is
// N(0, σ_w² T). Pooling 3 axes × 2000 seeds gives n = 6000 values z = Δb / (σ_w √T):
// |mean z| <= 5/√n = 0.065, |mean z² − 1| <= 5 √(2/n) = 0.091.
// The scenario starts at t0 = 1000 s (a non-zero epoch): the walk must start at the first
// update, not at t = 0, and the first measurement must carry the configured initial bias.
void check_bias_walk_over_seeds(double rate_hz) {
  constexpr double kSigmaW = 1.0e-4;  // rad/s/√s
  constexpr double kT = 10.0;
  constexpr double kT0 = 1000.0;
  constexpr int kSeeds = 2000;
  const Vec3 b0(1.0e-3, -2.0e-3, 0.0);
  SensorConfig c;
  c.gyro.timing.rate_hz = rate_hz;
  c.gyro.bias_rad_s = b0;
  c.gyro.bias_walk_sigma_rad_s_sqrt_s = kSigmaW;
  Stats z;
  Stats z2;
  const int steps = static_cast<int>(std::lround(kT / kDt));
  for (int seed = 0; seed < kSeeds; ++seed) {
    SensorSuite s = configured(c, 1000 + seed);
    TruthSnapshot tr;
    for (int k = 0; k <= steps; ++k) {
      tr.t_s = kT0 + k * kDt;
      const SensorSample m = s.sample(tr);
      if (k == 0) {
        // No noise: the first measurement is the truth (zero) plus the initial bias.
        ASSERT_TRUE(same_bits(m.omega_BI_B, b0)) << "seed " << seed << ": " << m.omega_BI_B.transpose();
      }
    }
    const Vec3 db = (s.gyro_bias() - b0) / (kSigmaW * std::sqrt(kT));
    for (int i = 0; i < 3; ++i) {
      z.add(db[i]);
      z2.add(db[i] * db[i]);
    }
  }
  const std::size_t n = z.n;
  EXPECT_NEAR(z.mean, 0.0, 5.0 / std::sqrt(double(n)));
  EXPECT_NEAR(z2.mean, 1.0, 5.0 * std::sqrt(2.0 / double(n))) << "Var(Δb) / (σ² T)";
}

TEST(SensorsGyro, BiasRandomWalkVarianceIsSigmaSquaredTimesT) { check_bias_walk_over_seeds(0.0); }
TEST(SensorsGyro, BiasRandomWalkVarianceWithSlowGyro) { check_bias_walk_over_seeds(2.0); }

// One long run: the bias increments between updates are independent N(0, σ_w² Δt) with Δt the
// time between gyro updates (0.1 s at every step, 0.5 s at 2 Hz). n increments per axis, pooled
// over 3 axes: |Var/(σ_w² Δt) − 1| <= 5 √(2/(3n)); lag-1 correlation <= 5/√n.
void check_bias_increments(double rate_hz, double update_dt) {
  constexpr double kSigmaW = 2.0e-5;
  constexpr int kSteps = 100000;
  SensorConfig c;
  c.gyro.timing.rate_hz = rate_hz;
  c.gyro.bias_walk_sigma_rad_s_sqrt_s = kSigmaW;
  SensorSuite s = configured(c, 99);
  TruthSnapshot tr;
  Vec3 prev = s.gyro_bias();
  Stats z2;
  std::vector<double> inc;
  for (int k = 0; k < kSteps; ++k) {
    tr.t_s = k * kDt;
    const SensorSample m = s.sample(tr);
    // No noise, zero truth: the measurement (held between updates) is the current bias.
    ASSERT_TRUE(same_bits(m.omega_BI_B, s.gyro_bias())) << k;
    const Vec3 d = s.gyro_bias() - prev;
    prev = s.gyro_bias();
    if ((d.array() == 0.0).all()) {
      continue;  // no update at this step (or the first one)
    }
    for (int i = 0; i < 3; ++i) {
      const double zi = d[i] / (kSigmaW * std::sqrt(update_dt));
      z2.add(zi * zi);
    }
    inc.push_back(d.x());
  }
  const double expected_updates = rate_hz == 0.0 ? kSteps - 1 : (kSteps / 5) - 1;
  EXPECT_EQ(static_cast<double>(inc.size()), expected_updates);
  EXPECT_NEAR(z2.mean, 1.0, 5.0 * std::sqrt(2.0 / double(z2.n)));
  std::vector<double> a(inc.begin(), inc.end() - 1);
  std::vector<double> b(inc.begin() + 1, inc.end());
  EXPECT_NEAR(correlation(a, b), 0.0, 5.0 / std::sqrt(double(a.size())));
}

TEST(SensorsGyro, BiasWalkIncrementsEveryStep) { check_bias_increments(0.0, kDt); }
TEST(SensorsGyro, BiasWalkIncrementsAt2Hz) { check_bias_increments(2.0, 0.5); }

TEST(SensorsGyro, QuantizationIsNearestMultipleOfTheStep) {
  constexpr double kStep = 1.0e-3;
  SensorConfig c;
  c.gyro.quantization_rad_s = kStep;
  c.gyro.bias_rad_s = Vec3(3.3e-4, -1.7e-4, 0.0);
  SensorSuite s = configured(c, 11);
  TruthGen gen(12);
  double max_err = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const TruthSnapshot tr = gen.next(k * kDt);
    const Vec3 w = s.sample(tr).omega_BI_B;
    const Vec3 exact = tr.omega_BI_B + c.gyro.bias_rad_s;
    for (int i = 0; i < 3; ++i) {
      const double units = w[i] / kStep;
      ASSERT_NEAR(units, std::round(units), 1e-9) << "not a multiple of the step: " << w[i];
      ASSERT_LE(std::fabs(w[i] - exact[i]), 0.5 * kStep + 1e-15) << k << " axis " << i;
      max_err = std::fmax(max_err, std::fabs(w[i] - exact[i]));
    }
  }
  // Quantization error is uniform on [−step/2, step/2]: over 60 000 values the largest error is
  // within 1e-4 step of step/2 (P(all < 0.4999 step) = 0.9998^60000 ≈ 6e-6).
  EXPECT_GT(max_err, 0.4999 * kStep);

  // Explicit values, bias zero: round to nearest.
  SensorConfig c2;
  c2.gyro.quantization_rad_s = kStep;
  SensorSuite s2 = configured(c2, 1);
  TruthSnapshot tr;
  tr.omega_BI_B = Vec3(0.49e-3, 0.51e-3, -2.7e-3);
  const Vec3 w = s2.sample(tr).omega_BI_B;
  EXPECT_EQ(w.x(), 0.0);
  EXPECT_DOUBLE_EQ(w.y(), 1.0e-3);
  EXPECT_DOUBLE_EQ(w.z(), -3.0e-3);
}

TEST(SensorsGyro, QuantizationAppliesToNoisyOutput) {
  constexpr double kStep = 5.0e-3;
  SensorConfig c;
  c.gyro.quantization_rad_s = kStep;
  c.gyro.noise_sigma_rad_s = 0.01;
  SensorSuite s = configured(c, 13);
  TruthGen gen(14);
  for (int k = 0; k < 5000; ++k) {
    const Vec3 w = s.sample(gen.next(k * kDt)).omega_BI_B;
    for (int i = 0; i < 3; ++i) {
      ASSERT_NEAR(w[i] / kStep, std::round(w[i] / kStep), 1e-9);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Star tracker

TEST(SensorsStarTracker, BodyAxisErrorHasConfiguredSigmaPerAxis) {
  // Anisotropic σ and random true attitudes: if the error were applied about inertial axes
  // (δΛ ∘ Λ) the body-axis errors would mix and each axis would show √((1+4+16)/3)·1e-4.
  const Vec3 sigma(1.0e-4, 2.0e-4, 4.0e-4);
  constexpr std::size_t kN = 20000;
  SensorConfig c;
  c.star_tracker.noise_sigma_rad = sigma;
  SensorSuite s = configured(c, 77);
  TruthGen gen(78);
  Stats st[3];
  std::vector<double> e[3];
  for (std::size_t k = 0; k < kN; ++k) {
    const TruthSnapshot tr = gen.next(k * kDt);
    const SensorSample m = s.sample(tr);
    ASSERT_TRUE(m.attitude_valid);
    ASSERT_NEAR(m.lambda_IB.norm(), 1.0, 1e-15);
    const Vec3 d = body_error_angle(tr.lambda_IB, m.lambda_IB);
    for (int i = 0; i < 3; ++i) {
      st[i].add(d[i]);
      e[i].push_back(d[i]);
    }
  }
  // Bounds: mean 5σ_i/√n, std 5/√(2n) = 2.5 % relative, correlation 5/√n = 0.035.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(st[i].mean, 0.0, mean_bound(sigma[i], kN)) << "axis " << i;
    EXPECT_NEAR(st[i].sd() / sigma[i], 1.0, rel_sd_bound(kN)) << "axis " << i;
  }
  EXPECT_NEAR(correlation(e[0], e[1]), 0.0, 5.0 / std::sqrt(double(kN)));
  EXPECT_NEAR(correlation(e[0], e[2]), 0.0, 5.0 / std::sqrt(double(kN)));
  EXPECT_NEAR(correlation(e[1], e[2]), 0.0, 5.0 / std::sqrt(double(kN)));
}

TEST(SensorsStarTracker, SingleAxisNoiseStaysOnThatBodyAxis) {
  SensorConfig c;
  c.star_tracker.noise_sigma_rad = Vec3(0.0, 0.0, 3.0e-4);
  SensorSuite s = configured(c, 5);
  TruthGen gen(6);
  double max_z = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const TruthSnapshot tr = gen.next(k * kDt);
    const SensorSample m = s.sample(tr);
    const Vec3 d = body_error_angle(tr.lambda_IB, m.lambda_IB);
    ASSERT_LT(std::fabs(d.x()), 1e-13) << k;
    ASSERT_LT(std::fabs(d.y()), 1e-13) << k;
    max_z = std::fmax(max_z, std::fabs(d.z()));
    // The same error seen on a body vector: v_B,meas = Λ̃_meas v_I Λ_meas is v_B rotated by −δθ_z
    // about body z (a frame rotation), i.e. R_z(δθ)ᵀ v_B, with the exact angle
    // δθ_z = 2 atan2(δλ_z, δλ0) (d.z() = 2 sin(δθ/2) differs from it by δθ³/24 ≈ 1e-12).
    const Quat dq = tr.lambda_IB.conjugate() * m.lambda_IB;
    const double angle_z = 2.0 * std::atan2(dq.z(), dq.w());
    const Vec3 v_I = Vec3(0.3, -0.5, 0.8).normalized();
    const Vec3 v_B = tr.lambda_IB.conjugate() * v_I;
    const Vec3 v_Bm = m.lambda_IB.conjugate() * v_I;
    const Vec3 expect = Eigen::AngleAxisd(-angle_z, Vec3::UnitZ()) * v_B;
    ASSERT_LT((v_Bm - expect).norm(), 1e-12) << k;
  }
  EXPECT_GT(max_z, 3.0e-4);  // noise is really there (P(all 2000 |δθ| < σ) ≈ 0.68^2000)
}

// ---------------------------------------------------------------------------------------------
// Target-direction sensor

TEST(SensorsDirection, AngularErrorIsRayleigh) {
  constexpr double kSigma = 1.0e-3;
  constexpr std::size_t kN = 20000;
  SensorConfig c;
  c.direction.noise_sigma_rad = kSigma;
  SensorSuite s = configured(c, 31);
  TruthGen gen(32);
  Stats th;
  Stats th2;
  std::size_t above_2sigma = 0;
  for (std::size_t k = 0; k < kN; ++k) {
    const TruthSnapshot tr = gen.next(k * kDt);
    const SensorSample m = s.sample(tr);
    ASSERT_TRUE(m.q_B_valid);
    ASSERT_NEAR(m.q_B.norm(), 1.0, 1e-15);
    const double a = angle_between(tr.q_B, m.q_B);
    // Unit output: the error is perpendicular to the truth to first order; its component along
    // the truth is (m − q)·q = cos θ − 1, of second order (|·| <= θ²/2).
    ASSERT_LE(std::fabs((m.q_B - tr.q_B).dot(tr.q_B)), 0.5 * a * a + 1e-15);
    th.add(a);
    th2.add(a * a);
    above_2sigma += a > 2.0 * kSigma ? 1 : 0;
  }
  // E θ = σ√(π/2) within 5σ√((4−π)/2)/√n (1.9 % of the mean); E θ² = 2σ² within 5·2σ²/√n
  // (3.5 %); tail P(θ > 2σ) = e^{−2} within the binomial 5-sigma bound.
  EXPECT_NEAR(th.mean, kSigma * std::sqrt(kPi / 2.0), 5.0 * kSigma * std::sqrt((4.0 - kPi) / 2.0) / std::sqrt(double(kN)));
  EXPECT_NEAR(th2.mean, 2.0 * kSigma * kSigma, 5.0 * 2.0 * kSigma * kSigma / std::sqrt(double(kN)));
  const double p = std::exp(-2.0);
  EXPECT_NEAR(double(above_2sigma) / double(kN), p, fraction_bound(p, kN));
}

TEST(SensorsDirection, ErrorIsIsotropicAboutTheTruth) {
  // Fixed truth direction; project the error on two tangent axes chosen here (not the model's):
  // each has std σ, mean 0 and the two are uncorrelated.
  constexpr double kSigma = 2.0e-3;
  constexpr std::size_t kN = 20000;
  SensorConfig c;
  c.direction.noise_sigma_rad = kSigma;
  SensorSuite s = configured(c, 41);
  TruthSnapshot tr;
  tr.q_B = Vec3(1.0, 2.0, 3.0).normalized();
  const Vec3 u = tr.q_B.cross(Vec3(0.2, -1.0, 0.4)).normalized();
  const Vec3 w = tr.q_B.cross(u);
  Stats su;
  Stats sw;
  std::vector<double> eu;
  std::vector<double> ew;
  for (std::size_t k = 0; k < kN; ++k) {
    tr.t_s = k * kDt;
    const Vec3 m = s.sample(tr).q_B;
    eu.push_back(m.dot(u));
    ew.push_back(m.dot(w));
    su.add(eu.back());
    sw.add(ew.back());
  }
  EXPECT_NEAR(su.mean, 0.0, mean_bound(kSigma, kN));
  EXPECT_NEAR(sw.mean, 0.0, mean_bound(kSigma, kN));
  // Projection of a normalized vector: sin θ ≈ θ(1 − θ²/6) — a relative bias of ~1e-6, negligible.
  EXPECT_NEAR(su.sd() / kSigma, 1.0, rel_sd_bound(kN));
  EXPECT_NEAR(sw.sd() / kSigma, 1.0, rel_sd_bound(kN));
  EXPECT_NEAR(correlation(eu, ew), 0.0, 5.0 / std::sqrt(double(kN)));
}

TEST(SensorsDirection, FieldOfViewInsideValidOutsideInvalidAndCounted) {
  constexpr double kHalf = 30.0 * kDeg;
  for (const Vec3& boresight : {Vec3(Vec3::UnitZ()), Vec3(Vec3(1.0, 1.0, 1.0).normalized())}) {
    SensorConfig c;
    c.direction.fov_half_angle_rad = kHalf;
    c.direction.boresight_B = boresight;
    c.direction.noise_sigma_rad = 1.0e-3;  // the FOV is decided on the true direction
    SensorSuite s = configured(c, 3);
    const Vec3 perp = boresight.cross(Vec3(0.3, 0.7, -0.2)).normalized();
    const double angles_deg[] = {0.0, 5.0, 15.0, 29.9, 29.99, 30.01, 30.1, 45.0, 90.0, 135.0, 179.0};
    std::uint64_t outside = 0;
    int k = 0;
    for (double a_deg : angles_deg) {
      for (double az_deg : {0.0, 77.0, 190.0, 300.0}) {
        const Vec3 axis = Eigen::AngleAxisd(az_deg * kDeg, boresight) * perp;
        TruthSnapshot tr;
        tr.t_s = k++ * kDt;
        tr.q_B = Eigen::AngleAxisd(a_deg * kDeg, axis) * boresight;
        ASSERT_NEAR(angle_between(tr.q_B, boresight), a_deg * kDeg, 1e-12);
        const SensorSample m = s.sample(tr);
        const bool inside = a_deg < 30.0;
        EXPECT_EQ(m.q_B_valid, inside) << a_deg << " deg, az " << az_deg;
        EXPECT_NEAR(m.q_B.norm(), 1.0, 1e-15);
        outside += inside ? 0 : 1;
        EXPECT_EQ(s.counters().direction_out_of_fov, outside);
        // Other sensors are not affected.
        EXPECT_TRUE(m.omega_valid && m.attitude_valid && m.nav_valid);
      }
    }
    EXPECT_EQ(outside, 6u * 4u);
    EXPECT_EQ(s.counters().direction_dropouts, 0u);
  }
}

// ---------------------------------------------------------------------------------------------
// Navigation

TEST(SensorsNavigation, PositionAndVelocitySigmaPerAxis) {
  constexpr double kSigR = 5.0;
  constexpr double kSigV = 0.05;
  constexpr std::size_t kN = 20000;
  SensorConfig c;
  c.navigation.position_sigma_m = kSigR;
  c.navigation.velocity_sigma_m_s = kSigV;
  SensorSuite s = configured(c, 55);
  TruthGen gen(56);
  Stats sr[3];
  Stats sv[3];
  std::vector<double> er0;
  std::vector<double> ev0;
  for (std::size_t k = 0; k < kN; ++k) {
    const TruthSnapshot tr = gen.next(k * kDt);
    const SensorSample m = s.sample(tr);
    ASSERT_TRUE(m.nav_valid);
    const Vec3 dr = m.r_G_m - tr.r_G_m;
    const Vec3 dv = m.v_G_m_s - tr.v_G_m_s;
    for (int i = 0; i < 3; ++i) {
      sr[i].add(dr[i]);
      sv[i].add(dv[i]);
    }
    er0.push_back(dr.x());
    ev0.push_back(dv.x());
  }
  // Bounds: mean 5σ/√n (0.18 m, 1.8 mm/s), std 5/√(2n) = 2.5 % relative.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(sr[i].mean, 0.0, mean_bound(kSigR, kN)) << "axis " << i;
    EXPECT_NEAR(sv[i].mean, 0.0, mean_bound(kSigV, kN)) << "axis " << i;
    EXPECT_NEAR(sr[i].sd() / kSigR, 1.0, rel_sd_bound(kN)) << "axis " << i;
    EXPECT_NEAR(sv[i].sd() / kSigV, 1.0, rel_sd_bound(kN)) << "axis " << i;
  }
  EXPECT_NEAR(correlation(er0, ev0), 0.0, 5.0 / std::sqrt(double(kN)));
}

// ---------------------------------------------------------------------------------------------
// Dropouts

TEST(SensorsDropout, FractionMatchesProbabilityAndCounters) {
  constexpr std::size_t kN = 40000;
  SensorConfig c;
  c.gyro.timing.dropout_probability = 0.2;
  c.star_tracker.timing.dropout_probability = 0.05;
  c.direction.timing.dropout_probability = 0.5;
  c.navigation.timing.dropout_probability = 0.9;
  SensorSuite s = configured(c, 123);
  TruthGen gen(124);
  std::uint64_t inv[4] = {0, 0, 0, 0};
  std::uint64_t both_gyro_star = 0;
  for (std::size_t k = 0; k < kN; ++k) {
    const SensorSample m = s.sample(gen.next(k * kDt));
    inv[0] += m.omega_valid ? 0 : 1;
    inv[1] += m.attitude_valid ? 0 : 1;
    inv[2] += m.q_B_valid ? 0 : 1;
    inv[3] += m.nav_valid ? 0 : 1;
    both_gyro_star += (!m.omega_valid && !m.attitude_valid) ? 1 : 0;
  }
  const double p[4] = {0.2, 0.05, 0.5, 0.9};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(double(inv[i]) / double(kN), p[i], fraction_bound(p[i], kN)) << "sensor " << i;
  }
  // Independent draws: P(gyro and star both out) = 0.2 · 0.05.
  EXPECT_NEAR(double(both_gyro_star) / double(kN), 0.01, fraction_bound(0.01, kN));
  const auto& cnt = s.counters();
  EXPECT_EQ(cnt.samples, kN);
  EXPECT_EQ(cnt.gyro_dropouts, inv[0]);
  EXPECT_EQ(cnt.star_tracker_dropouts, inv[1]);
  EXPECT_EQ(cnt.direction_dropouts, inv[2]);
  EXPECT_EQ(cnt.direction_out_of_fov, 0u);
  EXPECT_EQ(cnt.navigation_dropouts, inv[3]);
}

TEST(SensorsDropout, ProbabilityZeroAndOne) {
  SensorConfig c;
  c.gyro.timing.dropout_probability = 1.0;
  c.navigation.timing.dropout_probability = 1.0;
  SensorSuite s = configured(c, 9);
  TruthGen gen(10);
  for (int k = 0; k < 1000; ++k) {
    const SensorSample m = s.sample(gen.next(k * kDt));
    ASSERT_FALSE(m.omega_valid);
    ASSERT_FALSE(m.nav_valid);
    ASSERT_TRUE(m.attitude_valid);
    ASSERT_TRUE(m.q_B_valid);
  }
  EXPECT_EQ(s.counters().gyro_dropouts, 1000u);
  EXPECT_EQ(s.counters().navigation_dropouts, 1000u);
  EXPECT_EQ(s.counters().star_tracker_dropouts, 0u);
}

TEST(SensorsDropout, SlowSensorDropsUpdatesAndHoldsTheFlag) {
  // 2 Hz gyro at 10 Hz control: a dropout is per update (every 5th step) and the flag is held
  // with the measurement. 10 000 updates: |fraction − 0.3| <= 5 √(0.21/10000) = 0.023.
  constexpr int kSteps = 50000;
  SensorConfig c;
  c.gyro.timing.rate_hz = 2.0;
  c.gyro.timing.dropout_probability = 0.3;
  SensorSuite s = configured(c, 321);
  std::uint64_t invalid_updates = 0;
  bool held_flag = true;
  for (int k = 0; k < kSteps; ++k) {
    const SensorSample m = s.sample(indexed_truth(k, k * kDt));
    if (k % 5 == 0) {
      invalid_updates += m.omega_valid ? 0 : 1;
      held_flag = m.omega_valid;
    } else {
      ASSERT_EQ(m.omega_valid, held_flag) << k;
    }
  }
  EXPECT_EQ(s.counters().gyro_dropouts, invalid_updates);
  EXPECT_NEAR(double(invalid_updates) / (kSteps / 5), 0.3, fraction_bound(0.3, kSteps / 5));
}

TEST(SensorsDropout, DirectionCountersPartitionInvalidUpdates) {
  // Truth alternates inside / outside a 30° field of view, dropout p = 0.3. Every invalid update
  // is counted exactly once: as out of field of view (outside) or as a dropout (inside), so the
  // two counters add up to the invalid flags seen; among the n = 10 000 inside updates the
  // dropout fraction is 0.3 within 5 √(0.21/n) = 0.023.
  constexpr int kSteps = 20000;
  SensorConfig c;
  c.direction.fov_half_angle_rad = 30.0 * kDeg;
  c.direction.timing.dropout_probability = 0.3;
  SensorSuite s = configured(c, 17);
  std::uint64_t invalid = 0;
  std::uint64_t invalid_inside = 0;
  for (int k = 0; k < kSteps; ++k) {
    TruthSnapshot tr;
    tr.t_s = k * kDt;
    const bool inside = k % 2 == 0;
    tr.q_B = Eigen::AngleAxisd((inside ? 20.0 : 40.0) * kDeg, Vec3::UnitX()) * Vec3::UnitZ();
    const SensorSample m = s.sample(tr);
    if (!inside) {
      ASSERT_FALSE(m.q_B_valid);
    }
    invalid += m.q_B_valid ? 0 : 1;
    invalid_inside += (inside && !m.q_B_valid) ? 1 : 0;
  }
  const auto& cnt = s.counters();
  EXPECT_EQ(cnt.direction_out_of_fov, std::uint64_t(kSteps / 2));
  EXPECT_EQ(cnt.direction_dropouts, invalid_inside);
  EXPECT_EQ(cnt.direction_out_of_fov + cnt.direction_dropouts, invalid);
  EXPECT_NEAR(double(invalid_inside) / (kSteps / 2), 0.3, fraction_bound(0.3, kSteps / 2));
}

// ---------------------------------------------------------------------------------------------
// Update rate (sample-and-hold) and latency

// Step index of the truth each sensor's measurement at step k was made from, read back from
// indexed_truth's encoding.
int gyro_src(const SensorSample& m) { return static_cast<int>(m.omega_BI_B.x()); }
int nav_src(const SensorSample& m) { return static_cast<int>(m.r_G_m.x() - 7.0e6); }

TEST(SensorsTiming, SlowSensorsHoldBetweenUpdates) {
  // 10 Hz control: gyro 2 Hz (every 5 steps), star tracker 5 Hz (every 2), direction 1 Hz
  // (every 10), navigation 2.5 Hz (every 4). Each measurement is the truth of its sensor's last
  // update step, bit for bit.
  SensorConfig c;
  c.gyro.timing.rate_hz = 2.0;
  c.star_tracker.timing.rate_hz = 5.0;
  c.direction.timing.rate_hz = 1.0;
  c.navigation.timing.rate_hz = 2.5;
  SensorSuite s = configured(c, 1);
  std::vector<TruthSnapshot> truth;
  for (int k = 0; k < 400; ++k) {
    truth.push_back(indexed_truth(k, k * kDt));
    const SensorSample m = s.sample(truth.back());
    ASSERT_EQ(m.sequence, std::uint64_t(k + 1));
    ASSERT_EQ(gyro_src(m), k / 5 * 5) << k;
    ASSERT_EQ(nav_src(m), k / 4 * 4) << k;
    ASSERT_TRUE(same_bits(m.omega_BI_B, truth[k / 5 * 5].omega_BI_B)) << k;
    ASSERT_TRUE(same_bits(m.lambda_IB, truth[k / 2 * 2].lambda_IB)) << k;
    ASSERT_TRUE(same_bits(m.q_B, truth[k / 10 * 10].q_B)) << k;
    ASSERT_TRUE(same_bits(m.r_G_m, truth[k / 4 * 4].r_G_m)) << k;
    ASSERT_TRUE(same_bits(m.v_G_m_s, truth[k / 4 * 4].v_G_m_s)) << k;
  }
}

TEST(SensorsTiming, NoisySlowSensorRepeatsTheIdenticalMeasurement) {
  // Held values are repeated bit for bit (no fresh noise between updates).
  SensorConfig c;
  c.gyro.timing.rate_hz = 2.0;
  c.gyro.noise_sigma_rad_s = 0.01;
  c.star_tracker.timing.rate_hz = 2.0;
  c.star_tracker.noise_sigma_rad = Vec3::Constant(1e-4);
  SensorSuite s = configured(c, 8);
  SensorSample prev;
  for (int k = 0; k < 100; ++k) {
    const SensorSample m = s.sample(indexed_truth(k, k * kDt));
    if (k % 5 != 0) {
      ASSERT_TRUE(same_bits(m.omega_BI_B, prev.omega_BI_B)) << k;
      ASSERT_TRUE(same_bits(m.lambda_IB, prev.lambda_IB)) << k;
    } else if (k > 0) {
      ASSERT_FALSE(same_bits(m.omega_BI_B, prev.omega_BI_B)) << k;
    }
    prev = m;
  }
}

TEST(SensorsTiming, NonIntegerRateRatio) {
  // 3 Hz at 10 Hz: the n-th update is the first step with k·0.1 >= n/3, k_n = ceil(10n/3):
  // steps 0, 4, 7, 10, 14, 17, 20, ...
  SensorConfig c;
  c.gyro.timing.rate_hz = 3.0;
  SensorSuite s = configured(c, 1);
  int expected_src = 0;
  int n = 0;
  for (int k = 0; k < 3000; ++k) {
    if (k == (10 * n + 2) / 3) {
      expected_src = k;
      ++n;
    }
    ASSERT_EQ(gyro_src(s.sample(indexed_truth(k, k * kDt))), expected_src) << k;
  }
}

TEST(SensorsTiming, ScheduleStartsAtTheFirstSample) {
  // A scenario that starts at t0 = 0.3 s (not a multiple of the sensor period): a 2 Hz sensor
  // still updates every 5 control steps from the first one.
  SensorConfig c;
  c.gyro.timing.rate_hz = 2.0;
  SensorSuite s = configured(c, 1);
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(gyro_src(s.sample(indexed_truth(k, 0.3 + k * kDt))), k / 5 * 5) << k;
  }
}

TEST(SensorsTiming, NoScheduleDriftInLongRuns) {
  // Long runs (hours): the update steps stay exactly on the control grid. Times are formed as
  // the simulation forms them (t = t0 + k·dt, no accumulation).
  struct Case {
    double control_dt;
    double rate_hz;
    int every;
    int steps;
    double t0;
  };
  const Case cases[] = {
      {0.1, 5.0, 2, 120000, 0.0},     // 3.3 h
      {0.01, 20.0, 5, 300000, 0.0},   // 0.83 h
      {0.01, 10.0, 10, 600000, 0.0},  // 1.7 h
      {0.1, 2.0, 5, 100000, 5000.0},
  };
  for (const Case& cs : cases) {
    SensorConfig c;
    c.gyro.timing.rate_hz = cs.rate_hz;
    SensorSuite s = configured(c, 1, cs.control_dt);
    int bad = -1;
    TruthSnapshot tr;
    for (int k = 0; k < cs.steps && bad < 0; ++k) {
      tr.t_s = cs.t0 + k * cs.control_dt;
      tr.omega_BI_B.x() = double(k);
      if (gyro_src(s.sample(tr)) != k / cs.every * cs.every) {
        bad = k;
      }
    }
    EXPECT_EQ(bad, -1) << "rate " << cs.rate_hz << " Hz at dt " << cs.control_dt
                       << ": first off-grid step " << bad << " (t = " << cs.t0 + bad * cs.control_dt << " s)";
  }
}

TEST(SensorsTiming, LatencyMeasuresTheTruthOfEarlierSteps) {
  // Gyro 2 periods, star tracker 1, direction 3, navigation 0. Before the scenario has run for
  // the latency, the measurement is of the initial truth. Non-zero epoch t0 = 100 s.
  SensorConfig c;
  c.gyro.timing.latency_s = 2 * kDt;
  c.star_tracker.timing.latency_s = 1 * kDt;
  c.direction.timing.latency_s = 3 * kDt;
  SensorSuite s = configured(c, 1);
  std::vector<TruthSnapshot> truth;
  for (int k = 0; k < 300; ++k) {
    truth.push_back(indexed_truth(k, 100.0 + k * kDt));
    const SensorSample m = s.sample(truth.back());
    ASSERT_EQ(m.t_ns, std::llround(truth.back().t_s * 1e9));  // stamped now, not at the truth time
    ASSERT_TRUE(same_bits(m.omega_BI_B, truth[std::max(k - 2, 0)].omega_BI_B)) << k;
    ASSERT_TRUE(same_bits(m.lambda_IB, truth[std::max(k - 1, 0)].lambda_IB)) << k;
    ASSERT_TRUE(same_bits(m.q_B, truth[std::max(k - 3, 0)].q_B)) << k;
    ASSERT_TRUE(same_bits(m.r_G_m, truth[k].r_G_m)) << k;
    ASSERT_TRUE(same_bits(m.v_G_m_s, truth[k].v_G_m_s)) << k;
  }
}

TEST(SensorsTiming, LatencyBetweenStepsUsesTheLatestTruthAtOrBefore) {
  // Latency 0.25 s at 10 Hz: the truth at t − 0.25 s is held from the step before, k − 3.
  SensorConfig c;
  c.navigation.timing.latency_s = 0.25;
  SensorSuite s = configured(c, 1);
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(nav_src(s.sample(indexed_truth(k, k * kDt))), std::max(k - 3, 0)) << k;
  }
}

TEST(SensorsTiming, LatencyAndRateCombined) {
  // 2 Hz gyro with 2 periods of latency: updates at steps 5j, each of the truth at 5j − 2.
  SensorConfig c;
  c.gyro.timing.rate_hz = 2.0;
  c.gyro.timing.latency_s = 2 * kDt;
  SensorSuite s = configured(c, 1);
  for (int k = 0; k < 200; ++k) {
    ASSERT_EQ(gyro_src(s.sample(indexed_truth(k, k * kDt))), std::max(k / 5 * 5 - 2, 0)) << k;
  }
}

// ---------------------------------------------------------------------------------------------
// Determinism

SensorConfig everything_on() {
  SensorConfig c;
  c.gyro.timing = {5.0, 0.1, 0.05};
  c.gyro.noise_sigma_rad_s = 1e-3;
  c.gyro.bias_rad_s = Vec3(1e-4, 2e-4, -3e-4);
  c.gyro.bias_walk_sigma_rad_s_sqrt_s = 1e-5;
  c.gyro.quantization_rad_s = 1e-5;
  c.star_tracker.timing = {2.0, 0.2, 0.1};
  c.star_tracker.noise_sigma_rad = Vec3(1e-4, 1e-4, 3e-4);
  c.direction.timing = {0.0, 0.0, 0.02};
  c.direction.noise_sigma_rad = 1e-3;
  c.direction.fov_half_angle_rad = 1.2;
  c.navigation.timing = {1.0, 0.3, 0.01};
  c.navigation.position_sigma_m = 10.0;
  c.navigation.velocity_sigma_m_s = 0.1;
  return c;
}

std::vector<SensorSample> run(SensorSuite& s, int steps) {
  TruthGen gen(2718);
  std::vector<SensorSample> out;
  for (int k = 0; k < steps; ++k) {
    out.push_back(s.sample(gen.next(k * kDt)));
  }
  return out;
}

TEST(SensorsDeterminism, SameSeedSameSamplesDifferentSeedDiffers) {
  constexpr int kSteps = 3000;
  SensorSuite a = configured(everything_on(), 2024);
  SensorSuite b = configured(everything_on(), 2024);
  SensorSuite d = configured(everything_on(), 2025);
  const auto ra = run(a, kSteps);
  const auto rb = run(b, kSteps);
  const auto rd = run(d, kSteps);
  int differ = 0;
  int differ_gyro = 0;
  for (int k = 0; k < kSteps; ++k) {
    ASSERT_TRUE(same_sample(ra[k], rb[k])) << k;
    differ += same_sample(ra[k], rd[k]) ? 0 : 1;
    differ_gyro += same_bits(ra[k].omega_BI_B, rd[k].omega_BI_B) ? 0 : 1;
  }
  EXPECT_EQ(differ, kSteps);         // the direction sensor is noisy at every step
  EXPECT_EQ(differ_gyro, kSteps);    // and the gyro's value changes at every update
  EXPECT_EQ(a.counters().gyro_dropouts, b.counters().gyro_dropouts);
  EXPECT_EQ(a.counters().direction_out_of_fov, b.counters().direction_out_of_fov);
  EXPECT_TRUE(same_bits(a.gyro_bias(), b.gyro_bias()));
  EXPECT_FALSE(same_bits(a.gyro_bias(), d.gyro_bias()));
}

TEST(SensorsDeterminism, ReconfigureRestartsTheSequence) {
  // configure() resets all state (generator, cached normal deviate, history, schedules, bias,
  // counters): a second run after re-configuring repeats the first one exactly.
  SensorSuite a = configured(everything_on(), 77);
  const auto first = run(a, 777);  // odd number of normal draws in between is likely
  std::string err;
  ASSERT_TRUE(a.configure(everything_on(), 77, kDt, &err)) << err;
  EXPECT_EQ(a.counters().samples, 0u);
  const auto second = run(a, 777);
  for (std::size_t k = 0; k < first.size(); ++k) {
    ASSERT_TRUE(same_sample(first[k], second[k])) << k;
  }
}

// ---------------------------------------------------------------------------------------------
// Configuration validation

TEST(SensorsConfigure, RejectsInvalidConfigurations) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* what;
    void (*mutate)(SensorConfig&, double, double);
  };
  const Case cases[] = {
      {"negative gyro rate", [](SensorConfig& c, double, double) { c.gyro.timing.rate_hz = -1.0; }},
      {"negative nav rate", [](SensorConfig& c, double, double) { c.navigation.timing.rate_hz = -0.5; }},
      {"infinite rate", [](SensorConfig& c, double, double i) { c.star_tracker.timing.rate_hz = i; }},
      {"NaN rate", [](SensorConfig& c, double n, double) { c.direction.timing.rate_hz = n; }},
      {"negative latency", [](SensorConfig& c, double, double) { c.star_tracker.timing.latency_s = -0.1; }},
      {"NaN latency", [](SensorConfig& c, double n, double) { c.gyro.timing.latency_s = n; }},
      {"probability > 1", [](SensorConfig& c, double, double) { c.direction.timing.dropout_probability = 1.0000001; }},
      {"probability < 0", [](SensorConfig& c, double, double) { c.gyro.timing.dropout_probability = -0.01; }},
      {"NaN probability", [](SensorConfig& c, double n, double) { c.navigation.timing.dropout_probability = n; }},
      {"NaN gyro sigma", [](SensorConfig& c, double n, double) { c.gyro.noise_sigma_rad_s = n; }},
      {"negative gyro sigma", [](SensorConfig& c, double, double) { c.gyro.noise_sigma_rad_s = -1e-3; }},
      {"NaN bias walk", [](SensorConfig& c, double n, double) { c.gyro.bias_walk_sigma_rad_s_sqrt_s = n; }},
      {"negative quantization", [](SensorConfig& c, double, double) { c.gyro.quantization_rad_s = -1e-3; }},
      {"NaN bias", [](SensorConfig& c, double n, double) { c.gyro.bias_rad_s = Vec3(0.0, n, 0.0); }},
      {"infinite bias", [](SensorConfig& c, double, double i) { c.gyro.bias_rad_s = Vec3(i, 0.0, 0.0); }},
      {"NaN star sigma", [](SensorConfig& c, double n, double) { c.star_tracker.noise_sigma_rad = Vec3(0.0, n, 0.0); }},
      {"negative star sigma", [](SensorConfig& c, double, double) { c.star_tracker.noise_sigma_rad = Vec3(1e-4, 1e-4, -1e-4); }},
      {"NaN direction sigma", [](SensorConfig& c, double n, double) { c.direction.noise_sigma_rad = n; }},
      {"NaN field of view", [](SensorConfig& c, double n, double) { c.direction.fov_half_angle_rad = n; }},
      {"negative field of view", [](SensorConfig& c, double, double) { c.direction.fov_half_angle_rad = -0.1; }},
      {"NaN position sigma", [](SensorConfig& c, double n, double) { c.navigation.position_sigma_m = n; }},
      {"negative velocity sigma", [](SensorConfig& c, double, double) { c.navigation.velocity_sigma_m_s = -1.0; }},
      {"long boresight", [](SensorConfig& c, double, double) { c.direction.boresight_B = Vec3(0.0, 0.0, 1.001); }},
      {"short boresight", [](SensorConfig& c, double, double) { c.direction.boresight_B = Vec3(1.0, 1.0, 1.0) * 0.5; }},
      {"zero boresight", [](SensorConfig& c, double, double) { c.direction.boresight_B = Vec3::Zero(); }},
      {"NaN boresight", [](SensorConfig& c, double n, double) { c.direction.boresight_B = Vec3(n, 0.0, 1.0); }},
  };
  for (const Case& cs : cases) {
    SensorConfig c;
    cs.mutate(c, nan, inf);
    SensorSuite s;
    std::string err;
    EXPECT_FALSE(s.configure(c, 1, kDt, &err)) << cs.what;
    EXPECT_FALSE(err.empty()) << cs.what;
    EXPECT_FALSE(s.configure(c, 1, kDt, nullptr)) << cs.what << " (no error string)";
  }
  // Control period.
  for (double period : {0.0, -0.1, nan, inf}) {
    SensorSuite s;
    std::string err;
    EXPECT_FALSE(s.configure(SensorConfig{}, 1, period, &err)) << period;
    EXPECT_FALSE(err.empty());
  }
}

TEST(SensorsConfigure, AcceptsBoundaryValues) {
  SensorConfig c;
  c.gyro.timing.dropout_probability = 1.0;
  c.star_tracker.timing.dropout_probability = 0.0;
  c.direction.boresight_B = Vec3(1.0, -1.0, 1.0).normalized();
  c.direction.fov_half_angle_rad = 0.0;
  c.navigation.timing.rate_hz = 1000.0;  // faster than the control rate: every step
  SensorSuite s;
  std::string err;
  EXPECT_TRUE(s.configure(c, 1, kDt, &err)) << err;
  EXPECT_TRUE(s.configure(everything_on(), 1, kDt, &err)) << err;
}

TEST(SensorsConfigure, FasterThanControlRateUpdatesEveryStep) {
  SensorConfig c;
  c.navigation.timing.rate_hz = 1000.0;
  SensorSuite s = configured(c, 1);
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(nav_src(s.sample(indexed_truth(k, k * kDt))), k);
  }
}

}  // namespace
