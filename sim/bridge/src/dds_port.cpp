// SPDX-License-Identifier: Apache-2.0
#include "acs_sim/dds_port.hpp"

#include "acs_sim/inprocess_port.hpp"
#include "acs/task/idl_convert.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "acs/status.hpp"

namespace acs::sim {

namespace {

std::string qos_policy_name(std::uint32_t id) {
  switch (id) {
    case DDS_DEADLINE_QOS_POLICY_ID: return "deadline";
    case DDS_RELIABILITY_QOS_POLICY_ID: return "reliability";
    case DDS_DURABILITY_QOS_POLICY_ID: return "durability";
    case DDS_LIVELINESS_QOS_POLICY_ID: return "liveliness";
    default: return "id " + std::to_string(id);
  }
}

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

void sleep_until(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000LL);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000LL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

std::int64_t wall_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

std::int64_t to_ns(double s) {
  return s >= 9.2e9 ? INT64_MAX : static_cast<std::int64_t>(s * 1e9);
}

std::string hex(std::uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "%016" PRIx64, v);
  return b;
}

const char* kind_name(std::uint8_t k) {
  switch (k) {
    case acs_msg_MODE_STANDBY: return "STANDBY";
    case acs_msg_MODE_STABILIZE: return "STABILIZE";
    case acs_msg_MODE_REORIENT: return "REORIENT";
    case acs_msg_MODE_SAFE: return "SAFE";
    default: return "kind";
  }
}


}  // namespace

// The bridge's conversions are the shared ones: the simulator's sample <-> the bus message
// (acs_sim/inprocess_port.hpp) and the bus message <-> the IDL type (task/idl_convert.hpp).
acs_msg_SensorSample to_msg(const SensorSample& s) { return acs::task::to_idl(to_bus(s)); }

acs::task::TaskHealth task_health(const acs_msg_ControllerHealth& h) {
  return acs::task::from_idl(h).task;
}

void from_msg(const acs_msg_TorqueCommand& m, TorqueReply& r) { from_bus(acs::task::from_idl(m), r); }

bool DdsPort::prepare_security(const std::string& dir, DdsPortConfig& cfg, std::string* error) {
  using acs::task::SecurityStatus;
  char err[1024];
  const std::string controller_cert = dir + "/controller/cert.pem";
  SecurityStatus st = acs::task::make_security_profile(dir.c_str(), "actuator", cfg.plant_security,
                                                        err, sizeof err);
  if (st == SecurityStatus::kOk) {
    st = acs::task::check_security_profile(cfg.plant_security, err, sizeof err);
  }
  if (st == SecurityStatus::kOk) {
    st = acs::task::pin_writer_certificate(cfg.plant_security, controller_cert.c_str(), "controller",
                                           err, sizeof err);
  }
  if (st == SecurityStatus::kOk) {
    st = acs::task::make_security_profile(dir.c_str(), "operator", cfg.operator_security, err,
                                          sizeof err);
  }
  if (st == SecurityStatus::kOk) {
    st = acs::task::check_security_profile(cfg.operator_security, err, sizeof err);
  }
  if (st != SecurityStatus::kOk) {
    if (error != nullptr) {
      *error = std::string("secure profile (--security ") + dir + "): " + err + " [" +
               acs::task::to_string(st) + "]";
    }
    return false;
  }
  cfg.secure = true;
  return true;
}

DdsPort::~DdsPort() { stop_operator(); }

void DdsPort::close() {
  stop_operator();
  io_.close();
}

