// SPDX-License-Identifier: Apache-2.0
#include "acs/task/idl_convert.hpp"

namespace acs::task {

namespace {

void put(const Vec3& v, double out[3]) noexcept {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}
Vec3 vec(const double v[3]) noexcept { return Vec3(v[0], v[1], v[2]); }

static_assert(acs_msg_SENSOR_OMEGA_VALID == kSensorOmegaValid &&
              acs_msg_SENSOR_ATTITUDE_VALID == kSensorAttitudeValid &&
              acs_msg_SENSOR_Q_B_VALID == kSensorQBValid &&
              acs_msg_SENSOR_NAV_VALID == kSensorNavValid &&
              acs_msg_SENSOR_STREAM_RESTART == kSensorStreamRestart &&
              acs_msg_SENSOR_ATTITUDE_TIME == kSensorAttitudeTime &&
              acs_msg_SENSOR_NAV_TIME == kSensorNavTime,
              "IDL sensor flags and acs/task/bus.hpp disagree");
static_assert(acs_msg_MODE_STANDBY == kCommandStandby && acs_msg_MODE_STABILIZE == kCommandStabilize &&
              acs_msg_MODE_REORIENT == kCommandReorient && acs_msg_MODE_SAFE == kCommandSafe &&
              acs_msg_TARGET_POINTING_AXIS == kCommandPointingAxis &&
              acs_msg_TARGET_INERTIAL == kCommandInertialTarget,
              "IDL command kinds and acs/task/bus.hpp disagree");

}  // namespace

acs_msg_SensorSample to_idl(const SensorSampleMsg& s) noexcept {
  acs_msg_SensorSample m{};
  m.sequence_number = s.sequence;
  m.t_ns = s.t_ns;
  put(s.omega_BI_B, m.omega_BI_B);
  m.lambda_IB[0] = s.lambda_IB.w();
  m.lambda_IB[1] = s.lambda_IB.x();
  m.lambda_IB[2] = s.lambda_IB.y();
  m.lambda_IB[3] = s.lambda_IB.z();
  put(s.q_B, m.q_B);
  put(s.r_G_m, m.r_G_m);
  put(s.v_G_m_s, m.v_G_m_s);
  m.flags = s.flags;
  m.attitude_t_ns = s.attitude_t_ns;
  m.nav_t_ns = s.nav_t_ns;
  return m;
}

SensorSampleMsg from_idl(const acs_msg_SensorSample& m) noexcept {
  SensorSampleMsg s;
  s.sequence = m.sequence_number;
  s.t_ns = m.t_ns;
  s.omega_BI_B = vec(m.omega_BI_B);
  s.lambda_IB = Quat(m.lambda_IB[0], m.lambda_IB[1], m.lambda_IB[2], m.lambda_IB[3]);
  s.q_B = vec(m.q_B);
  s.r_G_m = vec(m.r_G_m);
  s.v_G_m_s = vec(m.v_G_m_s);
  s.flags = m.flags;
  s.attitude_t_ns = m.attitude_t_ns;
  s.nav_t_ns = m.nav_t_ns;
  return s;
}

acs_msg_TorqueCommand to_idl(const TorqueCommandMsg& c) noexcept {
  acs_msg_TorqueCommand m{};
  m.sequence_number = c.sequence;
  m.sample_sequence = c.sample_sequence;
  m.t_ns = c.t_ns;
  put(c.torque_B_Nm, m.torque_B_Nm);
  m.mode = c.mode;
  m.status = c.status;
  m.saturated = c.saturated;
  m.qhat_valid = c.qhat_valid;
  put(c.qhat_B, m.qhat_B);
  m.time_to_go_s = c.time_to_go_s;
  return m;
}

TorqueCommandMsg from_idl(const acs_msg_TorqueCommand& m) noexcept {
  TorqueCommandMsg c;
  c.sequence = m.sequence_number;
  c.sample_sequence = m.sample_sequence;
  c.t_ns = m.t_ns;
  c.torque_B_Nm = vec(m.torque_B_Nm);
  c.mode = m.mode;
  c.status = m.status;
  c.saturated = m.saturated;
  c.qhat_valid = m.qhat_valid;
  c.qhat_B = vec(m.qhat_B);
  c.time_to_go_s = m.time_to_go_s;
  return c;
}

acs_msg_ModeCommand to_idl(const ModeCommandMsg& c) noexcept {
  acs_msg_ModeCommand m{};
  m.counter = c.counter;
  m.kind = c.kind;
  m.t1_s = c.t1_s;
  put(c.q_B_t1, m.q_B_t1);
  put(c.q_B_dot_t1, m.q_B_dot_t1);
  put(c.vector, m.vector);
  return m;
}

ModeCommandMsg from_idl(const acs_msg_ModeCommand& m) noexcept {
  ModeCommandMsg c;
  c.counter = m.counter;
  c.kind = m.kind;
  c.t1_s = m.t1_s;
  c.q_B_t1 = vec(m.q_B_t1);
  c.q_B_dot_t1 = vec(m.q_B_dot_t1);
  c.vector = vec(m.vector);
  return c;
}

acs_msg_ControllerHealth to_idl(const ControllerHealthMsg& h) noexcept {
  acs_msg_ControllerHealth m{};
  m.t_ns = h.t_ns;
  m.mode = h.mode;
  m.last_status = h.last_status;
#define ACS_HEALTH_TO_IDL(name, type, doc) m.name = h.task.name;
  ACS_TASK_HEALTH_COUNTERS(ACS_HEALTH_TO_IDL)
#undef ACS_HEALTH_TO_IDL
  m.saturation_count = h.saturation_count;
  m.safe_entries = h.safe_entries;
  m.last_command_counter = h.last_command_counter;
  m.last_command_writer = h.last_command_writer;
  m.last_command_status = h.last_command_status;
  m.sample_writers_alive = h.sample_writers_alive;
  m.torque_readers_matched = h.torque_readers_matched;
  m.link_ok = h.task.link_ok;
  m.psi_rad = h.psi_rad;
  m.time_to_go_s = h.time_to_go_s;
  m.visibility_valid = h.visibility_valid;
  m.visible = h.visible;
  m.elevation_rad = h.elevation_rad;
  m.range_m = h.range_m;
  m.range_rate_m_s = h.range_rate_m_s;
  m.commands_refused_sender = h.refused_by_pin;
  m.pass_phase = h.pass_phase;
  m.next_aos_valid = h.next_aos_valid;
  m.next_aos_s = h.next_aos_s;
  m.next_los_s = h.next_los_s;
  m.next_max_elevation_rad = h.next_max_elevation_rad;
  return m;
}

ControllerHealthMsg from_idl(const acs_msg_ControllerHealth& m) noexcept {
  ControllerHealthMsg h;
  h.t_ns = m.t_ns;
  h.mode = m.mode;
  h.last_status = m.last_status;
#define ACS_HEALTH_FROM_IDL(name, type, doc) h.task.name = m.name;
  ACS_TASK_HEALTH_COUNTERS(ACS_HEALTH_FROM_IDL)
#undef ACS_HEALTH_FROM_IDL
  h.saturation_count = m.saturation_count;
  h.safe_entries = m.safe_entries;
  h.last_command_counter = m.last_command_counter;
  h.last_command_writer = m.last_command_writer;
  h.last_command_status = m.last_command_status;
  h.sample_writers_alive = m.sample_writers_alive;
  h.torque_readers_matched = m.torque_readers_matched;
  h.task.link_ok = m.link_ok;
  h.psi_rad = m.psi_rad;
  h.time_to_go_s = m.time_to_go_s;
  h.visibility_valid = m.visibility_valid;
  h.visible = m.visible;
  h.elevation_rad = m.elevation_rad;
  h.range_m = m.range_m;
  h.range_rate_m_s = m.range_rate_m_s;
  h.refused_by_pin = m.commands_refused_sender;
  h.pass_phase = m.pass_phase;
  h.next_aos_valid = m.next_aos_valid;
  h.next_aos_s = m.next_aos_s;
  h.next_los_s = m.next_los_s;
  h.next_max_elevation_rad = m.next_max_elevation_rad;
  return h;
}

acs_msg_Event to_idl(const EventMsg& e) noexcept {
  acs_msg_Event m{};
  m.sequence_number = e.sequence;
  m.t_ns = e.t_ns;
  m.wall_ns = e.wall_ns;
  m.severity = static_cast<std::uint8_t>(e.severity);
  m.code = static_cast<std::uint16_t>(e.code);
  m.mode = e.mode;
  for (int i = 0; i < 4; ++i) {
    m.a[i] = e.a[i];
  }
  m.x[0] = e.x[0];
  m.x[1] = e.x[1];
  return m;
}

EventMsg from_idl(const acs_msg_Event& m) noexcept {
  EventMsg e;
  e.sequence = m.sequence_number;
  e.t_ns = m.t_ns;
  e.wall_ns = m.wall_ns;
  e.severity = static_cast<Severity>(m.severity);  // a reader checks the range (acs_ctl)
  e.code = static_cast<EventCode>(m.code);
  e.mode = m.mode;
  for (int i = 0; i < 4; ++i) {
    e.a[i] = m.a[i];
  }
  e.x[0] = m.x[0];
  e.x[1] = m.x[1];
  return e;
}

}  // namespace acs::task
