// SPDX-License-Identifier: Apache-2.0
// Sensor models. Each sensor has its own update rate, latency and dropout probability; all
// are ideal by default (rate 0 = every control step, no latency, no noise, no dropouts), so
// the paper's examples run on perfect data.
//
// Between two updates a sensor repeats its last measurement (a real sample-and-hold); the
// latency delays the truth a measurement is made from; a dropout marks that update invalid.
// Every random draw comes from one seeded generator in a fixed order, so a scenario and seed
// give byte-identical samples.
#pragma once

#include <cstdint>
#include <deque>
#include <random>
#include <string>

#include "acs_sim/sample.hpp"

namespace acs::sim {

struct SensorTiming {
  double rate_hz = 0.0;              // 0: a new measurement every control step
  double latency_s = 0.0;            // the measurement is of the truth this long ago
  double dropout_probability = 0.0;  // each update independently invalid with this chance
};

struct GyroConfig {
  SensorTiming timing{};
  double noise_sigma_rad_s = 0.0;         // white noise per axis, per measurement
  Vec3 bias_rad_s = Vec3::Zero();         // initial bias
  double bias_walk_sigma_rad_s_sqrt_s = 0.0;  // bias random walk: sigma * sqrt(dt) per update
  double quantization_rad_s = 0.0;        // 0 = none
};

struct StarTrackerConfig {
  SensorTiming timing{};
  Vec3 noise_sigma_rad = Vec3::Zero();    // small-angle attitude noise about each body axis
  bool time_tagged = false;               // the sample carries the measurement time
};

struct DirectionSensorConfig {
  SensorTiming timing{};
  double noise_sigma_rad = 0.0;           // angular noise of the measured direction
  Vec3 boresight_B = Vec3::UnitZ();       // field-of-view axis
  double fov_half_angle_rad = 3.2;        // > π: no field-of-view limit
};

struct NavigationConfig {
  SensorTiming timing{};
  double position_sigma_m = 0.0;          // per axis, Greenwich frame
  double velocity_sigma_m_s = 0.0;
  bool time_tagged = false;               // the sample carries the fix's time
};

struct SensorConfig {
  GyroConfig gyro{};
  StarTrackerConfig star_tracker{};
  DirectionSensorConfig direction{};
  NavigationConfig navigation{};
};

// The truth one control step sees.
struct TruthSnapshot {
  double t_s = 0.0;
  Quat lambda_IB = Quat::Identity();
  Vec3 omega_BI_B = Vec3::Zero();
  Vec3 r_G_m = Vec3::Zero();
  Vec3 v_G_m_s = Vec3::Zero();
  Vec3 q_B = Vec3::UnitX();               // true target direction in B
};

// Counts of what the sensors did, for telemetry and the fault tests.
struct SensorCounters {
  std::uint64_t samples = 0;
  std::uint64_t gyro_dropouts = 0;
  std::uint64_t star_tracker_dropouts = 0;
  std::uint64_t direction_dropouts = 0;
  std::uint64_t direction_out_of_fov = 0;
  std::uint64_t navigation_dropouts = 0;
};

class SensorSuite {
 public:
  // Validates the configuration (rates, sigmas, probabilities finite and >= 0, probabilities
  // <= 1, boresight unit). Returns false with a reason in *error.
  bool configure(const SensorConfig& config, std::uint64_t seed, double control_period_s,
                 std::string* error);

  // Called once per control step, in time order, with the current truth. Produces the
  // sample the controller receives at truth.t_s.
  SensorSample sample(const TruthSnapshot& truth);

  const SensorCounters& counters() const { return counters_; }
  const Vec3& gyro_bias() const { return gyro_bias_; }

 private:
  struct Channel {
    SensorTiming timing{};
    double next_update_s = 0.0;
    bool valid = false;
    // Update schedule anchor_s + n / rate_hz, counted from the channel's first update (an
    // integer count, so the schedule does not drift with accumulated rounding).
    bool started = false;
    double anchor_s = 0.0;
  };
  const TruthSnapshot& delayed(double latency_s) const;
  bool due(Channel& c, double t_s);
  bool dropout(const Channel& c);

  SensorConfig config_{};
  double period_s_ = 0.1;
  std::mt19937_64 rng_{};
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::deque<TruthSnapshot> history_;
  double max_latency_s_ = 0.0;
  Channel gyro_{}, star_{}, dir_{}, nav_{};
  Vec3 gyro_bias_ = Vec3::Zero();
  double last_gyro_update_s_ = 0.0;
  SensorSample held_{};
  std::uint64_t sequence_ = 0;
  SensorCounters counters_{};
};

}  // namespace acs::sim