// The child: one operator participant, ModeCommands from the pipe until it closes.
bool DdsPort::start_operator(std::string* error) {
  int cmd[2];
  int ready[2];
  if (pipe2(cmd, O_CLOEXEC) != 0 || pipe2(ready, O_CLOEXEC) != 0) {
    *error = std::string("operator participant: pipe: ") + std::strerror(errno);
    return false;
  }
  std::fflush(nullptr);
  signal(SIGPIPE, SIG_IGN);  // a dead operator process: write() fails, the command goes unacknowledged
  const pid_t pid = fork();
  if (pid < 0) {
    *error = std::string("operator participant: fork: ") + std::strerror(errno);
    return false;
  }
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    ::close(cmd[1]);
    ::close(ready[0]);
    acs::task::DdsIo op;
    char err[512];
    auto report = [&](const char* text) {
      const std::size_t len = std::strlen(text);
      (void)!::write(ready[1], text, len);
    };
    if (!op.open(acs::task::DdsIo::Role::kOperator, cfg_.domain_id, cfg_.qos, err, sizeof err,
                 &cfg_.operator_security)) {
      report(err);
      _exit(1);
    }
    const std::int64_t deadline = mono_ns() + static_cast<std::int64_t>(cfg_.connect_timeout_s * 1e9);
    while (op.output_matched() == 0 && mono_ns() < deadline) {
      const timespec pause{0, 10'000'000};
      nanosleep(&pause, nullptr);
    }
    report(op.output_matched() > 0 ? "ok" : "the task's ModeCommand reader did not match the operator");
    ::close(ready[1]);
    acs_msg_ModeCommand m{};
    while (true) {
      std::size_t got = 0;
      auto* bytes = reinterpret_cast<char*>(&m);
      while (got < sizeof m) {
        const ssize_t r = ::read(cmd[0], bytes + got, sizeof m - got);
        if (r <= 0) {
          if (r < 0 && errno == EINTR) {
            continue;
          }
          op.close();
          _exit(0);  // the simulator closed the pipe (or died)
        }
        got += static_cast<std::size_t>(r);
      }
      op.write_mode_command(m);
    }
  }
  ::close(cmd[0]);
  ::close(ready[1]);
  operator_pid_ = pid;
  operator_cmd_fd_ = cmd[1];
  operator_ready_fd_ = ready[0];
  fcntl(operator_ready_fd_, F_SETFL, O_NONBLOCK);
  return true;
}

// Polls the child's report: true once it is up; failed (with its reason) if it gave up.
bool DdsPort::operator_ready(std::string* error, bool& failed) {
  failed = false;
  if (operator_up_) {
    return true;
  }
  char buf[600];
  const ssize_t r = ::read(operator_ready_fd_, buf, sizeof buf - 1);
  if (r < 0 && errno == EAGAIN) {
    return false;
  }
  buf[r > 0 ? r : 0] = '\0';
  if (r > 0 && std::strcmp(buf, "ok") == 0) {
    operator_up_ = true;
    return true;
  }
  failed = true;
  if (error != nullptr) {
    *error = std::string("operator participant (identity ") + cfg_.operator_security.identity_cert +
             "): " + (r > 0 ? buf : "exited without a word");
  }
  return false;
}

void DdsPort::stop_operator() {
  if (operator_cmd_fd_ >= 0) {
    ::close(operator_cmd_fd_);
    operator_cmd_fd_ = -1;
  }
  if (operator_ready_fd_ >= 0) {
    ::close(operator_ready_fd_);
    operator_ready_fd_ = -1;
  }
  if (operator_pid_ > 0) {
    int status = 0;
    for (int i = 0; i < 200; ++i) {  // it exits on EOF; 2 s at most
      if (waitpid(operator_pid_, &status, WNOHANG) == operator_pid_) {
        operator_pid_ = -1;
        break;
      }
      const timespec pause{0, 10'000'000};
      nanosleep(&pause, nullptr);
    }
    if (operator_pid_ > 0) {
      kill(operator_pid_, SIGKILL);
      waitpid(operator_pid_, &status, 0);
      operator_pid_ = -1;
    }
  }
  operator_up_ = false;
}

