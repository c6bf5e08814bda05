// SPDX-License-Identifier: Apache-2.0
#include "acs_sim/inprocess_port.hpp"

namespace acs::sim {

acs::task::SensorSampleMsg to_bus(const SensorSample& s) {
  acs::task::SensorSampleMsg m;
  m.sequence = s.sequence;
  m.t_ns = s.t_ns;
  m.omega_BI_B = s.omega_BI_B;
  m.lambda_IB = s.lambda_IB;
  m.q_B = s.q_B;
  m.r_G_m = s.r_G_m;
  m.v_G_m_s = s.v_G_m_s;
  m.flags = (s.omega_valid ? acs::task::kSensorOmegaValid : 0U) |
            (s.attitude_valid ? acs::task::kSensorAttitudeValid : 0U) |
            (s.q_B_valid ? acs::task::kSensorQBValid : 0U) |
            (s.nav_valid ? acs::task::kSensorNavValid : 0U) |
            (s.attitude_time_valid ? acs::task::kSensorAttitudeTime : 0U) |
            (s.nav_time_valid ? acs::task::kSensorNavTime : 0U);
  m.attitude_t_ns = s.attitude_t_ns;
  m.nav_t_ns = s.nav_t_ns;
  return m;
}

void from_bus(const acs::task::TorqueCommandMsg& m, TorqueReply& r) {
  r = TorqueReply{};
  r.received = true;
  r.sequence = m.sequence;
  r.sample_sequence = m.sample_sequence;
  r.torque_B_Nm = m.torque_B_Nm;
  r.mode = m.mode;
  r.status = m.status;
  r.saturated = m.saturated;
  r.qhat_valid = m.qhat_valid;
  r.qhat_B = m.qhat_B;
  r.time_to_go_s = m.time_to_go_s;
}

acs::task::ModeCommandMsg to_bus(const TimedCommand& c) {
  acs::task::ModeCommandMsg m;
  switch (c.kind) {
    case TimedCommand::Kind::kStandby: m.kind = acs::task::kCommandStandby; break;
    case TimedCommand::Kind::kStabilize: m.kind = acs::task::kCommandStabilize; break;
    case TimedCommand::Kind::kSafe: m.kind = acs::task::kCommandSafe; break;
    case TimedCommand::Kind::kReorient: m.kind = acs::task::kCommandReorient; break;
  }
  m.t1_s = c.t1_s;
  m.q_B_t1 = c.q_B_t1;
  m.q_B_dot_t1 = c.q_B_dot_t1;
  return m;
}

bool InProcessPort::configure(const acs::task::TaskConfig& cfg) {
  bus_->reset();
  clock_.t_ns = 0;
  command_counter_ = 0;
  return exec_->init(cfg, *bus_, clock_);
}

bool InProcessPort::configure(const ControllerParams& params) {
  acs::task::TaskConfig cfg;
  cfg.controller = params;
  return configure(cfg);
}

void InProcessPort::advance_clock(std::int64_t t_ns) {
  // The simulator owns time: the executive's clock and the bus's wall clock are the sample
  // time (never backwards, so that the executive's timers stay monotonic).
  if (t_ns > clock_.t_ns) {
    clock_.t_ns = t_ns;
  }
  bus_->set_wall_time_ns(clock_.t_ns);
}

void InProcessPort::exchange(const SensorSample& sample, TorqueReply& reply) {
  advance_clock(sample.t_ns);
  reply = TorqueReply{};
  bus_->push_sample(to_bus(sample), kSensorWriter, clock_.t_ns);
  exec_->lockstep_cycle();
  const int n = bus_->take_torques(torques_, acs::task::InMemoryBus::kCapacity);
  for (int i = 0; i < n; ++i) {  // the answer to this sample (a SAFE zero torque is not)
    if (torques_[i].sample_sequence == sample.sequence) {
      from_bus(torques_[i], reply);
    }
  }
}

bool InProcessPort::command_raw(acs::task::ModeCommandMsg m) {
  m.counter = ++command_counter_;
  bus_->push_command(m, kOperatorWriter, clock_.t_ns);
  exec_->lockstep_cycle();
  const acs::task::ControllerHealthMsg& h = bus_->latest_health();
  return h.last_command_counter == m.counter && h.last_command_writer == kOperatorWriter &&
         h.last_command_status == static_cast<std::uint8_t>(Status::kOk);
}

bool InProcessPort::command(const TimedCommand& cmd) { return command_raw(to_bus(cmd)); }

}  // namespace acs::sim
