// Actuator model: per-axis torque limit, first-order lag, and a command timeout after which
// the applied torque goes to zero. Ideal by default (no limit, no lag, 1 s timeout).
#pragma once

#include <cstdint>
#include <string>

#include "acs_sim/plant.hpp"

namespace acs::sim {

struct ActuatorConfig {
  Vec3 torque_limit_Nm = Vec3::Constant(1e9);  // per axis, clipped (the actuator's physics)
  double lag_time_constant_s = 0.0;            // 0: no lag
  double command_timeout_s = 1.0;              // no command for this long: torque → 0
};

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