bool DdsPort::open(const DdsPortConfig& cfg, std::string* error) {
  cfg_ = cfg;
  stats_ = DdsPortStats{};
  char err[512];
  std::string why;
  if (cfg.secure && !start_operator(&why)) {  // before any DDS entity of this process
    if (error != nullptr) {
      *error = why;
    }
    return false;
  }
  if (!io_.open(acs::task::DdsIo::Role::kPlant, cfg.domain_id, cfg.qos, err, sizeof err,
                cfg.secure ? &cfg.plant_security : nullptr)) {
    if (error != nullptr) {
      *error = err;
    }
    return false;
  }
  if ((cfg.second_sample_writer && !io_.open_second_sample_writer()) ||
      (cfg.second_torque_writer && !io_.open_second_torque_writer())) {
    if (error != nullptr) {
      *error = "cannot create the fault injector's second writer (a second TorqueCommand writer "
               "exists on the plain bus only)";
    }
    return false;
  }
  const std::int64_t deadline = mono_ns() + static_cast<std::int64_t>(cfg.connect_timeout_s * 1e9);
  bool op_failed = false;
  // Secure: also until the controller's torque writer has passed the pin (its first answer
  // would otherwise be refused while it is being classified).
  while (io_.output_matched() == 0 || io_.input_matched() == 0 ||
         (cfg.second_sample_writer && io_.second_sample_writer_matched() < io_.output_matched()) ||
         (cfg.secure && (io_.resolve_pins(), io_.allowed_writers() == 0)) ||
         (cfg.secure && !operator_ready(&why, op_failed))) {
    if (op_failed) {
      if (error != nullptr) {
        *error = why;
      }
      return false;
    }
    if (mono_ns() > deadline) {
      if (error != nullptr) {
        std::uint32_t policy = 0;
        if (io_.input_incompatible(policy) > 0) {
          *error = "acs_task on DDS domain " + std::to_string(cfg.domain_id) +
                   " offers TorqueCommands with a QoS incompatible with this reader's (policy " +
                   qos_policy_name(policy) + "): the two sides' [dds] settings differ "
                   "(deadline_s, reliability, shared_memory / --shared-memory)";
        } else {
          *error = "no acs_task answered on DDS domain " + std::to_string(cfg.domain_id) +
                   " within " + std::to_string(cfg.connect_timeout_s) +
                   " s (is it running with the same CYCLONEDDS_URI and --domain?)";
        }
      }
      return false;
    }
    const timespec pause{0, 10'000'000};
    nanosleep(&pause, nullptr);
  }
  realtime_start_ns_ = 0;
  realtime_step_ = 0;
  highest_sent_sequence_ = 0;
  command_counter_ = 0;  // the task keeps replay protection per writer: a new writer starts at 1
  controller_heard_ns_ = 0;
  health_writer_ = 0;
  health_heard_ns_ = 0;
  torque_writers_.clear();
  unanswered_ns_ = 0;
  last_answer_ns_ = 0;
  last_answer_wall_ns_ = 0;
  // This side's matches do not show the task's: its torque writer may not know this reader
  // yet, and the answer to the first sample would then go nowhere (a 2 s reply timeout and
  // a link loss at step 0, seen on a loaded machine). The task reports its writer's matches
  // in its health, at once when the first reader appears: wait for that (and, with a second
  // sensor writer, for the task's reader to have both).
  const std::uint32_t writers = cfg.second_sample_writer ? 2U : 1U;
  while (!(stats_.have_health && stats_.last_health.torque_readers_matched > 0 &&
           stats_.last_health.sample_writers_alive >= writers)) {
    take_health();
    if (mono_ns() > deadline) {
      if (error != nullptr) {
        *error = "acs_task on DDS domain " + std::to_string(cfg.domain_id) +
                 (!stats_.have_health ? " sends no ControllerHealth"
                  : stats_.last_health.torque_readers_matched == 0
                      ? " reports no TorqueCommand reader matched"
                      : " does not see both sensor writers of the fault injector") +
                 " within " + std::to_string(cfg.connect_timeout_s) +
                 " s (its torque answers would reach no reader)";
      }
      return false;
    }
    const timespec pause{0, 5'000'000};
    nanosleep(&pause, nullptr);
  }
  return true;  // (that health is also the baseline of the first command's acknowledgement)
}

