// SPDX-License-Identifier: Apache-2.0
// The core math tests' own reference implementations, shared by tests/unit/test_core_*.cpp:
// an explicit scalar-first Hamilton product, the sandwich rotations built on it, random unit
// vectors and quaternions, 4th-order finite differences and a relative-error assertion.
// None of this calls the core: it is what the core is checked against.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <type_traits>

#include "acs/types.hpp"

namespace core_test {

using acs::Mat3;
using acs::Quat;
using acs::Vec3;

// ---- The test's own quaternion algebra (scalar first, Hamilton product) -------------------
struct TQ {
  double w = 1.0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

inline TQ from_core(const Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }
inline Quat to_core(const TQ& q) { return Quat(q.w, q.x, q.y, q.z); }
inline TQ pure(const Vec3& v) { return {0.0, v[0], v[1], v[2]}; }
inline Vec3 vec(const TQ& q) { return Vec3(q.x, q.y, q.z); }
inline TQ conj(const TQ& q) { return {q.w, -q.x, -q.y, -q.z}; }
inline TQ add(const TQ& a, const TQ& b) { return {a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z}; }
inline TQ scale(const TQ& q, double s) { return {s * q.w, s * q.x, s * q.y, s * q.z}; }
inline double qnorm(const TQ& q) {
  return std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
}

// (a0 + a)(b0 + b) = a0 b0 − a·b + a0 b + b0 a + a × b, every component written out.
inline TQ mul(const TQ& a, const TQ& b) {
  TQ r;
  r.w = a.w * b.w - (a.x * b.x + a.y * b.y + a.z * b.z);
  r.x = a.w * b.x + b.w * a.x + (a.y * b.z - a.z * b.y);
  r.y = a.w * b.y + b.w * a.y + (a.z * b.x - a.x * b.z);
  r.z = a.w * b.z + b.w * a.z + (a.x * b.y - a.y * b.x);
  return r;
}

// v_B = Λ̃ ∘ v ∘ Λ with the test's product.
inline Vec3 sandwich_to_body(const TQ& lam, const Vec3& v) {
  return vec(mul(mul(conj(lam), pure(v)), lam));
}
// v_R = Λ ∘ v ∘ Λ̃.
inline Vec3 sandwich_to_ref(const TQ& lam, const Vec3& v) {
  return vec(mul(mul(lam, pure(v)), conj(lam)));
}

// C_BR: v_B = C v_R, built column by column from the sandwich.
inline Mat3 dcm_to_body(const TQ& lam) {
  Mat3 c;
  for (int i = 0; i < 3; ++i) c.col(i) = sandwich_to_body(lam, Vec3::Unit(i));
  return c;
}

// [w×]: skew(w) v = w × v.
inline Mat3 skew(const Vec3& w) {
  Mat3 s;
  s << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return s;
}

// Closed-form exponential exp(ω t / 2) of a constant rate ω.
inline TQ exp_half(const Vec3& w, double t) {
  const double n = w.norm();
  const double h = 0.5 * n * t;
  const double s = std::sin(h) / n;
  return {std::cos(h), s * w[0], s * w[1], s * w[2]};
}

inline double max_abs_diff(const TQ& a, const TQ& b) {
  return std::max({std::fabs(a.w - b.w), std::fabs(a.x - b.x), std::fabs(a.y - b.y),
                   std::fabs(a.z - b.z)});
}

// ---- Random inputs -------------------------------------------------------------------------
struct Rng {
  explicit Rng(std::uint64_t seed) : g(seed) {}
  double uni(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(g); }
  double gauss() { return std::normal_distribution<double>(0.0, 1.0)(g); }
  Vec3 vec3(double lo, double hi) { return Vec3(uni(lo, hi), uni(lo, hi), uni(lo, hi)); }
  Vec3 unit3() {
    Vec3 v(gauss(), gauss(), gauss());
    return v / v.norm();
  }
  TQ unit_quat() {
    TQ q{gauss(), gauss(), gauss(), gauss()};
    return scale(q, 1.0 / qnorm(q));
  }
  std::mt19937_64 g;
};

// ---- 4th-order central differences ---------------------------------------------------------
template <class F>
auto fd1(F f, double t, double h) {
  using V = std::decay_t<decltype(f(t))>;
  const V a = f(t - 2 * h), b = f(t - h), c = f(t + h), d = f(t + 2 * h);
  return V((a - 8.0 * b + 8.0 * c - d) / (12.0 * h));
}
template <class F>
auto fd2(F f, double t, double h) {
  using V = std::decay_t<decltype(f(t))>;
  const V a = f(t - 2 * h), b = f(t - h), m = f(t), c = f(t + h), d = f(t + 2 * h);
  return V((-a + 16.0 * b - 30.0 * m + 16.0 * c - d) / (12.0 * h * h));
}

// ‖got − want‖ ≤ rel · max(‖got‖, ‖want‖) + abs_floor.
inline ::testing::AssertionResult near_rel(const Vec3& got, const Vec3& want, double rel,
                                           double abs_floor = 0.0) {
  const double err = (got - want).norm();
  const double lim = rel * std::max(got.norm(), want.norm()) + abs_floor;
  if (err <= lim) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "got " << got.transpose() << " want " << want.transpose() << " |err| " << err
         << " > " << lim << " (rel err " << err / std::max(want.norm(), 1e-300) << ")";
}

}  // namespace core_test
