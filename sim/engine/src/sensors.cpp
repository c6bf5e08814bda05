// SPDX-License-Identifier: Apache-2.0
#include "acs_sim/sensors.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace acs::sim {

namespace {

bool finite_non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

bool check_timing(const SensorTiming& t, const char* name, std::string* error) {
  if (!finite_non_negative(t.rate_hz) || !finite_non_negative(t.latency_s) ||
      !finite_non_negative(t.dropout_probability) || t.dropout_probability > 1.0) {
    if (error != nullptr) {
      *error = std::string(name) +
               ": rate_hz and latency_s must be finite and >= 0, dropout_probability in [0, 1]";
    }
    return false;
  }
  return true;
}

// Unit vector perpendicular to the unit vector a.
Vec3 perpendicular(const Vec3& a) {
  Eigen::Index i = 0;
  a.cwiseAbs().minCoeff(&i);
  Vec3 e = Vec3::Unit(i);
  return (e - a * a.dot(e)).normalized();
}

}  // namespace

bool SensorSuite::configure(const SensorConfig& c, std::uint64_t seed, double control_period_s,
                            std::string* error) {
  if (!check_timing(c.gyro.timing, "gyro", error) ||
      !check_timing(c.star_tracker.timing, "star_tracker", error) ||
      !check_timing(c.direction.timing, "direction_sensor", error) ||
      !check_timing(c.navigation.timing, "navigation", error)) {
    return false;
  }
  const bool sigmas_ok =
      finite_non_negative(c.gyro.noise_sigma_rad_s) &&
      finite_non_negative(c.gyro.bias_walk_sigma_rad_s_sqrt_s) &&
      finite_non_negative(c.gyro.quantization_rad_s) && c.gyro.bias_rad_s.allFinite() &&
      finite_non_negative(c.star_tracker.noise_sigma_rad.x()) &&
      finite_non_negative(c.star_tracker.noise_sigma_rad.y()) &&
      finite_non_negative(c.star_tracker.noise_sigma_rad.z()) &&
      finite_non_negative(c.direction.noise_sigma_rad) &&
      finite_non_negative(c.direction.fov_half_angle_rad) &&
      finite_non_negative(c.navigation.position_sigma_m) &&
      finite_non_negative(c.navigation.velocity_sigma_m_s);
  if (!sigmas_ok) {
    if (error != nullptr) {
      *error = "sensor noise, bias, quantization and field of view must be finite and >= 0";
    }
    return false;
  }
  if (!c.direction.boresight_B.allFinite() ||
      std::fabs(c.direction.boresight_B.norm() - 1.0) > 1e-6) {
    if (error != nullptr) {
      *error = "direction_sensor.boresight_B must be a unit vector";
    }
    return false;
  }
  if (!(std::isfinite(control_period_s) && control_period_s > 0.0)) {
    if (error != nullptr) {
      *error = "control period must be > 0";
    }
    return false;
  }
  config_ = c;
  period_s_ = control_period_s;
  rng_.seed(seed);
  normal_.reset();
  uniform_.reset();
  history_.clear();
  max_latency_s_ = std::fmax(std::fmax(c.gyro.timing.latency_s, c.star_tracker.timing.latency_s),
                             std::fmax(c.direction.timing.latency_s, c.navigation.timing.latency_s));
  gyro_ = Channel{c.gyro.timing, 0.0, false, false, 0.0};
  star_ = Channel{c.star_tracker.timing, 0.0, false, false, 0.0};
  dir_ = Channel{c.direction.timing, 0.0, false, false, 0.0};
  nav_ = Channel{c.navigation.timing, 0.0, false, false, 0.0};
  gyro_bias_ = c.gyro.bias_rad_s;
  // No gyro update yet: the bias walks from the first update on, whatever the epoch of the
  // first sample (a scenario need not start at t = 0).
  last_gyro_update_s_ = std::numeric_limits<double>::quiet_NaN();
  held_ = SensorSample{};
  sequence_ = 0;
  counters_ = SensorCounters{};
  return true;
}

const TruthSnapshot& SensorSuite::delayed(double latency_s) const {
  const double wanted = history_.back().t_s - latency_s + 1e-9;
  if (history_.front().t_s > wanted) {
    return history_.front();  // latency longer than the run so far (no scan of the history)
  }
  for (auto it = history_.rbegin(); it != history_.rend(); ++it) {
    if (it->t_s <= wanted) {
      return *it;
    }
  }
  return history_.front();  // before the scenario had run for the latency: the initial truth
}

// Update schedule: a channel's first update is at its first sample (anchor), the n-th after it
// at the first control step with t >= anchor + n / rate_hz. n is recomputed from the time, not
// accumulated by adding periods: that sum's rounding drifts past the tolerance within hours
// (e.g. 5 Hz at 10 Hz control slipped one step after 2.75 h) and put updates off the grid.
// A sensor at least as fast as the control rate updates at every control step (as rate 0):
// the schedule is only computed for slower ones, whose n stays far below 2^53 for any run the
// engine accepts (duration <= kMaxDurationS), so the search below ends in a step or two. A
// huge rate (1e300) used to spin there forever (n + 1 == n once n > 2^53); the loop is also
// bounded outright.
bool SensorSuite::due(Channel& c, double t_s) {
  constexpr double kTol = 1e-9;
  const double rate = c.timing.rate_hz;
  if (rate <= 0.0 || rate * period_s_ >= 1.0) {
    return true;
  }
  if (!c.started) {
    c.started = true;
    c.anchor_s = t_s;
  } else if (t_s + kTol < c.next_update_s) {
    return false;
  }
  double n = std::floor((t_s + kTol - c.anchor_s) * rate) + 1.0;
  for (int guard = 0; guard < 8 && c.anchor_s + n / rate <= t_s + kTol; ++guard) {
    n += 1.0;  // guards the rounding of the floor
  }
  c.next_update_s = c.anchor_s + n / rate;
  if (!(c.next_update_s > t_s)) {
    c.next_update_s = t_s + period_s_;  // n lost to rounding: next step at the latest
  }
  return true;
}

