// SPDX-License-Identifier: Apache-2.0
#include "acs/pass_predictor.hpp"

#include <cmath>

#include "acs/quaternion.hpp"

namespace acs {

void PassPredictor::configure(const Vec3& s_G, const Vec3& up_G, double elevation_mask_rad,
                              const EarthModel& earth, const PassPredictorParams& params) noexcept {
  s_G_ = s_G;
  up_G_ = up_G;
  sin_mask_ = std::sin(elevation_mask_rad);
  earth_ = earth;
  p_ = params;
  reset();
}

void PassPredictor::reset() noexcept {
  phase_ = Phase::kIdle;
  latest_ = PassPrediction{};
  work_ = PassPrediction{};
}

std::uint32_t PassPredictor::cycles_per_search() const noexcept {
  const double per_cycle = p_.step_s * static_cast<double>(p_.steps_per_cycle);
  if (!(per_cycle > 0.0)) {
    return 0;
  }
  return static_cast<std::uint32_t>(std::ceil(p_.horizon_s / per_cycle));
}

double PassPredictor::sin_elevation(const Vec3& r_G) const noexcept {
  const Vec3 los = r_G - s_G_;  // station → spacecraft
  const double range = los.norm();
  if (!(range > 1.0)) {
    return -1.0;  // on the station: no direction (never divides by ~0)
  }
  return up_G_.dot(los) / range;
}

void PassPredictor::rk4(Vec3& r, Vec3& v) const noexcept {
  const double h = p_.step_s;
  const Vec3 a1 = two_body_accel_rotating(r, v, earth_);
  const Vec3 r2 = r + 0.5 * h * v;
  const Vec3 v2 = v + 0.5 * h * a1;
  const Vec3 a2 = two_body_accel_rotating(r2, v2, earth_);
  const Vec3 r3 = r + 0.5 * h * v2;
  const Vec3 v3 = v + 0.5 * h * a2;
  const Vec3 a3 = two_body_accel_rotating(r3, v3, earth_);
  const Vec3 r4 = r + h * v3;
  const Vec3 v4 = v + h * a3;
  const Vec3 a4 = two_body_accel_rotating(r4, v4, earth_);
  r += (h / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4);
  v += (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
}

double PassPredictor::refine(const Vec3& r_a, const Vec3& v_a, const Vec3& r_b, const Vec3& v_b,
                             double t_a, double f_a, Vec3& r_at) const noexcept {
  const double h = p_.step_s;
  // Cubic Hermite position on s in [0, 1]: h00 r_a + h10 h v_a + h01 r_b + h11 h v_b.
  const auto position = [&](double s) {
    const double s2 = s * s;
    const double s3 = s2 * s;
    return Vec3((2.0 * s3 - 3.0 * s2 + 1.0) * r_a + (s3 - 2.0 * s2 + s) * h * v_a +
                (-2.0 * s3 + 3.0 * s2) * r_b + (s3 - s2) * h * v_b);
  };
  double lo = 0.0;
  double hi = 1.0;
  const bool rising = f_a < 0.0;  // the sign of f at lo
  for (int i = 0; i < kRefineIterations; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double f = sin_elevation(position(mid)) - sin_mask_;
    if ((f < 0.0) == rising) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  r_at = position(hi);
  return t_a + hi * h;
}

void PassPredictor::start(double t_s, const Vec3& r_G, const Vec3& v_G) noexcept {
  if (phase_ != Phase::kIdle || !std::isfinite(t_s) || !all_finite(r_G, v_G) ||
      !(r_G.norm() >= kMinRadius_m && r_G.norm() <= kMaxRadius_m)) {
    return;
  }
  t_s_ = t_s;
  t_end_s_ = t_s + p_.horizon_s;
  r_G_ = r_G;
  v_G_ = v_G;
  f_ = sin_elevation(r_G) - sin_mask_;
  f_prev_ = f_;
  work_ = PassPrediction{};
  work_.searched_from_s = t_s;
  // Starting inside a pass: that pass is not predicted (it is seen); wait for its end first.
  phase_ = f_ >= 0.0 ? Phase::kWaitBelow : Phase::kWaitAos;
}

std::uint32_t PassPredictor::advance() noexcept {
  std::uint32_t steps = 0;
  while (phase_ != Phase::kIdle && steps < p_.steps_per_cycle) {
    const Vec3 r_a = r_G_;
    const Vec3 v_a = v_G_;
    const double t_a = t_s_;
    const double f_a = f_;
    rk4(r_G_, v_G_);
    t_s_ = t_a + p_.step_s;
    ++steps;
    const double radius = r_G_.norm();
    if (!all_finite(r_G_, v_G_) || !(radius >= kMinRadius_m && radius <= kMaxRadius_m)) {
      // Into the Earth, out of near-Earth space or diverged (an absurd state that passed
      // validation): the search ends with what it found so far.
      finish();
      return steps;
    }
    f_ = sin_elevation(r_G_) - sin_mask_;
    switch (phase_) {
      case Phase::kWaitBelow:
        if (f_ < 0.0) {
          phase_ = Phase::kWaitAos;
        }
        break;
      case Phase::kWaitAos:
        if (f_ >= 0.0) {
          Vec3 r_aos;
          work_.aos_s = refine(r_a, v_a, r_G_, v_G_, t_a, f_a, r_aos);
          work_.aos_found = true;
          // Spacecraft → station at AOS, from G to I: v_I = Λ_IG ∘ v_G ∘ Λ̃_IG.
          const Vec3 los_G = s_G_ - r_aos;
          const double n = los_G.norm();
          const Vec3 u_G = n > 1.0 ? Vec3(los_G / n) : Vec3(-up_G_);
          work_.los_I_at_aos = to_ref(about_z(earth_rotation_angle(work_.aos_s, earth_)), u_G);
          work_.max_elevation_rad = std::asin(std::fmin(1.0, f_ + sin_mask_));
          phase_ = Phase::kWaitLos;
        }
        break;
      case Phase::kWaitLos: {
        // Three consecutive samples f_prev_, f_a, f_ (h apart): at a top (f_a the largest),
        // the parabola through them gives the maximum between the samples.
        double top = f_;
        if (f_ < f_a && f_a >= f_prev_) {
          const double a = 0.5 * (f_prev_ - 2.0 * f_a + f_);
          const double b = 0.5 * (f_ - f_prev_);
          top = a < 0.0 ? f_a - b * b / (4.0 * a) : f_a;
        }
        work_.max_elevation_rad = std::fmax(
            work_.max_elevation_rad, std::asin(std::fmin(1.0, std::fmax(-1.0, top + sin_mask_))));
        if (f_ < 0.0) {
          Vec3 r_los;
          work_.los_s = refine(r_a, v_a, r_G_, v_G_, t_a, f_a, r_los);
          work_.los_found = true;
          finish();
          return steps;
        }
        break;
      }
      case Phase::kIdle:
        break;
    }
    f_prev_ = f_a;
    if (t_s_ >= t_end_s_) {
      finish();
    }
  }
  return steps;
}

void PassPredictor::finish() noexcept {
  work_.valid = true;
  work_.searched_to_s = t_s_;
  latest_ = work_;
  phase_ = Phase::kIdle;
}

}  // namespace acs
