// SPDX-License-Identifier: Apache-2.0
// What crosses the controller boundary, on the simulator side. The fields mirror the DDS
// types (idl/acs.idl): a SensorSample per control step, a TorqueReply in answer.
#pragma once

#include <cstdint>

#include "acs_sim/plant.hpp"

namespace acs::sim {

struct SensorSample {
  std::uint64_t sequence = 0;
  std::int64_t t_ns = 0;             // sample time, ns since the scenario epoch
  Vec3 omega_BI_B = Vec3::Zero();    // gyro, rad/s
  Quat lambda_IB = Quat::Identity(); // star tracker
  Vec3 q_B = Vec3::UnitX();          // target-direction sensor (unit)
  Vec3 r_G_m = Vec3::Zero();         // navigation, Greenwich frame
  Vec3 v_G_m_s = Vec3::Zero();
  bool omega_valid = false;
  bool attitude_valid = false;
  bool q_B_valid = false;
  bool nav_valid = false;
  // The star tracker's / the navigation receiver's measurement time, when the sensor
  // time-tags its output ([sensors.*] time_tagged): IDL SENSOR_ATTITUDE_TIME / SENSOR_NAV_TIME.
  bool attitude_time_valid = false;
  std::int64_t attitude_t_ns = 0;
  bool nav_time_valid = false;
  std::int64_t nav_t_ns = 0;
};

struct TorqueReply {
  bool received = false;             // false: no answer (lost or timed out)
  std::uint64_t sequence = 0;
  std::uint64_t sample_sequence = 0; // the SensorSample this answers
  Vec3 torque_B_Nm = Vec3::Zero();
  std::uint8_t mode = 0;             // acs::Mode
  std::uint8_t status = 0;           // acs::Status
  bool saturated = false;
  bool qhat_valid = false;
  Vec3 qhat_B = Vec3::Zero();        // planned direction (REORIENT)
  double time_to_go_s = 0.0;
};

// A timed operator command, as a scenario schedules it.
struct TimedCommand {
  enum class Kind : std::uint8_t { kStandby, kStabilize, kSafe, kReorient };
  double t_s = 0.0;                  // sent just before the control step at or after t_s
  Kind kind = Kind::kStabilize;
  double t1_s = 0.0;                 // REORIENT: terminal time (absolute)
  Vec3 q_B_t1 = Vec3::UnitX();       // REORIENT: terminal direction
  Vec3 q_B_dot_t1 = Vec3::Zero();
};

// The controller as the simulator sees it: in-process, or a task across DDS.
class ControllerPort {
 public:
  virtual ~ControllerPort() = default;
  // Sends a sample and waits for its answer (or none: reply.received = false).
  virtual void exchange(const SensorSample& sample, TorqueReply& reply) = 0;
  // Sends an operator command; returns false if the controller refused it.
  virtual bool command(const TimedCommand& cmd) = 0;
  // Sends a sample without waiting for an answer (fault injection: duplicates and late
  // samples). A port without a bus cannot do this and returns false.
  virtual bool send_unanswered(const SensorSample& /*sample*/) { return false; }
  // The same from a second sensor writer of the simulator (fault injection: a competing
  // sensor). A port without one returns false.
  virtual bool send_from_second_writer(const SensorSample& /*sample*/) { return false; }
  // A TorqueCommand for this sample from a second controller (fault injection: the port must
  // refuse and count it, never apply it). A port without a bus returns false.
  virtual bool send_foreign_torque(const SensorSample& /*sample*/) { return false; }
};

}  // namespace acs::sim
