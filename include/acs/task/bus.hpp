// SPDX-License-Identifier: Apache-2.0
// The bus seam of the ACS task (F´-style typed ports): everything the executive exchanges
// with the middleware, and nothing else. The executive is written against this interface
// only; acs::task::DdsBus implements it over Cyclone DDS (acs/task/dds_bus.hpp) and
// acs::task::InMemoryBus (acs/task/in_memory_bus.hpp) in fixed-size memory, for the
// simulator's in-process runs, the unit tests and the fuzzers. The messages mirror the IDL
// types (idl/acs.idl) with the core's vector types; acs/task/idl_convert.hpp is the one place
// that converts between the two.
//
// Every received message carries the identity of its writer (DDS: the publication handle of
// the writer, unique while it is matched) and two wall-clock times: the writer's source
// timestamp and the reader's reception time. The executive never reads a clock for these:
// the bus gives them, so a test can set them.
#pragma once

#include <cstdint>

#include "acs/task/events.hpp"
#include "acs/task/health.hpp"
#include "acs/types.hpp"

namespace acs::task {

// Identity of a writer on the bus; 0 is "no writer".
using WriterId = std::uint64_t;

// SensorSampleMsg::flags (the IDL's SENSOR_* bits).
inline constexpr std::uint32_t kSensorOmegaValid = 1;
inline constexpr std::uint32_t kSensorAttitudeValid = 2;
inline constexpr std::uint32_t kSensorQBValid = 4;
inline constexpr std::uint32_t kSensorNavValid = 8;
// The writer restarts its stream with this sample: its sequence and time start again. The
// executive honours it only on a sample whose data pass validation.
inline constexpr std::uint32_t kSensorStreamRestart = 16;
// The attitude / the navigation fix carries its measurement time (attitude_t_ns, nav_t_ns).
inline constexpr std::uint32_t kSensorAttitudeTime = 32;
inline constexpr std::uint32_t kSensorNavTime = 64;

struct SensorSampleMsg {
  std::uint64_t sequence = 0;        // strictly increasing per writer
  std::int64_t t_ns = 0;             // sample time, ns since the mission epoch
  Vec3 omega_BI_B = Vec3::Zero();    // gyro, rad/s
  Quat lambda_IB = Quat::Identity(); // star tracker, scalar first
  Vec3 q_B = Vec3::UnitX();          // target-direction sensor, unit
  Vec3 r_G_m = Vec3::Zero();         // navigation position, Greenwich frame
  Vec3 v_G_m_s = Vec3::Zero();       // navigation velocity relative to G
  std::uint32_t flags = 0;           // kSensor* bits
  std::int64_t attitude_t_ns = 0;    // kSensorAttitudeTime: when lambda_IB was measured
  std::int64_t nav_t_ns = 0;         // kSensorNavTime: the navigation fix's time
};

struct TorqueCommandMsg {
  std::uint64_t sequence = 0;        // strictly increasing per writer
  std::uint64_t sample_sequence = 0; // the sample it answers (0: none)
  std::int64_t t_ns = 0;             // the answered sample's time
  Vec3 torque_B_Nm = Vec3::Zero();   // M_u in body axes, within limits
  std::uint8_t mode = 0;             // acs::Mode
  std::uint8_t status = 0;           // acs::Status
  bool saturated = false;
  bool qhat_valid = false;
  Vec3 qhat_B = Vec3::Zero();        // planned direction (REORIENT)
  double time_to_go_s = 0.0;
};

// ModeCommandMsg::kind (the IDL's MODE_* and TARGET_* constants).
inline constexpr std::uint8_t kCommandStandby = 0;
inline constexpr std::uint8_t kCommandStabilize = 1;
inline constexpr std::uint8_t kCommandReorient = 2;
inline constexpr std::uint8_t kCommandSafe = 3;
inline constexpr std::uint8_t kCommandPointingAxis = 10;
inline constexpr std::uint8_t kCommandInertialTarget = 11;

struct ModeCommandMsg {
  std::uint64_t counter = 0;         // strictly increasing per writer; a repeat is refused
  std::uint8_t kind = kCommandStabilize;
  double t1_s = 0.0;                 // REORIENT: terminal time on the sample clock
  Vec3 q_B_t1 = Vec3::UnitX();
  Vec3 q_B_dot_t1 = Vec3::Zero();
  Vec3 vector = Vec3::UnitX();       // TARGET_*: the new unit vector
};

struct ControllerHealthMsg {
  std::int64_t t_ns = 0;             // time of the last processed sample
  std::uint8_t mode = 0;             // acs::Mode (SAFE while the link is lost)
  std::uint8_t last_status = 0;      // acs::Status of the last cycle
  TaskHealth task{};                 // the counters (acs/task/health.hpp)
  std::uint64_t saturation_count = 0;
  std::uint64_t safe_entries = 0;    // the controller's automatic SAFE entries
  std::uint64_t last_command_counter = 0;   // counter of the last ModeCommand handled
  WriterId last_command_writer = 0;         // its writer
  std::uint8_t last_command_status = 0;     // its result (acs::Status; kOk = accepted)
  std::uint32_t sample_writers_alive = 0;   // sensor writers matched and alive
  std::uint32_t torque_readers_matched = 0; // readers the torque writer has matched
  std::uint64_t refused_by_pin = 0;  // secure profile: refused because not the pinned writer
  double psi_rad = 0.0;
  double time_to_go_s = 0.0;
  // Ground station, from the last cycle with usable navigation (visibility_valid).
  bool visibility_valid = false;
  bool visible = false;
  double elevation_rad = 0.0;
  double range_m = 0.0;
  double range_rate_m_s = 0.0;
  // The pass policy (acs::PassPhase) and the next predicted pass (guidance.policy
  // "preposition"; next_aos_valid false without one).
  std::uint8_t pass_phase = 0;
  bool next_aos_valid = false;
  double next_aos_s = 0.0;
  double next_los_s = 0.0;
  double next_max_elevation_rad = 0.0;
};

template <typename T>
struct Received {
  T msg{};
  WriterId writer = 0;
  std::int64_t source_time_ns = 0;     // the writer's clock at write (wall, ns)
  std::int64_t reception_time_ns = 0;  // the reader's clock at take (wall, ns)
};
using ReceivedSample = Received<SensorSampleMsg>;
using ReceivedCommand = Received<ModeCommandMsg>;

// The controller's side of the bus. No call may allocate or block longer than stated.
class Bus {
 public:
  static constexpr std::uint32_t kMaxTake = 16;

