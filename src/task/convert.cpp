#include "acs/task/convert.hpp"

namespace acs::task {

ControllerInputs to_inputs(const SensorSampleMsg& s) noexcept {
  ControllerInputs in;
  in.t_ns = s.t_ns;
  in.omega_BI_B = s.omega_BI_B;
  in.lambda_IB = s.lambda_IB;
  in.q_B_meas = s.q_B;
  in.r_G_m = s.r_G_m;
  in.v_G_m_s = s.v_G_m_s;
  in.omega_valid = (s.flags & kSensorOmegaValid) != 0;
  in.attitude_valid = (s.flags & kSensorAttitudeValid) != 0;
  in.q_B_valid = (s.flags & kSensorQBValid) != 0;
  in.nav_valid = (s.flags & kSensorNavValid) != 0;
  return in;
}

TorqueCommandMsg make_torque(const ControllerOutputs& out, std::uint64_t sequence,
                             const SensorSampleMsg& answered) noexcept {
  TorqueCommandMsg cmd;
  cmd.sequence = sequence;
  cmd.sample_sequence = answered.sequence;
  cmd.t_ns = answered.t_ns;
  cmd.torque_B_Nm = out.torque_B_Nm;
  cmd.mode = static_cast<std::uint8_t>(out.mode);
  cmd.status = static_cast<std::uint8_t>(out.status);
  cmd.saturated = out.saturated;
  cmd.qhat_valid = out.plan_active;
  cmd.qhat_B = out.qhat_B;
  cmd.time_to_go_s = out.time_to_go_s;
  return cmd;
}

Status apply_mode_command(Controller& c, const ModeCommandMsg& m) noexcept {
  switch (m.kind) {
    case kCommandStandby: return c.request_mode(Mode::kStandby);
    case kCommandStabilize: return c.request_mode(Mode::kStabilize);
    case kCommandSafe: return c.request_mode(Mode::kSafe);
    case kCommandReorient: return c.request_reorient(m.t1_s, m.q_B_t1, m.q_B_dot_t1);
    case kCommandPointingAxis: return c.set_pointing_axis(m.vector);
    case kCommandInertialTarget: return c.set_inertial_target(m.vector);
    default: return Status::kBadMode;
  }
}

}  // namespace acs::task