// The accepted controller's writer: the first one whose torque answers a sample this port
// has sent (a writer spraying guessed sequence numbers before the first sample, or a task's
// start-up zero torques, choose no controller). Another writer is a restarted controller if
// the accepted one has been silent for controller_handover_s or is no longer matched;
// otherwise it is a second controller and the run cannot go on (its torques would be mixed
// with the real one's).
bool DdsPort::accept_torque_writer(std::uint64_t writer, std::uint64_t sample_sequence,
                                   std::int64_t now_ns) {
  if (std::find(torque_writers_.begin(), torque_writers_.end(), writer) == torque_writers_.end()) {
    torque_writers_.push_back(writer);
    stats_.torque_writers_seen = static_cast<std::uint32_t>(torque_writers_.size());
  }
  if (stats_.controller_writer == 0) {
    if (sample_sequence == 0 || sample_sequence > highest_sent_sequence_) {
      ++stats_.torques_before_controller;
      return false;
    }
    stats_.controller_writer = writer;
  }
  if (writer == stats_.controller_writer) {
    controller_heard_ns_ = now_ns;
    return true;
  }
  ++stats_.torques_other_writer;
  const bool silent = now_ns - controller_heard_ns_ > to_ns(cfg_.controller_handover_s);
  if (silent || !io_.writer_matched(acs::task::DdsIo::WriterKind::kTorque, stats_.controller_writer)) {
    std::fprintf(stderr, "acs_sim: the controller's TorqueCommand writer changed (%s -> %s, the old "
                         "one silent for %.2f s): a restarted acs_task, accepted\n",
                 hex(stats_.controller_writer).c_str(), hex(writer).c_str(),
                 static_cast<double>(now_ns - controller_heard_ns_) * 1e-9);
    ++stats_.controller_switches;
    stats_.controller_writer = writer;
    controller_heard_ns_ = now_ns;
    health_writer_ = 0;  // its health writer is new too
    return true;
  }
  if (cfg_.tolerate_second_controller) {
    return false;  // injected: refused and counted above, never applied
  }
  stats_.second_controller = true;
  throw DdsRunError(
      "a second controller answers on DDS domain " + std::to_string(cfg_.domain_id) +
      ": TorqueCommands from writer " + hex(writer) + " while the accepted controller (writer " +
      hex(stats_.controller_writer) + ") is answering too; " +
      std::to_string(stats_.torque_writers_seen) +
      " TorqueCommand writers seen. Another acs_task (or another TorqueCommand publisher) runs "
      "on this domain with the same discovery tag: stop it, or give each run its own domain or "
      "CYCLONEDDS_URI <Discovery><Tag> (sim/loopback.sh does)");
}

bool DdsPort::accept_health_writer(std::uint64_t writer, std::int64_t now_ns) {
  if (health_writer_ == 0 || writer == health_writer_) {
    health_writer_ = writer;
    health_heard_ns_ = now_ns;
    return true;
  }
  const bool silent = now_ns - health_heard_ns_ > to_ns(cfg_.controller_handover_s);
  if (silent && !io_.writer_matched(acs::task::DdsIo::WriterKind::kHealth, health_writer_)) {
    health_writer_ = writer;
    health_heard_ns_ = now_ns;
    return true;
  }
  ++stats_.health_other_writer;
  return false;
}

void DdsPort::take_controller_torques(int& n) {
  const int got = io_.take_torques(torques_, acs::task::DdsIo::kMaxTake, torque_info_);
  stats_.torques_refused = io_.refused_samples();
  stats_.torque_writers_refused = io_.refused_writers();
  n = 0;
  const std::int64_t now = mono_ns();
  for (int i = 0; i < got; ++i) {
    if (accept_torque_writer(torque_info_[i].writer, torques_[i].sample_sequence, now)) {
      torque_info_[n] = torque_info_[i];
      torques_[n++] = torques_[i];
    }
  }
}

void DdsPort::take_health() {
  const int n = io_.take_health(healths_, acs::task::DdsIo::kMaxTake, health_info_);
  const std::int64_t now = mono_ns();
  for (int i = 0; i < n; ++i) {
    if (accept_health_writer(health_info_[i].writer, now)) {
      stats_.last_health = healths_[i];
      stats_.have_health = true;
    }
  }
}

void DdsPort::answered(std::int64_t now_ns) {
  unanswered_ns_ = 0;
  last_answer_ns_ = now_ns;
}

void DdsPort::no_answer_for(std::int64_t waited_ns, const char* what) {
  unanswered_ns_ += waited_ns;
  if (unanswered_ns_ <= to_ns(cfg_.no_answer_timeout_s)) {
    return;
  }
  stats_.no_answer = true;
  char msg[512];
  std::snprintf(msg, sizeof msg,
                "no answer from acs_task on DDS domain %u for %.1f s of waiting (%s; %llu reply "
                "timeouts, %llu answers so far; --no-answer-timeout-s %.6g): the task has "
                "stopped, hangs or left the domain",
                cfg_.domain_id, static_cast<double>(unanswered_ns_) * 1e-9, what,
                static_cast<unsigned long long>(stats_.reply_timeouts),
                static_cast<unsigned long long>(stats_.replies), cfg_.no_answer_timeout_s);
  throw DdsRunError(msg);
}