  // The received samples / commands since the last take, oldest first; -1 on a bus error.
  virtual int take_samples(ReceivedSample* out, std::uint32_t max) noexcept = 0;
  virtual int take_commands(ReceivedCommand* out, std::uint32_t max) noexcept = 0;
  virtual bool write_torque(const TorqueCommandMsg& cmd) noexcept = 0;
  // Hands a health snapshot over; the implementation must not block the control thread.
  virtual bool write_health(const ControllerHealthMsg& h) noexcept = 0;
  // Hands an event over (numbered by the bus: e.sequence is ignored); false if it was lost
  // (a full queue). Must not block the control thread; may be called from another thread
  // (the service watchdog), so an implementation that queues is thread-safe.
  virtual bool write_event(const EventMsg& e) noexcept = 0;
  // Blocks until a sample or a command is there, or timeout_ns passes; true if data is there.
  virtual bool wait_for_data(std::int64_t timeout_ns) noexcept = 0;
  // Whether the writer is still matched and alive (the executive asks only when another
  // writer competes with it).
  virtual bool writer_alive(WriterId w) noexcept = 0;
  // The bus's wall clock (the one of source_time_ns and reception_time_ns).
  virtual std::int64_t wall_time_ns() noexcept = 0;
  // Sensor writers matched and alive; samples refused by a writer pin (secure profile).
  virtual std::uint32_t sample_writers_alive() noexcept = 0;
  virtual std::uint64_t refused_by_pin() noexcept { return 0; }
  // Readers the torque writer has matched (its own side of discovery, which the readers
  // cannot see): a simulator waits for a health that shows one before its first sample, or
  // the first answer could go to no reader and be lost. Asked every cycle: must be cheap.
  virtual std::uint32_t torque_readers_matched() noexcept = 0;

 protected:
  Bus() = default;
  ~Bus() = default;
  Bus(const Bus&) = default;
  Bus& operator=(const Bus&) = default;
};

// The executive's monotonic clock (timeouts, pacing, execution time). Tests use a fake one.
class Clock {
 public:
  virtual std::int64_t monotonic_ns() noexcept = 0;

 protected:
  Clock() = default;
  ~Clock() = default;
  Clock(const Clock&) = default;
  Clock& operator=(const Clock&) = default;
};

}  // namespace acs::task
