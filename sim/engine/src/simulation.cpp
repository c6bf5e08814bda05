// SPDX-License-Identifier: Apache-2.0
#include "acs_sim/simulation.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace acs::sim {

namespace {
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

std::string fmt(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

double angle_deg(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * kRadToDeg;
}
}  // namespace

bool Simulation::configure(const SimulationConfig& c, ControllerPort& port, std::string* error) {
  auto fail = [error](const std::string& why) {
    if (error != nullptr) {
      *error = why;
    }
    return false;
  };
  if (!(std::isfinite(c.duration_s) && c.duration_s > 0.0)) {
    return fail("duration must be > 0");
  }
  if (c.duration_s > kMaxDurationS) {
    return fail("duration " + fmt(c.duration_s) + " s is past the limit of " + fmt(kMaxDurationS) +
                " s");
  }
  if (!(std::isfinite(c.control_period_s) && c.control_period_s > 0.0)) {
    return fail("control period must be > 0");
  }
  if (c.duration_s / c.control_period_s > static_cast<double>(kMaxSteps)) {
    return fail("duration " + fmt(c.duration_s) + " s at a control period of " +
                fmt(c.control_period_s) + " s is more than " +
                std::to_string(kMaxSteps) + " control steps");
  }
  // The integrator cannot cover one control period in fewer than period / max_step_s steps.
  if (c.control_period_s / c.plant.max_step_s >
      static_cast<double>(c.plant.max_steps_per_call)) {
    return fail("integrator.max_step_s = " + fmt(c.plant.max_step_s) +
                " s would take more than " + std::to_string(c.plant.max_steps_per_call) +
                " integrator steps per control period of " + fmt(c.control_period_s) +
                " s (the limit per period); use at least " +
                fmt(c.control_period_s / static_cast<double>(c.plant.max_steps_per_call)) + " s");
  }
  if (!c.e_B.allFinite() || std::fabs(c.e_B.norm() - 1.0) > 1e-6) {
    return fail("pointing axis e_B must be a unit vector");
  }
  if (c.target.kind == TargetSpec::Kind::kInertialDirection &&
      (!c.target.q_I.allFinite() || std::fabs(c.target.q_I.norm() - 1.0) > 1e-6)) {
    return fail("target direction q_I must be a unit vector");
  }
  for (std::size_t i = 1; i < c.commands.size(); ++i) {
    if (c.commands[i].t_s < c.commands[i - 1].t_s) {
      return fail("commands must be in time order");
    }
  }
  std::string why;
  if (!plant_.configure(c.plant, c.initial, &why)) {
    return fail("plant: " + why);
  }
  if (!sensors_.configure(c.sensors, c.seed, c.control_period_s, &why)) {
    return fail("sensors: " + why);
  }
  if (!actuator_.configure(c.actuator, &why)) {
    return fail(why);
  }
  config_ = c;
  port_ = &port;
  if (c.target.kind == TargetSpec::Kind::kGroundStation) {
    double x = 0.0;
    double y = 0.0;
    double z = 0.0;
    std::vector<double> m(9);  // local east-north-up axes in G, row-major (columns e, n, u)
    GeographicLib::Geocentric::WGS84().Forward(c.target.lat_rad * kRadToDeg,
                                               c.target.lon_rad * kRadToDeg, c.target.height_m,
                                               x, y, z, m);
    station_G_m_ = Vec3(x, y, z);
    enu_to_G_ << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  }
  goal_B_ = c.e_B;
  next_command_ = 0;
  step_ = 0;
  total_steps_ = static_cast<std::uint64_t>(std::llround(c.duration_s / c.control_period_s)) + 1;
  acc_ = Summary{};
  acc_.scenario = c.name;
  acc_.station = c.target.kind == TargetSpec::Kind::kGroundStation;
  was_visible_ = false;
  psi0_set_ = false;
  last_above_s_ = -1.0;
  terminal_pending_ = false;
  return true;
}

TruthSnapshot Simulation::truth() const {
  TruthSnapshot t;
  const PlantState& s = plant_.state();
  t.t_s = s.t_s;
  t.lambda_IB = s.lambda_IB;
  t.omega_BI_B = s.omega_BI_B;
  t.r_G_m = plant_.r_G();
  t.v_G_m_s = plant_.v_G();
  if (config_.target.kind == TargetSpec::Kind::kGroundStation) {
    const Vec3 xi_G = station_G_m_ - t.r_G_m;
    t.q_B = plant_.lambda_GB().conjugate() * xi_G.normalized();
  } else {
    t.q_B = s.lambda_IB.conjugate() * config_.target.q_I;
  }
  return t;
}

const StepRecord& Simulation::step() {
  const double dt = config_.control_period_s;
  // Time on the control grid, from the step count (no accumulated rounding).
  const double t = config_.initial.t_s + static_cast<double>(step_) * dt;

  while (next_command_ < config_.commands.size() &&
         config_.commands[next_command_].t_s <= t + 1e-9) {
    const TimedCommand& cmd = config_.commands[next_command_++];
    if (port_->command(cmd)) {
      if (cmd.kind == TimedCommand::Kind::kReorient) {
        goal_B_ = cmd.q_B_t1.normalized();
        terminal_pending_ = true;
        terminal_t1_s_ = cmd.t1_s;
      } else if (cmd.kind == TimedCommand::Kind::kStabilize) {
        goal_B_ = config_.e_B;  // Ψ is measured from the pointed axis again
        terminal_pending_ = false;
      }
    } else {
      ++acc_.commands_refused;
    }
  }

  const TruthSnapshot tr = truth();
  rec_ = StepRecord{};
  rec_.step = step_;
  rec_.t_s = t;
  rec_.sample = sensors_.sample(tr);
  TorqueReply reply;
  port_->exchange(rec_.sample, reply);
  const Vec3 applied = actuator_.apply(t, dt, reply.received, reply.torque_B_Nm);

  rec_.psi_deg = angle_deg(tr.q_B, goal_B_);
  rec_.omega_BI_B = tr.omega_BI_B;
  rec_.q_B = tr.q_B;
  rec_.torque_command_B_Nm = reply.received ? reply.torque_B_Nm : Vec3::Zero();
  rec_.torque_applied_B_Nm = applied;
  rec_.reply_received = reply.received;
  rec_.qhat_valid = reply.received && reply.qhat_valid;
  rec_.qhat_B = reply.qhat_B;
  rec_.mode = reply.mode;
  rec_.status = reply.status;
  rec_.saturated = reply.saturated;
  rec_.time_to_go_s = reply.time_to_go_s;
  if (acc_.station) {
    const Vec3 d_G = tr.r_G_m - station_G_m_;  // station → spacecraft
    const Vec3 enu = enu_to_G_.transpose() * d_G;
    rec_.range_m = d_G.norm();
    rec_.elevation_deg = std::atan2(enu.z(), std::hypot(enu.x(), enu.y())) * kRadToDeg;
    rec_.range_rate_m_s = rec_.range_m > 0.0 ? d_G.dot(tr.v_G_m_s) / rec_.range_m : 0.0;
    rec_.visible = rec_.elevation_deg >= config_.target.elevation_mask_rad * kRadToDeg;
    note_visibility(t);
  }

  // Summary
  if (!psi0_set_) {
    acc_.psi0_deg = rec_.psi_deg;
    psi0_set_ = true;
  }
  acc_.psi_final_deg = rec_.psi_deg;
  if (rec_.psi_deg >= config_.psi_threshold_deg) {
    last_above_s_ = t;
  }
  if (terminal_pending_ && std::fabs(t - terminal_t1_s_) <= 0.5 * dt) {
    acc_.has_terminal = true;
    acc_.terminal_error_deg = rec_.psi_deg;
    terminal_pending_ = false;
  }
  acc_.max_torque_Nm = std::fmax(acc_.max_torque_Nm, applied.cwiseAbs().maxCoeff());
  if (acc_.station && rec_.visible && !acc_.passes.empty()) {
    Summary::Pass& p = acc_.passes.back();
    p.max_torque_Nm = std::fmax(p.max_torque_Nm, applied.cwiseAbs().maxCoeff());
    p.saturated_steps += rec_.saturated ? 1 : 0;
  }
  if (!done() && step_ + 1 < total_steps_) {
    acc_.torque_energy += applied.squaredNorm() * dt;
  }
  acc_.replies_missing += reply.received ? 0 : 1;
  acc_.saturated_steps += rec_.saturated ? 1 : 0;
  acc_.steps = step_ + 1;
  acc_.simulated_s = t - config_.initial.t_s;

  // The last step records the final state; nothing is propagated past the end.
  if (step_ + 1 < total_steps_) {
    plant_.propagate(dt, applied);
  }
  ++step_;
  return rec_;
}

void Simulation::note_visibility(double t) {
  if (rec_.elevation_deg > acc_.max_elevation_deg) {
    acc_.max_elevation_deg = rec_.elevation_deg;
    acc_.max_elevation_t_s = t;
  }
  if (!rec_.visible) {
    was_visible_ = false;
    return;
  }
  if (!was_visible_) {
    Summary::Pass p;
    p.aos_s = t;
    p.aos_in_run = step_ > 0;
    p.worst_psi_t_s = t;
    p.psi_aos_deg = rec_.psi_deg;
    acc_.passes.push_back(p);
  }
  was_visible_ = true;
  Summary::Pass& p = acc_.passes.back();
  p.los_s = t;
  p.los_in_run = step_ + 1 < total_steps_;
  p.max_elevation_deg = std::fmax(p.max_elevation_deg, rec_.elevation_deg);
  if (rec_.psi_deg > p.worst_psi_deg) {
    p.worst_psi_deg = rec_.psi_deg;
    p.worst_psi_t_s = t;
  }
  acc_.visible_s += config_.control_period_s;
}

Summary Simulation::summary() const {
  Summary s = acc_;
  s.actuator_timeouts = actuator_.timeouts();
  s.settled = s.steps > 0 && s.psi_final_deg < config_.psi_threshold_deg;
  if (s.settled) {
    s.settle_time_s = last_above_s_ < 0.0 ? 0.0
                                          : last_above_s_ + config_.control_period_s -
                                                config_.initial.t_s;
  }
  return s;
}

}  // namespace acs::sim
