// SPDX-License-Identifier: Apache-2.0
// The controller across DDS, from the simulator's side (the plant role of acs::task::DdsIo).
//   lockstep: each SensorSample is published and the TorqueCommand that answers its sequence
//             number is awaited (reply timeout → no reply, counted; the actuator timeout
//             then applies). The simulator owns time and runs as fast as the exchange.
//   realtime: steps are paced by the wall clock (time_scale × real time); the task runs on
//             its own fixed-rate clock and the newest torque at each step is applied.
// One controller only: torques are accepted from one TorqueCommand writer, the first one
// heard (on the secure profile only the pinned controller's writers get through at all). A
// torque from another writer while that one is alive (heard within controller_handover_s and
// still matched) is a second controller on the domain: the run stops with DdsRunError (the
// simulator reports it and exits 1). A new writer after the accepted one went silent for
// longer than that is a restarted task: it is accepted and counted (controller_switches).
// ControllerHealth is read from one health writer the same way (others are counted, ignored).
// No answer: once no torque has come for no_answer_timeout_s of wall time spent waiting for
// one (lockstep: reply timeouts in a row, command acknowledgements; realtime: since the last
// torque), the run stops with DdsRunError: the task has stopped or left the domain.
// Operator commands go out as ModeCommand with the simulator's own counter (1, 2, ... per
// run: the task keeps replay protection per writer). The simulator waits for the task's
// ControllerHealth that acknowledges that counter (last_command_counter, published after the
// command was written) and takes its last_command_status: 0 accepted, else refused (reported
// with the status). In lockstep this happens before the next sample, so a command is handled
// before the sample that follows it, as in-process.
// Secure profile (prepare_security): the plant participant has the actuator identity and
// accepts TorqueCommands only from the controller's participant (writer pin, see
// acs::task::DdsIo); ModeCommands go out from a participant with the operator identity, the
// only one the task accepts them from. That participant lives in a child process forked in
// open() before any DDS entity exists (Cyclone 0.10.2's access control holds the permissions
// of one local participant per domain: a second identity in the same process is refused its
// topics), fed the commands through a pipe. Refused torques are counted in stats.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "acs_sim/sample.hpp"
#include "acs/task/health.hpp"
#include "acs/task/dds_io.hpp"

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
  double no_answer_timeout_s = 30.0;  // wall time without any answer before the run stops
  // A torque writer other than the accepted one is a restarted controller (accepted) if the
  // accepted one has been silent this long, else a second controller (the run stops).
  double controller_handover_s = 1.0;
  // Fault injection (--fault-second-controller): a second controller's torques are refused
  // and counted (torques_other_writer) instead of stopping the run.
  bool tolerate_second_controller = false;
  // Fault injection: open the second sensor writer (--fault-second-writer) and the second
  // torque writer (--fault-second-controller) before the run, and start only once the task
  // has matched the second sensor writer too (its first sample would otherwise be lost).
  bool second_sample_writer = false;
  bool second_torque_writer = false;
  double time_scale = 1.0;          // realtime: simulated seconds per wall second
  double control_period_s = 0.1;    // realtime pacing
};

// What the task answered to one ModeCommand.
struct CommandRecord {
  std::uint64_t counter = 0;
  std::uint8_t kind = 0;               // acs_msg_MODE_* / TARGET_*
  bool acknowledged = false;           // a health sample acknowledged the counter
  std::uint8_t status = 0;             // last_command_status (acs::Status; 0 = accepted)
};

struct DdsPortStats {
  std::uint64_t samples_sent = 0;           // written (dds_write accepted them)
  std::uint64_t sample_write_failures = 0;  // refused by dds_write: not sent
  std::uint64_t replies = 0;
  std::uint64_t reply_timeouts = 0;
  std::uint64_t unmatched_replies = 0;  // answers to other samples, or SAFE zero torques
  std::uint64_t commands_sent = 0;
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_refused = 0;   // acknowledged with a status other than accepted
  std::uint64_t commands_unacknowledged = 0;
  std::vector<CommandRecord> commands;
  std::vector<double> round_trip_s;     // lockstep: sample written → its answer taken
  // Lockstep, where each round trip goes (wall clock, the clock of Cyclone's source
  // timestamps, so the spans cross the two processes on one host), s:
  std::vector<double> stage_sample_write_s;     // dds_write of the sample here
  std::vector<double> stage_controller_s;       // sample's write begun → the answer's write begun
  std::vector<double> stage_torque_delivery_s;  // answer's source timestamp → taken here
  std::vector<double> stage_plant_s;            // answer taken → the next sample's write begun
  acs_msg_ControllerHealth last_health{};
  bool have_health = false;
  // One controller: the accepted TorqueCommand writer and what came from others.
  std::uint64_t controller_writer = 0;      // publication handle (0: none heard yet)
  std::uint32_t torque_writers_seen = 0;
  std::uint32_t controller_switches = 0;    // a restarted controller taken over
  std::uint64_t torques_other_writer = 0;   // from a writer that is not the accepted one
  std::uint64_t torques_before_controller = 0;  // answering no sent sample, none accepted yet
  std::uint64_t health_other_writer = 0;
  bool second_controller = false;           // the run stopped for it
  bool no_answer = false;                   // the run stopped for no_answer_timeout_s
  // Secure profile: TorqueCommands refused because their writer is not the controller.
  std::uint64_t torques_refused = 0;
  std::uint32_t torque_writers_refused = 0;
};