void DdsPort::exchange(const SensorSample& sample, TorqueReply& reply) {
  reply = TorqueReply{};
  const acs_msg_SensorSample msg = to_msg(sample);
  if (!cfg_.lockstep) {
    // Realtime: pace this step on the wall clock, publish, apply the newest torque.
    if (realtime_start_ns_ == 0) {
      realtime_start_ns_ = mono_ns();
      last_answer_ns_ = realtime_start_ns_;
    }
    const double wall_step_s = cfg_.control_period_s / cfg_.time_scale;
    sleep_until(realtime_start_ns_ +
                static_cast<std::int64_t>(static_cast<double>(realtime_step_) * wall_step_s * 1e9));
    ++realtime_step_;
    note_sent(sample.sequence, io_.write_sample(msg));
    take_health();
    int n = 0;
    take_controller_torques(n);
    const std::int64_t now = mono_ns();
    if (n > 0) {
      from_msg(torques_[n - 1], reply);
      stats_.replies += static_cast<std::uint64_t>(n);
      answered(now);
    } else if (now - last_answer_ns_ > to_ns(cfg_.no_answer_timeout_s)) {
      unanswered_ns_ = 0;
      no_answer_for(now - last_answer_ns_, "no TorqueCommand in real time");
    }
    return;
  }
  const std::int64_t w0 = dds_time();
  if (last_answer_wall_ns_ != 0) {
    stats_.stage_plant_s.push_back(static_cast<double>(w0 - last_answer_wall_ns_) * 1e-9);
  }
  const std::int64_t t_sent = mono_ns();
  note_sent(sample.sequence, io_.write_sample(msg));
  stats_.stage_sample_write_s.push_back(static_cast<double>(dds_time() - w0) * 1e-9);
  last_answer_wall_ns_ = 0;
  const std::int64_t deadline = t_sent + static_cast<std::int64_t>(cfg_.reply_timeout_s * 1e9);
  while (true) {
    int n = 0;
    take_controller_torques(n);
    for (int i = 0; i < n; ++i) {
      if (torques_[i].sample_sequence == sample.sequence) {
        from_msg(torques_[i], reply);
        const acs::task::DdsIo::TakeInfo& ti = torque_info_[i];
        stats_.stage_controller_s.push_back(static_cast<double>(ti.source_time_ns - w0) * 1e-9);
        stats_.stage_torque_delivery_s.push_back(
            static_cast<double>(ti.reception_time_ns - ti.source_time_ns) * 1e-9);
        last_answer_wall_ns_ = ti.reception_time_ns;
      } else {
        ++stats_.unmatched_replies;
      }
    }
    if (reply.received) {
      const std::int64_t now = mono_ns();
      ++stats_.replies;
      stats_.round_trip_s.push_back(static_cast<double>(now - t_sent) * 1e-9);
      answered(now);
      break;
    }
    const std::int64_t left = deadline - mono_ns();
    if (left <= 0) {
      ++stats_.reply_timeouts;
      take_health();
      no_answer_for(mono_ns() - t_sent, "lockstep reply timeouts in a row");
      return;
    }
    io_.wait_for_data(left);
  }
  take_health();
}

bool DdsPort::send_unanswered(const SensorSample& sample) {
  const bool ok = io_.write_sample(to_msg(sample));
  note_sent(sample.sequence, ok);
  return ok;
}

// A sample whose write failed (dds_write refused it: a full history under a rate limit, a
// deleted writer) was not sent; its sequence number is used up all the same, so the task
// counts it missing, and the two counts agree.
void DdsPort::note_sent(std::uint64_t sequence, bool written) {
  if (written) {
    ++stats_.samples_sent;
  } else {
    ++stats_.sample_write_failures;
  }
  highest_sent_sequence_ = std::max(highest_sent_sequence_, sequence);
}

bool DdsPort::send_foreign_torque(const SensorSample& sample) {
  acs_msg_TorqueCommand c{};
  c.sequence_number = ++foreign_torque_sequence_;
  c.sample_sequence = sample.sequence;
  c.t_ns = sample.t_ns;
  c.torque_B_Nm[0] = c.torque_B_Nm[1] = c.torque_B_Nm[2] = 0.012345678901;  // a marker
  c.mode = 1;
  return io_.write_torque_second_writer(c);
}

