// The controller across DDS, from the simulator's side (the plant role of acs::task::DdsIo).
//   lockstep: each SensorSample is published and the TorqueCommand that answers its sequence
//             number is awaited (reply timeout → no reply, counted; the actuator timeout
//             then applies). The simulator owns time and runs as fast as the exchange.
//   realtime: steps are paced by the wall clock (time_scale × real time); the task runs on
//             its own fixed-rate clock and the newest torque at each step is applied.
// Operator commands go out as ModeCommand; in lockstep the simulator waits for the task's
// ControllerHealth to acknowledge the command counter before the next sample, so a command
// is handled before the sample that follows it, as in-process.
// Secure profile (prepare_security): the plant participant has the actuator identity and
// accepts TorqueCommands only from the controller's participant (writer pin, see
// acs::task::DdsIo); ModeCommands go out from a participant with the operator identity, the
// only one the task accepts them from. That participant lives in a child process forked in
// open() before any DDS entity exists (Cyclone 0.10.2's access control holds the permissions
// of one local participant per domain: a second identity in the same process is refused its
// topics), fed the commands through a pipe. Refused torques are counted in stats.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "acs_sim/sample.hpp"
#include "task/dds_io.hpp"

namespace acs::sim {

struct DdsPortConfig {
  bool lockstep = true;
  bool secure = false;                    // set by DdsPort::prepare_security
  acs::task::SecurityProfile plant_security{};     // actuator identity, pinned to the controller
  acs::task::SecurityProfile operator_security{};  // operator identity (ModeCommand)
  std::uint32_t domain_id = 0;
  acs::task::DdsConfig qos{};
  double reply_timeout_s = 2.0;     // lockstep: wall time to wait for each answer
  double connect_timeout_s = 20.0;  // wall time to wait for the task to appear
  double time_scale = 1.0;          // realtime: simulated seconds per wall second
  double control_period_s = 0.1;    // realtime pacing
};

struct DdsPortStats {
  std::uint64_t samples_sent = 0;
  std::uint64_t replies = 0;
  std::uint64_t reply_timeouts = 0;
  std::uint64_t unmatched_replies = 0;  // answers to other samples, or SAFE zero torques
  std::uint64_t commands_sent = 0;
  std::uint64_t commands_unacknowledged = 0;
  std::vector<double> round_trip_s;     // lockstep: sample written → its answer taken
  acs_msg_ControllerHealth last_health{};
  bool have_health = false;
  // Secure profile: TorqueCommands refused because their writer is not the controller.
  std::uint64_t torques_refused = 0;
  std::uint32_t torque_writers_refused = 0;
};

class DdsPort final : public ControllerPort {
 public:
  DdsPort() = default;
  DdsPort(const DdsPort&) = delete;
  DdsPort& operator=(const DdsPort&) = delete;
  ~DdsPort() override;
  // The secure profile from a PKI folder (acs::task::SecurityProfile): checks the actuator
  // and operator identities and the controller's certificate, fills cfg. false + reason.
  static bool prepare_security(const std::string& dir, DdsPortConfig& cfg, std::string* error);
  // Opens the endpoints and waits for the task (both directions matched). false + reason.
  bool open(const DdsPortConfig& cfg, std::string* error);
  void exchange(const SensorSample& sample, TorqueReply& reply) override;
  bool command(const TimedCommand& cmd) override;
  // Publishes a sample and does not wait (its answer, if any, is counted unmatched later).
  bool send_unanswered(const SensorSample& sample) override;
  // Sends a ModeCommand as given (its counter is set here) and waits for the task's answer:
  // true if accepted. For tests and operator tools that send kinds TimedCommand lacks.
  bool command_raw(acs_msg_ModeCommand m);
  // Changes the lockstep reply timeout for the exchanges that follow.
  void set_reply_timeout(double s) { cfg_.reply_timeout_s = s; }
  // Waits briefly for a final ControllerHealth (for the summary).
  void drain_health(double wait_s);
  const DdsPortStats& stats() const { return stats_; }

 private:
  void take_health();
  bool wait_for_ack(std::uint64_t counter, double timeout_s, bool& accepted);

  DdsPortConfig cfg_{};
  void take_torques_counted(int& n);
  acs::task::DdsIo io_{};
  // Secure profile: the operator participant's process (fork before any DDS entity).
  bool start_operator(std::string* error);
  bool operator_ready(std::string* error, bool& failed);
  void stop_operator();
  int operator_pid_ = -1;
  int operator_cmd_fd_ = -1;    // ModeCommands to the operator process
  int operator_ready_fd_ = -1;  // "ok" or its error, once
  bool operator_up_ = false;
  DdsPortStats stats_{};
  std::uint64_t command_counter_ = 0;
  std::int64_t realtime_start_ns_ = 0;
  std::uint64_t realtime_step_ = 0;
  acs_msg_TorqueCommand torques_[acs::task::DdsIo::kMaxTake] = {};
  acs_msg_ControllerHealth healths_[acs::task::DdsIo::kMaxTake] = {};
  TorqueReply last_realtime_reply_{};
};

// Conversions (pure).
acs_msg_SensorSample to_msg(const SensorSample& s);
void from_msg(const acs_msg_TorqueCommand& m, TorqueReply& r);

}  // namespace acs::sim