bool SensorSuite::dropout(const Channel& c) {
  return c.timing.dropout_probability > 0.0 && uniform_(rng_) < c.timing.dropout_probability;
}

SensorSample SensorSuite::sample(const TruthSnapshot& truth) {
  history_.push_back(truth);
  while (history_.size() > 2 && history_[1].t_s <= truth.t_s - max_latency_s_ - 1e-9) {
    history_.pop_front();
  }
  const double t = truth.t_s;
  ++counters_.samples;
  held_.sequence = ++sequence_;
  held_.t_ns = std::llround(t * 1e9);

  if (due(gyro_, t)) {
    const TruthSnapshot& tr = delayed(config_.gyro.timing.latency_s);
    const GyroConfig& g = config_.gyro;
    if (g.bias_walk_sigma_rad_s_sqrt_s > 0.0 && std::isfinite(last_gyro_update_s_) &&
        t > last_gyro_update_s_) {
      const double s = g.bias_walk_sigma_rad_s_sqrt_s * std::sqrt(t - last_gyro_update_s_);
      gyro_bias_ += s * Vec3(normal_(rng_), normal_(rng_), normal_(rng_));
    }
    last_gyro_update_s_ = t;
    Vec3 w = tr.omega_BI_B + gyro_bias_;
    if (g.noise_sigma_rad_s > 0.0) {
      w += g.noise_sigma_rad_s * Vec3(normal_(rng_), normal_(rng_), normal_(rng_));
    }
    if (g.quantization_rad_s > 0.0) {
      for (int i = 0; i < 3; ++i) {
        w[i] = g.quantization_rad_s * std::round(w[i] / g.quantization_rad_s);
      }
    }
    held_.omega_BI_B = w;
    held_.omega_valid = !dropout(gyro_);
    counters_.gyro_dropouts += held_.omega_valid ? 0 : 1;
  }

  if (due(star_, t)) {
    const TruthSnapshot& tr = delayed(config_.star_tracker.timing.latency_s);
    const Vec3& sig = config_.star_tracker.noise_sigma_rad;
    Quat q = tr.lambda_IB;
    if (sig.maxCoeff() > 0.0) {
      // Error rotation about body axes: Λ_meas = Λ_IB ∘ δΛ, δΛ = exp(δθ/2).
      const Vec3 dtheta = sig.cwiseProduct(Vec3(normal_(rng_), normal_(rng_), normal_(rng_)));
      const double a = dtheta.norm();
      Quat dq = Quat::Identity();
      if (a > 0.0) {
        const Vec3 axis = dtheta / a;
        dq = Quat(std::cos(0.5 * a), std::sin(0.5 * a) * axis.x(), std::sin(0.5 * a) * axis.y(),
                  std::sin(0.5 * a) * axis.z());
      }
      q = (q * dq).normalized();
    }
    held_.lambda_IB = q;
    held_.attitude_time_valid = config_.star_tracker.time_tagged;
    held_.attitude_t_ns = held_.attitude_time_valid ? std::llround(tr.t_s * 1e9) : 0;
    held_.attitude_valid = !dropout(star_);
    counters_.star_tracker_dropouts += held_.attitude_valid ? 0 : 1;
  }

  if (due(dir_, t)) {
    const TruthSnapshot& tr = delayed(config_.direction.timing.latency_s);
    const DirectionSensorConfig& d = config_.direction;
    Vec3 q = tr.q_B;
    if (d.noise_sigma_rad > 0.0) {
      const Vec3 e1 = perpendicular(q);
      const Vec3 e2 = q.cross(e1);
      q = (q + d.noise_sigma_rad * (normal_(rng_) * e1 + normal_(rng_) * e2)).normalized();
    }
    const double off_axis = std::atan2(tr.q_B.cross(d.boresight_B).norm(), tr.q_B.dot(d.boresight_B));
    const bool in_fov = off_axis <= d.fov_half_angle_rad;
    const bool dropped = dropout(dir_);
    held_.q_B = q;
    held_.q_B_valid = in_fov && !dropped;
    counters_.direction_out_of_fov += in_fov ? 0 : 1;
    // Each invalid update is counted once: out of the field of view, else as a dropout (the
    // dropout draw is made either way, so the random sequence does not depend on geometry).
    counters_.direction_dropouts += (in_fov && dropped) ? 1 : 0;
  }

  if (due(nav_, t)) {
    const TruthSnapshot& tr = delayed(config_.navigation.timing.latency_s);
    const NavigationConfig& n = config_.navigation;
    Vec3 r = tr.r_G_m;
    Vec3 v = tr.v_G_m_s;
    if (n.position_sigma_m > 0.0) {
      r += n.position_sigma_m * Vec3(normal_(rng_), normal_(rng_), normal_(rng_));
    }
    if (n.velocity_sigma_m_s > 0.0) {
      v += n.velocity_sigma_m_s * Vec3(normal_(rng_), normal_(rng_), normal_(rng_));
    }
    held_.r_G_m = r;
    held_.v_G_m_s = v;
    held_.nav_time_valid = n.time_tagged;
    held_.nav_t_ns = held_.nav_time_valid ? std::llround(tr.t_s * 1e9) : 0;
    held_.nav_valid = !dropout(nav_);
    counters_.navigation_dropouts += held_.nav_valid ? 0 : 1;
  }
  return held_;
}

}  // namespace acs::sim