bool DdsPort::send_from_second_writer(const SensorSample& sample) {
  const bool ok = io_.write_sample_second_writer(to_msg(sample));
  if (ok) {
    ++stats_.samples_sent;
  } else {
    ++stats_.sample_write_failures;
  }
  return ok;
}

// The acknowledgement of `counter`: a health sample of the accepted controller that reports
// it as the last command handled and was published after the command was written (its source
// timestamp, same wall clock), or that counts more handled commands than the last health seen
// before the command (a remote task's clock may differ). An older health sample (the previous
// run's last command had counter 1 too) is not an acknowledgement.
bool DdsPort::wait_for_ack(std::uint64_t counter, std::int64_t written_wall_ns, double timeout_s,
                           std::uint8_t& status) {
  auto handled = [](const acs_msg_ControllerHealth& h) {
    return h.commands_accepted + h.commands_rejected + h.commands_replayed;
  };
  const bool have_baseline = stats_.have_health;
  const std::uint64_t baseline = have_baseline ? handled(stats_.last_health) : 0;
  const std::int64_t t0 = mono_ns();
  const std::int64_t deadline = t0 + to_ns(timeout_s);
  while (mono_ns() < deadline) {
    const int n = io_.take_health(healths_, acs::task::DdsIo::kMaxTake, health_info_);
    const std::int64_t now = mono_ns();
    for (int i = 0; i < n; ++i) {
      if (!accept_health_writer(health_info_[i].writer, now)) {
        continue;
      }
      const acs_msg_ControllerHealth& h = healths_[i];
      stats_.last_health = h;
      stats_.have_health = true;
      const bool fresh = health_info_[i].source_time_ns >= written_wall_ns ||
                         (have_baseline && handled(h) > baseline);
      if (h.last_command_counter == counter && fresh) {
        status = h.last_command_status;
        return true;
      }
    }
    const timespec pause{0, 200'000};
    nanosleep(&pause, nullptr);
  }
  return false;
}

bool DdsPort::command(const TimedCommand& cmd) { return command_raw(acs::task::to_idl(to_bus(cmd))); }

bool DdsPort::command_raw(acs_msg_ModeCommand m) {
  m.counter = ++command_counter_;
  take_health();  // the baseline for the acknowledgement
  const std::int64_t t_written = wall_ns();
  const std::int64_t t0 = mono_ns();
  if (cfg_.secure) {
    // To the operator participant's process; the task's health acknowledges it as before.
    (void)!::write(operator_cmd_fd_, &m, sizeof m);
  } else {
    io_.write_mode_command(m);
  }
  ++stats_.commands_sent;
  CommandRecord rec;
  rec.counter = m.counter;
  rec.kind = m.kind;
  std::uint8_t status = 0;
  rec.acknowledged = wait_for_ack(m.counter, t_written, cfg_.reply_timeout_s, status);
  rec.status = status;
  stats_.commands.push_back(rec);
  if (!rec.acknowledged) {
    ++stats_.commands_unacknowledged;
    std::fprintf(stderr, "acs_sim: ModeCommand %llu (%s) not acknowledged by acs_task within %.3g s "
                         "(counted as refused)\n",
                 static_cast<unsigned long long>(m.counter), kind_name(m.kind), cfg_.reply_timeout_s);
    no_answer_for(mono_ns() - t0, "ModeCommand not acknowledged");
    return false;
  }
  answered(mono_ns());
  if (status != 0) {
    ++stats_.commands_refused;
    std::fprintf(stderr, "acs_sim: acs_task refused ModeCommand %llu (%s): %s\n",
                 static_cast<unsigned long long>(m.counter), kind_name(m.kind),
                 acs::to_string(static_cast<acs::Status>(status)));
    return false;
  }
  ++stats_.commands_accepted;
  return true;
}

void DdsPort::drain_health(double wait_s) {
  const std::int64_t deadline = mono_ns() + static_cast<std::int64_t>(wait_s * 1e9);
  while (mono_ns() < deadline) {
    take_health();
    if (cfg_.tolerate_second_controller) {
      // Injected second-controller torques still in flight are counted too (never applied;
      // outside fault injection a torque now answers no step and is left alone).
      int n = 0;
      take_controller_torques(n);
    }
    const timespec pause{0, 20'000'000};
    nanosleep(&pause, nullptr);
  }
}

}  // namespace acs::sim
