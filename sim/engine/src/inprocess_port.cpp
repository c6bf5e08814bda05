#include "acs_sim/inprocess_port.hpp"

namespace acs::sim {

ControllerInputs to_controller_inputs(const SensorSample& s) {
  ControllerInputs in;
  in.t_ns = s.t_ns;
  in.omega_BI_B = s.omega_BI_B;
  in.lambda_IB = s.lambda_IB;
  in.q_B_meas = s.q_B;
  in.r_G_m = s.r_G_m;
  in.v_G_m_s = s.v_G_m_s;
  in.omega_valid = s.omega_valid;
  in.attitude_valid = s.attitude_valid;
  in.q_B_valid = s.q_B_valid;
  in.nav_valid = s.nav_valid;
  return in;
}

bool InProcessPort::configure(const ControllerParams& params) {
  sequence_ = 0;
  return controller_.configure(params).status == Status::kOk;
}

void InProcessPort::exchange(const SensorSample& sample, TorqueReply& reply) {
  controller_.step(to_controller_inputs(sample), out_);
  reply = TorqueReply{};
  reply.received = true;
  reply.sequence = ++sequence_;
  reply.sample_sequence = sample.sequence;
  reply.torque_B_Nm = out_.torque_B_Nm;
  reply.mode = static_cast<std::uint8_t>(out_.mode);
  reply.status = static_cast<std::uint8_t>(out_.status);
  reply.saturated = out_.saturated;
  reply.qhat_valid = out_.plan_active;
  reply.qhat_B = out_.qhat_B;
  reply.time_to_go_s = out_.time_to_go_s;
}

bool InProcessPort::command(const TimedCommand& cmd) {
  switch (cmd.kind) {
    case TimedCommand::Kind::kStandby: return controller_.request_mode(Mode::kStandby) == Status::kOk;
    case TimedCommand::Kind::kStabilize:
      return controller_.request_mode(Mode::kStabilize) == Status::kOk;
    case TimedCommand::Kind::kSafe: return controller_.request_mode(Mode::kSafe) == Status::kOk;
    case TimedCommand::Kind::kReorient:
      return controller_.request_reorient(cmd.t1_s, cmd.q_B_t1, cmd.q_B_dot_t1) == Status::kOk;
  }
  return false;
}

}  // namespace acs::sim
