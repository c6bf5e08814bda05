// SPDX-License-Identifier: Apache-2.0
// Actuator model: per-axis torque limit, first-order lag, and a command timeout after which
// the applied torque goes to zero. Ideal by default (no lag, 1 s timeout) but never without a
// limit: the default limit is kDefaultTorqueLimitNm per axis (10 N·m, the class of the largest
// reaction wheels and small CMGs: far above what the paper's controllers command, 2 N·m at
// most, so they are never clipped, yet physical, so a rogue or broken TorqueCommand of 1e9 N·m
// is applied as 10 N·m). A scenario with a real actuator sets [actuator] torque_limit_Nm; a
// limit above kMaxTorqueLimitNm is refused.
#pragma once

#include <cstdint>
#include <string>

#include "acs_sim/plant.hpp"

namespace acs::sim {

inline constexpr double kDefaultTorqueLimitNm = 10.0;
inline constexpr double kMaxTorqueLimitNm = 1.0e4;

struct ActuatorConfig {
  // Per axis, clipped (the actuator's physics); default kDefaultTorqueLimitNm.
  Vec3 torque_limit_Nm = Vec3::Constant(kDefaultTorqueLimitNm);
  double lag_time_constant_s = 0.0;            // 0: no lag
  double command_timeout_s = 1.0;              // no command for this long: torque → 0
};

// Whether a configuration keeps the default limit (plots draw no limit line then; campaigns
// do not scale it).
inline bool default_torque_limit(const ActuatorConfig& c) {
  return (c.torque_limit_Nm.array() == kDefaultTorqueLimitNm).all();
}

class Actuator {
 public:
  bool configure(const ActuatorConfig& config, std::string* error);

  // The torque applied over [t_s, t_s + dt_s] (held constant over the interval: the mean of
  // the lag's response), given this step's command if one arrived.
  Vec3 apply(double t_s, double dt_s, bool command_received, const Vec3& command_B_Nm);

  bool timed_out() const { return timed_out_; }
  std::uint64_t timeouts() const { return timeouts_; }
  // The lag output at the end of the last apply() interval (= the start of the next one).
  const Vec3& lag_state() const { return state_; }

 private:
  ActuatorConfig config_{};
  Vec3 commanded_ = Vec3::Zero();
  Vec3 state_ = Vec3::Zero();  // lag output at the start of the interval
  double last_command_s_ = 0.0;
  bool have_command_ = false;
  bool timed_out_ = false;
  std::uint64_t timeouts_ = 0;
};

}  // namespace acs::sim
