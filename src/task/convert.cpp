// SPDX-License-Identifier: Apache-2.0
#include "acs/task/convert.hpp"

namespace acs::task {

// Designated initializers build each member once (a default-constructed struct assigned
// member by member would write everything twice: this runs every cycle).
ControllerInputs to_inputs(const SensorSampleMsg& s) noexcept {
  return ControllerInputs{.t_ns = s.t_ns,
                          .omega_BI_B = s.omega_BI_B,
                          .lambda_IB = s.lambda_IB,
                          .q_B_meas = s.q_B,
                          .r_G_m = s.r_G_m,
                          .v_G_m_s = s.v_G_m_s,
                          .omega_valid = (s.flags & kSensorOmegaValid) != 0,
                          .attitude_valid = (s.flags & kSensorAttitudeValid) != 0,
                          .q_B_valid = (s.flags & kSensorQBValid) != 0,
                          .nav_valid = (s.flags & kSensorNavValid) != 0,
                          .attitude_time_valid = (s.flags & kSensorAttitudeTime) != 0,
                          .attitude_t_ns = s.attitude_t_ns,
                          .nav_time_valid = (s.flags & kSensorNavTime) != 0,
                          .nav_t_ns = s.nav_t_ns};
}

TorqueCommandMsg make_torque(const ControllerOutputs& out, std::uint64_t sequence,
                             const SensorSampleMsg& answered) noexcept {
  return TorqueCommandMsg{.sequence = sequence,
                          .sample_sequence = answered.sequence,
                          .t_ns = answered.t_ns,
                          .torque_B_Nm = out.torque_B_Nm,
                          .mode = static_cast<std::uint8_t>(out.mode),
                          .status = static_cast<std::uint8_t>(out.status),
                          .saturated = out.saturated,
                          .qhat_valid = out.plan_active,
                          .qhat_B = out.qhat_B,
                          .time_to_go_s = out.time_to_go_s};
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
