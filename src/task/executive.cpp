#include "task/executive.hpp"

#include <cerrno>
#include <cmath>
#include <malloc.h>

#include <cstdio>
#include <cstring>
#include <ctime>

namespace acs::task {

namespace {

std::int64_t now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

std::int64_t seconds_to_ns(double s) noexcept { return static_cast<std::int64_t>(s * 1e9); }

Vec3 vec(const double v[3]) noexcept { return Vec3(v[0], v[1], v[2]); }
void put(const Vec3& v, double out[3]) noexcept {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}

}  // namespace

__attribute__((weak)) void alloc_probe_start() noexcept {}
__attribute__((weak)) void alloc_probe_stop() noexcept {}

ControllerInputs to_inputs(const acs_msg_SensorSample& s) noexcept {
  ControllerInputs in;
  in.t_ns = s.t_ns;
  in.omega_BI_B = vec(s.omega_BI_B);
  in.lambda_IB = Quat(s.lambda_IB[0], s.lambda_IB[1], s.lambda_IB[2], s.lambda_IB[3]);
  in.q_B_meas = vec(s.q_B);
  in.r_G_m = vec(s.r_G_m);
  in.v_G_m_s = vec(s.v_G_m_s);
  in.omega_valid = (s.flags & acs_msg_SENSOR_OMEGA_VALID) != 0;
  in.attitude_valid = (s.flags & acs_msg_SENSOR_ATTITUDE_VALID) != 0;
  in.q_B_valid = (s.flags & acs_msg_SENSOR_Q_B_VALID) != 0;
  in.nav_valid = (s.flags & acs_msg_SENSOR_NAV_VALID) != 0;
  return in;
}

void fill_torque(const ControllerOutputs& out, std::uint64_t sequence,
                 const acs_msg_SensorSample& answered, acs_msg_TorqueCommand& cmd) noexcept {
  cmd = acs_msg_TorqueCommand{};
  cmd.sequence_number = sequence;
  cmd.sample_sequence = answered.sequence_number;
  cmd.t_ns = answered.t_ns;
  put(out.torque_B_Nm, cmd.torque_B_Nm);
  cmd.mode = static_cast<std::uint8_t>(out.mode);
  cmd.status = static_cast<std::uint8_t>(out.status);
  cmd.saturated = out.saturated;
  cmd.qhat_valid = out.plan_active;
  put(out.qhat_B, cmd.qhat_B);
  cmd.time_to_go_s = out.time_to_go_s;
}

Status apply_mode_command(Controller& c, const acs_msg_ModeCommand& m) noexcept {
  switch (m.kind) {
    case acs_msg_MODE_STANDBY: return c.request_mode(Mode::kStandby);
    case acs_msg_MODE_STABILIZE: return c.request_mode(Mode::kStabilize);
    case acs_msg_MODE_SAFE: return c.request_mode(Mode::kSafe);
    case acs_msg_MODE_REORIENT:
      return c.request_reorient(m.t1_s, vec(m.q_B_t1), vec(m.q_B_dot_t1));
    case acs_msg_TARGET_POINTING_AXIS: return c.set_pointing_axis(vec(m.vector));
    case acs_msg_TARGET_INERTIAL: return c.set_inertial_target(vec(m.vector));
    default: return Status::kBadMode;
  }
}

bool Executive::init(const TaskConfig& cfg, DdsIo& io) noexcept {
  cfg_ = cfg;
  io_ = &io;
  health_ = TaskHealth{};
  gate_ = SampleGate{};
  torque_sequence_ = 0;
  have_command_counter_ = false;
  last_valid_rx_ns_ = now_ns();  // the never-received timer starts now
  last_health_ns_ = last_valid_rx_ns_;
  if (controller_.configure(cfg.controller).status != Status::kOk) {
    return false;
  }
  return health_pub_.start(io);  // the telemetry thread is created here, at init
}

void Executive::shutdown() noexcept {
  publish_health();
  health_pub_.stop();
}

void Executive::handle_commands() noexcept {
  const int n = io_->take_mode_commands(commands_, DdsIo::kMaxTake);
  for (int i = 0; i < n; ++i) {
    const acs_msg_ModeCommand& m = commands_[i];
    if (have_command_counter_ && m.counter <= last_command_counter_) {
      ++health_.commands_rejected;  // a repeat or an old command: refused, counted
      continue;
    }
    have_command_counter_ = true;
    last_command_counter_ = m.counter;
    if (apply_mode_command(controller_, m) == Status::kOk) {
      ++health_.commands_accepted;
    } else {
      ++health_.commands_rejected;
    }
  }
  if (n > 0) {
    publish_health();  // acknowledges the command counter at once
  }
}

bool Executive::process_sample(const acs_msg_SensorSample& s, std::int64_t now, bool check_age) noexcept {
  ++health_.samples_received;
  // A publisher that starts again (sequence 1 after a history) is a restarted plant or
  // sensor process: start afresh rather than refuse everything it sends.
  if (s.sequence_number == 1 && gate_.last_sequence() > 1) {
    gate_.reset();
    controller_.restart();  // counters are kept: nothing is lost from the health report
    ++health_.peer_restarts;
  }
  const SampleVerdict v = gate_.check(s.sequence_number, s.t_ns);
  health_.samples_missing = gate_.counters().missing;
  if (v != SampleVerdict::kAccept) {
    ++health_.samples_out_of_order;
    return false;
  }
  if (check_age) {
    const std::int64_t age = dds_time() - io_->last_source_time_ns();
    if (age > seconds_to_ns(cfg_.executive.max_sample_age_s)) {
      ++health_.samples_stale;
      return false;
    }
  }
  const std::int64_t t0 = now_ns();
  const std::uint64_t rejected_before = controller_.counters().inputs_rejected;
  controller_.step(to_inputs(s), out_);
  if (controller_.counters().inputs_rejected > rejected_before) {
    ++health_.samples_rejected;
  } else {
    last_valid_rx_ns_ = now;
    health_.link_ok = true;
    lost_announced_ = false;
  }
  last_sample_t_ns_ = s.t_ns;
  acs_msg_TorqueCommand cmd;
  fill_torque(out_, ++torque_sequence_, s, cmd);
  if (io_->write_torque(cmd)) {
    ++health_.torques_published;
  } else {
    ++health_.publish_errors;
  }
  const std::int64_t exec = now_ns() - t0;
  health_.last_exec_ns = exec;
  if (exec > health_.max_exec_ns) {
    health_.max_exec_ns = exec;
  }
  ++health_.cycles;
  if (probe_warmup_ > 0 && !probe_started_ && health_.cycles >= probe_warmup_) {
    probe_started_ = true;
    alloc_probe_start();
  }
  return true;
}

void Executive::check_link(std::int64_t now) noexcept {
  if (lost_announced_) {
    return;  // already lost and reported; cleared by the next valid sample
  }
  if (now - last_valid_rx_ns_ <= seconds_to_ns(cfg_.executive.sample_timeout_s)) {
    return;
  }
  // Lost, or never received since start: counted and reported once per loss.
  ++health_.link_losses;
  health_.link_ok = false;
  lost_announced_ = true;
  controller_.declare_input_loss();
  publish_zero_torque();
  publish_health();
}

void Executive::publish_zero_torque() noexcept {
  acs_msg_TorqueCommand cmd{};
  cmd.sequence_number = ++torque_sequence_;
  cmd.sample_sequence = 0;
  cmd.t_ns = last_sample_t_ns_;
  cmd.mode = static_cast<std::uint8_t>(Mode::kSafe);
  cmd.status = static_cast<std::uint8_t>(Status::kInputMissing);
  if (io_->write_torque(cmd)) {
    ++health_.torques_published;
  } else {
    ++health_.publish_errors;
  }
}

void Executive::publish_health() noexcept {
  const ControllerCounters& c = controller_.counters();
  acs_msg_ControllerHealth h{};
  h.t_ns = last_sample_t_ns_;
  h.mode = static_cast<std::uint8_t>(health_.link_ok ? controller_.mode() : Mode::kSafe);
  h.last_status = static_cast<std::uint8_t>(out_.status);
  h.cycles = health_.cycles;
  h.cycle_slips = health_.cycle_slips;
  h.last_exec_ns = health_.last_exec_ns;
  h.max_exec_ns = health_.max_exec_ns;
  h.last_wake_late_ns = health_.last_wake_late_ns;
  h.max_wake_late_ns = health_.max_wake_late_ns;
  h.samples_received = health_.samples_received;
  h.samples_stale = health_.samples_stale;
  h.samples_rejected = health_.samples_rejected;
  h.samples_out_of_order = health_.samples_out_of_order;
  h.samples_missing = health_.samples_missing;
  h.commands_accepted = health_.commands_accepted;
  h.commands_rejected = health_.commands_rejected;
  h.last_command_counter = last_command_counter_;
  h.saturation_count = c.saturated_steps;
  h.safe_entries = c.safe_entries;
  h.torques_published = health_.torques_published;
  h.link_losses = health_.link_losses;
  h.sample_writers_alive = io_->peers_alive();
  h.link_ok = health_.link_ok;
  h.psi_rad = out_.psi_rad;
  h.time_to_go_s = out_.time_to_go_s;
  h.commands_refused_sender = io_->refused_samples();  // secure profile: not the operator
  health_pub_.submit(h);
  last_health_ns_ = now_ns();
  cycles_at_last_health_ = health_.cycles;
  received_at_last_health_ = health_.samples_received;
}

void Executive::maybe_publish_health(bool force) noexcept {
  // Every health_every_cycles cycles, but at most 10 times per wall second (lockstep runs
  // thousands of cycles a second: health there would cost more than the control), and at
  // least once a wall second.
  const std::int64_t since = now_ns() - last_health_ns_;
  const bool due_cycles = health_.cycles - cycles_at_last_health_ >= cfg_.executive.health_every_cycles &&
                          since >= 100'000'000LL;
  const bool due_time = since >= 1'000'000'000LL;
  if (force || due_cycles || due_time) {
    publish_health();
  }
}

namespace {
// Bytes of heap in use in all malloc arenas (glibc mallinfo2): at the loop's start and end only.
std::size_t heap_in_use_bytes() noexcept {
  const struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
}
void report_heap(std::size_t after_init) noexcept {
  std::fprintf(stderr,
               "acs_task: heap in use (mallinfo2, all threads): after init %zu bytes, at exit "
               "%zu bytes\n",
               after_init, heap_in_use_bytes());
}
}  // namespace

int Executive::run_realtime(const std::atomic<bool>& stop) noexcept {
  heap_after_init_bytes_ = heap_in_use_bytes();
  const std::int64_t period = static_cast<std::int64_t>(std::llround(1e9 / cfg_.executive.rate_hz));
  std::int64_t next = now_ns() + period;
  while (!stop.load(std::memory_order_relaxed)) {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(next / 1'000'000'000LL);
    ts.tv_nsec = static_cast<long>(next % 1'000'000'000LL);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
      if (stop.load(std::memory_order_relaxed)) {
        break;
      }
    }
    const std::int64_t wake = now_ns();
    const std::int64_t late = wake - next;
    ++health_.ticks;
    health_.last_wake_late_ns = late;
    if (late > health_.max_wake_late_ns) {
      health_.max_wake_late_ns = late;
    }
    lateness_.add(late);
    if (late >= period) {
      // Whole periods missed: count them and re-phase instead of running a burst.
      const std::int64_t missed = late / period;
      health_.cycle_slips += static_cast<std::uint64_t>(missed);
      next += missed * period;
    }
    handle_commands();
    const int n = io_->take_samples(samples_, DdsIo::kMaxTake);
    if (n < 0) {
      return 1;
    }
    if (n == 0) {
      ++health_.samples_stale;  // a tick with no new sample
    } else {
      // Older samples of the batch are superseded by the newest: bookkept, counted stale.
      for (int i = 0; i + 1 < n; ++i) {
        ++health_.samples_received;
        if (gate_.check(samples_[i].sequence_number, samples_[i].t_ns) == SampleVerdict::kAccept) {
          ++health_.samples_stale;
        } else {
          ++health_.samples_out_of_order;
        }
      }
      (void)process_sample(samples_[n - 1], wake, true);
    }
    check_link(wake);
    if (!health_.link_ok) {
      publish_zero_torque();  // no rate known: command nothing, every tick
    }
    maybe_publish_health(false);
    next += period;
  }
  alloc_probe_stop();
  std::fprintf(stderr,
               "acs_task: wake-up lateness over %llu ticks: p50 %lld ns, p99 %lld ns, max %lld ns "
               "(histogram, 1 us bins below 2 ms)\n",
               static_cast<unsigned long long>(lateness_.count()),
               static_cast<long long>(lateness_.quantile_ns(0.50)),
               static_cast<long long>(lateness_.quantile_ns(0.99)),
               static_cast<long long>(lateness_.max_ns()));
  report_heap(heap_after_init_bytes_);
  return 0;
}

int Executive::run_lockstep(const std::atomic<bool>& stop) noexcept {
  heap_after_init_bytes_ = heap_in_use_bytes();
  while (!stop.load(std::memory_order_relaxed)) {
    const bool got = io_->wait_for_data(100'000'000LL);
    if (!got && (health_.cycles != cycles_at_last_health_ ||
                 health_.samples_received != received_at_last_health_)) {
      publish_health();  // the simulator paused or finished: report the final counts now
    }
    handle_commands();
    const int n = io_->take_samples(samples_, DdsIo::kMaxTake);
    if (n < 0) {
      return 1;
    }
    const std::int64_t now = now_ns();
    for (int i = 0; i < n; ++i) {
      (void)process_sample(samples_[i], now, false);  // the simulator owns time: no age
    }
    check_link(now);
    maybe_publish_health(false);
  }
  alloc_probe_stop();
  report_heap(heap_after_init_bytes_);
  return 0;
}

}  // namespace acs::task
