#include "acs_sim/dds_port.hpp"

#include <time.h>

#include <cmath>

namespace acs::sim {

namespace {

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

void put(const Vec3& v, double out[3]) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}

}  // namespace

acs_msg_SensorSample to_msg(const SensorSample& s) {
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
  m.flags = (s.omega_valid ? acs_msg_SENSOR_OMEGA_VALID : 0u) |
            (s.attitude_valid ? acs_msg_SENSOR_ATTITUDE_VALID : 0u) |
            (s.q_B_valid ? acs_msg_SENSOR_Q_B_VALID : 0u) |
            (s.nav_valid ? acs_msg_SENSOR_NAV_VALID : 0u);
  return m;
}

void from_msg(const acs_msg_TorqueCommand& m, TorqueReply& r) {
  r = TorqueReply{};
  r.received = true;
  r.sequence = m.sequence_number;
  r.sample_sequence = m.sample_sequence;
  r.torque_B_Nm = Vec3(m.torque_B_Nm[0], m.torque_B_Nm[1], m.torque_B_Nm[2]);
  r.mode = m.mode;
  r.status = m.status;
  r.saturated = m.saturated;
  r.qhat_valid = m.qhat_valid;
  r.qhat_B = Vec3(m.qhat_B[0], m.qhat_B[1], m.qhat_B[2]);
  r.time_to_go_s = m.time_to_go_s;
}

bool DdsPort::open(const DdsPortConfig& cfg, std::string* error) {
  cfg_ = cfg;
  stats_ = DdsPortStats{};
  char err[256];
  if (!io_.open(acs::task::DdsIo::Role::kPlant, cfg.domain_id, cfg.qos, err, sizeof err)) {
    if (error != nullptr) {
      *error = err;
    }
    return false;
  }
  const std::int64_t deadline = mono_ns() + static_cast<std::int64_t>(cfg.connect_timeout_s * 1e9);
  while (io_.output_matched() == 0 || io_.input_matched() == 0) {
    if (mono_ns() > deadline) {
      if (error != nullptr) {
        *error = "no acs_task answered on DDS domain " + std::to_string(cfg.domain_id) + " within " +
                 std::to_string(cfg.connect_timeout_s) + " s (is it running with the same "
                 "CYCLONEDDS_URI and --domain?)";
      }
      return false;
    }
    const timespec pause{0, 10'000'000};
    nanosleep(&pause, nullptr);
  }
  realtime_start_ns_ = 0;
  realtime_step_ = 0;
  return true;
}

void DdsPort::take_health() {
  const int n = io_.take_health(healths_, acs::task::DdsIo::kMaxTake);
  if (n > 0) {
    stats_.last_health = healths_[n - 1];
    stats_.have_health = true;
  }
}

void DdsPort::exchange(const SensorSample& sample, TorqueReply& reply) {
  reply = TorqueReply{};
  const acs_msg_SensorSample msg = to_msg(sample);
  if (!cfg_.lockstep) {
    // Realtime: pace this step on the wall clock, publish, apply the newest torque.
    if (realtime_start_ns_ == 0) {
      realtime_start_ns_ = mono_ns();
    }
    const double wall_step_s = cfg_.control_period_s / cfg_.time_scale;
    sleep_until(realtime_start_ns_ +
                static_cast<std::int64_t>(static_cast<double>(realtime_step_) * wall_step_s * 1e9));
    ++realtime_step_;
    io_.write_sample(msg);
    ++stats_.samples_sent;
    take_health();
    const int n = io_.take_torques(torques_, acs::task::DdsIo::kMaxTake);
    if (n > 0) {
      from_msg(torques_[n - 1], reply);
      stats_.replies += static_cast<std::uint64_t>(n);
    }
    return;
  }
  const std::int64_t t_sent = mono_ns();
  io_.write_sample(msg);
  ++stats_.samples_sent;
  const std::int64_t deadline = t_sent + static_cast<std::int64_t>(cfg_.reply_timeout_s * 1e9);
  while (true) {
    const int n = io_.take_torques(torques_, acs::task::DdsIo::kMaxTake);
    for (int i = 0; i < n; ++i) {
      if (torques_[i].sample_sequence == sample.sequence) {
        from_msg(torques_[i], reply);
      } else {
        ++stats_.unmatched_replies;
      }
    }
    if (reply.received) {
      ++stats_.replies;
      stats_.round_trip_s.push_back(static_cast<double>(mono_ns() - t_sent) * 1e-9);
      break;
    }
    const std::int64_t left = deadline - mono_ns();
    if (left <= 0) {
      ++stats_.reply_timeouts;
      break;
    }
    io_.wait_for_data(left);
  }
  take_health();
}

bool DdsPort::wait_for_ack(std::uint64_t counter, double timeout_s, bool& accepted) {
  const std::uint64_t accepted_before = stats_.have_health ? stats_.last_health.commands_accepted : 0;
  const std::int64_t deadline = mono_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
  while (mono_ns() < deadline) {
    const int n = io_.take_health(healths_, acs::task::DdsIo::kMaxTake);
    for (int i = 0; i < n; ++i) {
      stats_.last_health = healths_[i];
      stats_.have_health = true;
      if (healths_[i].last_command_counter >= counter) {
        accepted = healths_[i].commands_accepted > accepted_before;
        return true;
      }
    }
    const timespec pause{0, 200'000};
    nanosleep(&pause, nullptr);
  }
  return false;
}

bool DdsPort::command(const TimedCommand& cmd) {
  acs_msg_ModeCommand m{};
  switch (cmd.kind) {
    case TimedCommand::Kind::kStandby: m.kind = acs_msg_MODE_STANDBY; break;
    case TimedCommand::Kind::kStabilize: m.kind = acs_msg_MODE_STABILIZE; break;
    case TimedCommand::Kind::kSafe: m.kind = acs_msg_MODE_SAFE; break;
    case TimedCommand::Kind::kReorient: m.kind = acs_msg_MODE_REORIENT; break;
  }
  m.t1_s = cmd.t1_s;
  put(cmd.q_B_t1, m.q_B_t1);
  put(cmd.q_B_dot_t1, m.q_B_dot_t1);
  return command_raw(m);
}

bool DdsPort::command_raw(acs_msg_ModeCommand m) {
  m.counter = ++command_counter_;
  take_health();  // the baseline for "accepted"
  io_.write_mode_command(m);
  ++stats_.commands_sent;
  bool accepted = false;
  if (!wait_for_ack(m.counter, cfg_.reply_timeout_s, accepted)) {
    ++stats_.commands_unacknowledged;
    return false;
  }
  return accepted;
}

void DdsPort::drain_health(double wait_s) {
  const std::int64_t deadline = mono_ns() + static_cast<std::int64_t>(wait_s * 1e9);
  while (mono_ns() < deadline) {
    take_health();
    const timespec pause{0, 20'000'000};
    nanosleep(&pause, nullptr);
  }
}

}  // namespace acs::sim