// Why a DDS run cannot go on (second controller, no answer): exchange() and command() throw
// it; the simulator stops the run with this message and exits 1.
class DdsRunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DdsPort final : public ControllerPort {
 public:
  DdsPort() = default;
  DdsPort(const DdsPort&) = delete;
  DdsPort& operator=(const DdsPort&) = delete;
  ~DdsPort() override;
  // Leaves the bus (the operator participant too): the task sees the sample writer go, so
  // its sample timeout is the stream's end, not a link loss. stats() stay readable.
  void close();
  // The secure profile from a PKI folder (acs::task::SecurityProfile): checks the actuator
  // and operator identities and the controller's certificate, fills cfg. false + reason.
  static bool prepare_security(const std::string& dir, DdsPortConfig& cfg, std::string* error);
  // Opens the endpoints and waits for the task (both directions matched). false + reason.
  bool open(const DdsPortConfig& cfg, std::string* error);
  void exchange(const SensorSample& sample, TorqueReply& reply) override;
  bool command(const TimedCommand& cmd) override;
  // Publishes a sample and does not wait (its answer, if any, is counted unmatched later).
  bool send_unanswered(const SensorSample& sample) override;
  // The same from a second sensor writer of this participant (fault injection).
  bool send_from_second_writer(const SensorSample& sample) override;
  // A marker TorqueCommand for `sample` from a second torque writer of this participant.
  bool send_foreign_torque(const SensorSample& sample) override;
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
  // Takes torques into torques_ keeping only the accepted controller's (n of them); throws
  // DdsRunError for a second controller.
  void take_controller_torques(int& n);
  bool accept_torque_writer(std::uint64_t writer, std::uint64_t sample_sequence, std::int64_t now_ns);
  // A sample of this port's own writer: written (counted sent) or refused by the writer.
  void note_sent(std::uint64_t sequence, bool written);
  bool accept_health_writer(std::uint64_t writer, std::int64_t now_ns);
  // Adds wall time spent waiting without an answer; throws DdsRunError past the timeout.
  void no_answer_for(std::int64_t waited_ns, const char* what);
  void answered(std::int64_t now_ns);
  // Waits for the health that acknowledges `counter`; false if none came in time.
  bool wait_for_ack(std::uint64_t counter, std::int64_t written_wall_ns, double timeout_s,
                    std::uint8_t& status);

  DdsPortConfig cfg_{};
  std::uint64_t foreign_torque_sequence_ = 0;
  std::uint64_t highest_sent_sequence_ = 0;  // of the samples this port's writer sent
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
  // One controller.
  std::int64_t controller_heard_ns_ = 0;   // monotonic, last torque of the accepted writer
  std::uint64_t health_writer_ = 0;
  std::int64_t health_heard_ns_ = 0;
  std::vector<std::uint64_t> torque_writers_;  // distinct writers seen (for the count)
  // No answer.
  std::int64_t unanswered_ns_ = 0;          // lockstep: waited without an answer since the last
  std::int64_t last_answer_ns_ = 0;         // realtime: monotonic time of the last torque
  std::int64_t last_answer_wall_ns_ = 0;    // lockstep: wall clock at which the answer was taken
  acs_msg_TorqueCommand torques_[acs::task::DdsIo::kMaxTake] = {};
  acs::task::DdsIo::TakeInfo torque_info_[acs::task::DdsIo::kMaxTake] = {};
  acs_msg_ControllerHealth healths_[acs::task::DdsIo::kMaxTake] = {};
  acs::task::DdsIo::TakeInfo health_info_[acs::task::DdsIo::kMaxTake] = {};
  TorqueReply last_realtime_reply_{};
};

// The task's counters of a ControllerHealth, by the list in acs/task/health.hpp.
acs::task::TaskHealth task_health(const acs_msg_ControllerHealth& h);

// Conversions (pure).
acs_msg_SensorSample to_msg(const SensorSample& s);
void from_msg(const acs_msg_TorqueCommand& m, TorqueReply& r);

}  // namespace acs::sim
