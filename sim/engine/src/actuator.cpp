// SPDX-License-Identifier: Apache-2.0
#include "acs_sim/actuator.hpp"

#include <cmath>

namespace acs::sim {

bool Actuator::configure(const ActuatorConfig& c, std::string* error) {
  const bool ok = c.torque_limit_Nm.allFinite() && c.torque_limit_Nm.minCoeff() > 0.0 &&
                  c.torque_limit_Nm.maxCoeff() <= kMaxTorqueLimitNm &&
                  std::isfinite(c.lag_time_constant_s) && c.lag_time_constant_s >= 0.0 &&
                  std::isfinite(c.command_timeout_s) && c.command_timeout_s > 0.0;
  if (!ok) {
    if (error != nullptr) {
      *error = "actuator: torque_limit_Nm in (0, 1e4] N m, lag_time_constant_s >= 0, "
               "command_timeout_s > 0";
    }
    return false;
  }
  config_ = c;
  commanded_.setZero();
  state_.setZero();
  last_command_s_ = 0.0;
  have_command_ = false;
  timed_out_ = false;
  timeouts_ = 0;
  return true;
}

Vec3 Actuator::apply(double t_s, double dt_s, bool command_received, const Vec3& command_B_Nm) {
  if (command_received && command_B_Nm.allFinite()) {
    commanded_ = command_B_Nm.cwiseMax(-config_.torque_limit_Nm).cwiseMin(config_.torque_limit_Nm);
    last_command_s_ = t_s;
    have_command_ = true;
    timed_out_ = false;
  } else if (!have_command_ || t_s - last_command_s_ >= config_.command_timeout_s - 1e-9) {
    if (have_command_ && !timed_out_) {
      ++timeouts_;
    }
    timed_out_ = have_command_;
    commanded_.setZero();
  }
  const double T = config_.lag_time_constant_s;
  if (T <= 0.0 || dt_s <= 0.0) {
    state_ = commanded_;
    return commanded_;
  }
  const double x = dt_s / T;
  const double a = std::exp(-x);
  // Interval mean weight (T/Δt)(1 − e^{−Δt/T}), with expm1: 1 − e^{−x} cancels for Δt ≪ T.
  const double w = -std::expm1(-x) / x;
  const Vec3 mean = commanded_ + (state_ - commanded_) * w;
  state_ = commanded_ + (state_ - commanded_) * a;
  return mean;
}

}  // namespace acs::sim
