// SPDX-License-Identifier: Apache-2.0
#include "acs/task/executive.hpp"

#include <malloc.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>

#include "acs/task/convert.hpp"
#include "acs/task/log.hpp"

namespace acs::task {

namespace {

// Seconds → ns for the executive's own timers: the loader bounds them; this clamps anyway
// so that no value can overflow the int64 arithmetic below.
std::int64_t seconds_to_ns(double s) noexcept {
  if (!(s > 0.0)) {
    return 0;
  }
  constexpr double kMaxS = 1.0e6;  // 11.6 days: far beyond every configured bound
  return static_cast<std::int64_t>(std::llround((s < kMaxS ? s : kMaxS) * 1e9));
}

// Executable rates: what the loader accepts, checked again here (the executive depends on it).
constexpr double kMinRateHz = 0.1;
constexpr double kMaxRateHz = 10'000.0;

// Bytes of heap in use in all malloc arenas (glibc mallinfo2): at the loop's start and end only.
std::size_t heap_in_use_bytes() noexcept {
  const struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
}
void report_heap(std::size_t after_init) noexcept {
  log_line(Severity::kInfo,
           "heap in use (mallinfo2, all threads): after init %zu bytes, at exit %zu bytes",
           after_init, heap_in_use_bytes());
}

}  // namespace

__attribute__((weak)) void alloc_probe_start() noexcept {}
__attribute__((weak)) void alloc_probe_stop() noexcept {}

std::int64_t MonotonicClock::monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

bool Executive::init(const TaskConfig& cfg, Bus& bus, Clock& clock) noexcept {
  const ExecutiveConfig& e = cfg.executive;
  if (!(e.rate_hz >= kMinRateHz && e.rate_hz <= kMaxRateHz)) {
    return false;
  }
  cfg_ = cfg;
  bus_ = &bus;
  clock_ = &clock;
  period_ns_ = static_cast<std::int64_t>(std::llround(1e9 / e.rate_hz));
  sample_timeout_ns_ = seconds_to_ns(e.sample_timeout_s);
  max_age_ns_ = seconds_to_ns(e.max_sample_age_s);
  max_ahead_ns_ = seconds_to_ns(e.max_clock_ahead_s);
  const std::int64_t window_ns = seconds_to_ns(e.resync_window_s);
  if (sample_timeout_ns_ < period_ns_ || window_ns <= 0 || max_age_ns_ <= 0 || max_ahead_ns_ <= 0) {
    return false;
  }
  gate_.configure(window_ns);
  commands_gate_.reset();
  health_ = TaskHealth{};
  health_msg_ = ControllerHealthMsg{};
  torque_sequence_ = 0;
  last_command_counter_ = 0;
  last_command_writer_ = 0;
  last_command_status_ = Status::kOk;
  ever_committed_ = false;
  lost_announced_ = false;
  torque_readers_ = 0;
  sample_writers_ = 0;
  probe_started_ = false;
  last_valid_rx_ns_ = clock.monotonic_ns();  // the start-up timer starts now
  last_health_ns_ = last_valid_rx_ns_;
  cycles_at_last_health_ = 0;
  received_at_last_health_ = 0;
  loop_passes_.store(0, std::memory_order_relaxed);
  out_ = ControllerOutputs{};
  if (controller_.configure(cfg.controller).status != Status::kOk) {
    return false;
  }
  reported_ = Reported{};
  reported_.mode = controller_.mode();
  reported_.phase = out_.pass_phase;
  return true;
}

Mode Executive::reported_mode() const noexcept {
  // Before the first sample the torque is zero and the health says SAFE, but nothing has
  // been lost: the events report the configured mode until a link that existed is lost.
  return ever_committed_ && !health_.link_ok ? Mode::kSafe : controller_.mode();
}

void Executive::emit(EventCode code, const std::int64_t (&a)[4], const double (&x)[2]) noexcept {
  EventMsg e;
  e.t_ns = last_sample_t_ns_;
  e.wall_ns = bus_->wall_time_ns();
  e.severity = severity_of(code);
  e.code = code;
  e.mode = static_cast<std::uint8_t>(reported_mode());
  for (int i = 0; i < 4; ++i) {
    e.a[i] = a[i];
  }
  e.x[0] = x[0];
  e.x[1] = x[1];
  ++health_.events;
  if (!bus_->write_event(e)) {
    ++health_.events_dropped;
  }
}

void Executive::announce(EventCode code, std::int64_t a0, std::int64_t a1, std::int64_t a2,
                         double x0, double x1) noexcept {
  if (bus_ != nullptr) {
    emit(code, {a0, a1, a2, 0}, {x0, x1});
  }
}

void Executive::observe(EventCause context) noexcept {
  const ControllerCounters& c = controller_.counters();
  Reported& r = reported_;
  // (called every cycle: what only an event needs is computed in its branch)
  auto t1_s = [this]() { return controller_.plan().valid() ? controller_.plan().t1_s() : 0.0; };
  // Plans first: a refused plan explains the mode change that follows it.
  if (c.plans_built > r.plans_built) {
    emit(EventCode::kPlanBuilt, {static_cast<std::int64_t>(c.plans_built), 0, 0, 0},
         {t1_s(), out_.time_to_go_s});
  }
  if (c.plans_repaired > r.plans_repaired) {
    emit(EventCode::kPlanRepaired, {static_cast<std::int64_t>(c.plans_repaired), 0, 0, 0},
         {t1_s(), 0.0});
  }
  if (c.plans_refused > r.plans_refused) {
    emit(EventCode::kPlanRefused,
         {static_cast<std::int64_t>(c.plans_refused), static_cast<std::int64_t>(out_.status), 0, 0},
         {0.0, 0.0});
  }
  const Mode now_mode = reported_mode();
  if (now_mode != r.mode) {
    EventCause cause = context;
    if (c.safe_entries > r.safe_entries && context != EventCause::kLinkLoss &&
        context != EventCause::kStreamEnded) {
      cause = EventCause::kInputFault;
    } else if (c.recoveries > r.recoveries) {
      cause = EventCause::kRecovery;
    } else if (c.plans_refused > r.plans_refused) {
      cause = EventCause::kPlanRefused;
    }
    const auto from = static_cast<std::int64_t>(r.mode);
    const auto to = static_cast<std::int64_t>(now_mode);
    const auto why = static_cast<std::int64_t>(cause);
    r.mode = now_mode;  // before emit: the event carries the new mode
    if (now_mode == Mode::kSafe) {
      emit(EventCode::kSafeEntered, {why, from, static_cast<std::int64_t>(out_.status), 0},
           {0.0, 0.0});
    } else if (from == static_cast<std::int64_t>(Mode::kSafe)) {
      emit(EventCode::kSafeExited, {why, to, 0, 0}, {0.0, 0.0});
    } else {
      emit(EventCode::kModeChanged, {from, to, why, 0}, {0.0, 0.0});
    }
  }
  if (out_.pass_phase != r.phase) {
    emit(EventCode::kPassPhaseChanged,
         {static_cast<std::int64_t>(r.phase), static_cast<std::int64_t>(out_.pass_phase), 0, 0},
         {0.0, 0.0});
    r.phase = out_.pass_phase;
  }
  if (out_.visibility_valid) {
    if (r.visibility_known && out_.visible != r.visible) {
      emit(out_.visible ? EventCode::kAcquisition : EventCode::kLossOfSignal, {0, 0, 0, 0},
           {out_.elevation_rad, out_.range_m});
    }
    r.visibility_known = true;
    r.visible = out_.visible;
  }
  if (health_.sample_writers_seen > r.writers_seen) {
    if (health_.sample_writers_seen > 1) {
      emit(EventCode::kSensorWriterCompeting,
           {static_cast<std::int64_t>(health_.sample_writers_seen),
            static_cast<std::int64_t>(gate_.active_writer()), 0, 0},
           {0.0, 0.0});
    }
    r.writers_seen = health_.sample_writers_seen;
  }
  if (health_.sample_writer_switches > r.switches) {
    emit(EventCode::kSensorWriterSwitched,
         {static_cast<std::int64_t>(gate_.active_writer()),
          static_cast<std::int64_t>(health_.sample_writer_switches), 0, 0},
         {0.0, 0.0});
    r.switches = health_.sample_writer_switches;
  }
  if (health_.stream_restarts > r.restarts) {
    emit(EventCode::kStreamResynced, {1, 0, 0, 0}, {0.0, 0.0});
    r.restarts = health_.stream_restarts;
  }
  if (health_.resyncs > r.resyncs) {
    emit(EventCode::kStreamResynced, {2, 0, 0, 0}, {0.0, 0.0});
    r.resyncs = health_.resyncs;
  }
  r.plans_built = c.plans_built;
  r.plans_repaired = c.plans_repaired;
  r.plans_refused = c.plans_refused;
  r.safe_entries = c.safe_entries;
  r.recoveries = c.recoveries;
}

void Executive::handle_commands(std::int64_t now) noexcept {
  const int n = bus_->take_commands(commands_, Bus::kMaxTake);
  if (n <= 0) {
    return;  // the usual cycle: nothing more to do here
  }
  if (gate_.has_active() && !gate_.active_gone() && !bus_->writer_alive(gate_.active_writer())) {
    // The sensor stream has ended (its writer left the bus): judge these commands without
    // its clock (a new run's REORIENT is timed on the new run's clock, not the old one's).
    gate_.mark_active_gone();
    controller_.resume_stream();
  }
  for (int i = 0; i < n; ++i) {
    const ReceivedCommand& r = commands_[i];
    last_command_counter_ = r.msg.counter;
    last_command_writer_ = r.writer;
    if (commands_gate_.check(r.writer, r.msg.counter, now) == CommandVerdict::kRepeat) {
      ++health_.commands_replayed;  // a repeat or an old command of this writer: refused
      last_command_status_ = Status::kRepeatedCommand;
      emit(EventCode::kCommandRefused,
           {static_cast<std::int64_t>(r.msg.counter), static_cast<std::int64_t>(r.writer),
            static_cast<std::int64_t>(r.msg.kind), static_cast<std::int64_t>(last_command_status_)},
           {0.0, 0.0});
      continue;
    }
    last_command_status_ = apply_mode_command(controller_, r.msg);
    if (last_command_status_ == Status::kOk) {
      ++health_.commands_accepted;
    } else {
      ++health_.commands_rejected;
    }
    // The acknowledgement of this command, after the mode change it caused (acs_ctl waits
    // for its counter; the health's last_command_* shows only the newest of a take).
    observe(EventCause::kCommand);
    emit(last_command_status_ == Status::kOk ? EventCode::kCommandAccepted
                                             : EventCode::kCommandRefused,
         {static_cast<std::int64_t>(r.msg.counter), static_cast<std::int64_t>(r.writer),
          static_cast<std::int64_t>(r.msg.kind), static_cast<std::int64_t>(last_command_status_)},
         {0.0, 0.0});
  }
  health_.command_writers_seen = commands_gate_.writers_seen();
  publish_health();  // acknowledges each command's counter at once
}

void Executive::count_refusal(SampleVerdict v) noexcept {
  if (v == SampleVerdict::kOtherWriter) {
    ++health_.samples_other_writer;
  } else if (v == SampleVerdict::kJump) {
    ++health_.sequence_jumps;
  } else {
    ++health_.samples_out_of_order;
  }
}

bool Executive::clock_checks(const ReceivedSample& r, bool realtime) noexcept {
  // Both wall clock; a writer chooses its source timestamp freely (dds_write_ts), so the
  // difference saturates instead of overflowing.
  std::int64_t age = 0;
  if (__builtin_sub_overflow(r.reception_time_ns, r.source_time_ns, &age)) {
    age = r.source_time_ns > r.reception_time_ns ? std::numeric_limits<std::int64_t>::min()
                                                  : std::numeric_limits<std::int64_t>::max();
  }
  if (age < -max_ahead_ns_) {
    ++health_.samples_ahead;  // the writer's clock runs ahead: it cannot look fresh forever
    return false;
  }
  if (realtime && age > max_age_ns_) {
    ++health_.samples_stale;
    return false;
  }
  return true;
}

void Executive::supersede(const ReceivedSample& r, std::int64_t now) noexcept {
  ++health_.samples_received;
  const SensorSampleMsg& s = r.msg;
  const Admission a =
      gate_.admit(r.writer, s.sequence, s.t_ns, (s.flags & kSensorStreamRestart) != 0, now,
                  [this](WriterId w) { return bus_->writer_alive(w); });
  if (a.verdict != SampleVerdict::kAccept) {
    count_refusal(a.verdict);
    return;
  }
  gate_.note_refused_in_order(a, s.sequence);  // not missing: superseded by a newer one
  ++health_.samples_stale;
}

bool Executive::process_sample(const ReceivedSample& r, std::int64_t now, bool realtime) noexcept {
  ++health_.samples_received;
  const SensorSampleMsg& s = r.msg;
  const Admission a =
      gate_.admit(r.writer, s.sequence, s.t_ns, (s.flags & kSensorStreamRestart) != 0, now,
                  [this](WriterId w) { return bus_->writer_alive(w); });
  health_.sample_writers_seen = gate_.writers_seen();
  if (a.verdict != SampleVerdict::kAccept) {
    count_refusal(a.verdict);
    return false;
  }
  if (!clock_checks(r, realtime)) {
    gate_.note_refused_in_order(a, s.sequence);
    return false;
  }
  // A stream that starts again (not the first one) may restart its clock: the controller
  // forgets the old time base and keeps the operator's intent.
  const bool discontinuity = a.start != StreamStart::kNone && a.start != StreamStart::kFirst;
  if (discontinuity) {
    controller_.resume_stream();
  }
  const std::int64_t t0 = clock_->monotonic_ns();
  const std::uint64_t rejected_before = controller_.counters().inputs_rejected;
  controller_.step(to_inputs(s), out_);
  const bool valid = controller_.counters().inputs_rejected == rejected_before;
  if (valid) {
    health_.samples_missing += gate_.commit(a, s.sequence, s.t_ns, now);
    switch (a.start) {
      case StreamStart::kSwitch: ++health_.sample_writer_switches; break;
      case StreamStart::kRestart: ++health_.stream_restarts; break;
      case StreamStart::kResync: ++health_.resyncs; break;
      case StreamStart::kFirst:
      case StreamStart::kNone: break;
    }
    const bool first = !ever_committed_;
    const bool was_lost = lost_announced_ && ever_committed_;
    ever_committed_ = true;
    health_.link_ok = true;
    lost_announced_ = false;
    if (first) {
      emit(EventCode::kStreamStarted, {static_cast<std::int64_t>(r.writer), 0, 0, 0}, {0.0, 0.0});
    } else if (was_lost) {
      emit(EventCode::kLinkRecovered, {0, 0, 0, 0},
           {static_cast<double>(now - last_valid_rx_ns_) * 1e-9, 0.0});
    }
    last_valid_rx_ns_ = now;
  } else {
    ++health_.samples_rejected;
    gate_.note_refused_in_order(a, s.sequence);
  }
  last_sample_t_ns_ = s.t_ns;
  if (bus_->write_torque(make_torque(out_, ++torque_sequence_, s))) {
    ++health_.torques_published;
  } else {
    ++health_.publish_errors;
  }
  observe(EventCause::kAutomatic);
  const std::int64_t exec = clock_->monotonic_ns() - t0;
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
  if (lost_announced_ || now - last_valid_rx_ns_ <= sample_timeout_ns_) {
    return;  // fresh, or already lost and reported (cleared by the next committed sample)
  }
  // Lost (after samples had come), or none since start: counted and reported once. Only a
  // loss latches the controller's SAFE (recovery after valid_steps_to_recover samples): before
  // the first sample there was no stream to lose, and the first one starts the controller as
  // it would have within the timeout (a run must not depend on how long its simulator took
  // to start). Meanwhile the torque is zero and the health says SAFE, as for a loss.
  // A writer that left the bus (deleted: a simulator that finished, a driver stopped) is an
  // end of the stream, not a loss; one still matched but silent (a crash within its lease, a
  // partition, a hung driver) is a loss. Both make SAFE the same way.
  const double silent_s = static_cast<double>(now - last_valid_rx_ns_) * 1e-9;
  const bool ended = ever_committed_ && gate_.has_active() && !bus_->writer_alive(gate_.active_writer());
  if (ended) {
    ++health_.stream_ends;
    controller_.declare_input_loss();
  } else if (ever_committed_) {
    ++health_.link_losses;
    controller_.declare_input_loss();
  } else {
    ++health_.startup_timeouts;
  }
  health_.link_ok = false;
  lost_announced_ = true;
  if (ended) {
    emit(EventCode::kStreamEnded, {static_cast<std::int64_t>(gate_.active_writer()), 0, 0, 0},
         {silent_s, 0.0});
  } else if (ever_committed_) {
    emit(EventCode::kLinkLost, {static_cast<std::int64_t>(health_.link_losses), 0, 0, 0},
         {silent_s, 0.0});
  } else {
    emit(EventCode::kNoSamplesYet, {0, 0, 0, 0}, {silent_s, 0.0});
  }
  observe(ended ? EventCause::kStreamEnded : EventCause::kLinkLoss);
  publish_zero_torque();
  publish_health();
}

void Executive::publish_zero_torque() noexcept {
  TorqueCommandMsg cmd;
  cmd.sequence = ++torque_sequence_;
  cmd.sample_sequence = 0;
  cmd.t_ns = last_sample_t_ns_;
  cmd.mode = static_cast<std::uint8_t>(Mode::kSafe);
  cmd.status = static_cast<std::uint8_t>(Status::kInputMissing);
  if (bus_->write_torque(cmd)) {
    ++health_.torques_published;
  } else {
    ++health_.publish_errors;
  }
}

void Executive::publish_health() noexcept {
  const ControllerCounters& c = controller_.counters();
  ControllerHealthMsg& h = health_msg_;
  h.t_ns = last_sample_t_ns_;
  h.mode = static_cast<std::uint8_t>(health_.link_ok ? controller_.mode() : Mode::kSafe);
  h.last_status = static_cast<std::uint8_t>(out_.status);
  h.task = health_;
  h.saturation_count = c.saturated_steps;
  h.safe_entries = c.safe_entries;
  h.last_command_counter = last_command_counter_;
  h.last_command_writer = last_command_writer_;
  h.last_command_status = static_cast<std::uint8_t>(last_command_status_);
  sample_writers_ = bus_->sample_writers_alive();
  h.sample_writers_alive = sample_writers_;
  torque_readers_ = bus_->torque_readers_matched();
  h.torque_readers_matched = torque_readers_;
  h.refused_by_pin = bus_->refused_by_pin();
  h.psi_rad = out_.psi_rad;
  h.time_to_go_s = out_.time_to_go_s;
  if (out_.visibility_valid) {  // else the last known, flagged as such by visibility_valid
    h.visible = out_.visible;
    h.elevation_rad = out_.elevation_rad;
    h.range_m = out_.range_m;
    h.range_rate_m_s = out_.range_rate_m_s;
  }
  h.visibility_valid = out_.visibility_valid;
  h.pass_phase = static_cast<std::uint8_t>(out_.pass_phase);
  h.next_aos_valid = out_.next_aos_valid;
  h.next_aos_s = out_.next_aos_s;
  h.next_los_s = out_.next_los_s;
  h.next_max_elevation_rad = out_.next_max_elevation_rad;
  if (!bus_->write_health(h)) {
    ++health_.publish_errors;
  }
  last_health_ns_ = clock_->monotonic_ns();
  cycles_at_last_health_ = health_.cycles;
  received_at_last_health_ = health_.samples_received;
}

void Executive::watch_peers() noexcept {
  if (bus_->torque_readers_matched() != torque_readers_ ||
      bus_->sample_writers_alive() != sample_writers_) {
    publish_health();  // a new simulator is there (or one left): tell it now, not in a second
  }
}

void Executive::maybe_publish_health(std::int64_t now) noexcept {
  // Every health_every_cycles cycles, but at most 10 times per second of the executive's
  // clock (lockstep runs thousands of cycles a second: health there would cost more than the
  // control), and at least once a second.
  const std::int64_t since = now - last_health_ns_;
  const bool due_cycles =
      health_.cycles - cycles_at_last_health_ >= cfg_.executive.health_every_cycles &&
      since >= 100'000'000LL;
  if (due_cycles || since >= 1'000'000'000LL) {
    publish_health();
  }
}

int Executive::lockstep_cycle() noexcept {
  const std::int64_t now = clock_->monotonic_ns();
  handle_commands(now);
  const int n = bus_->take_samples(samples_, Bus::kMaxTake);
  if (n < 0) {
    return -1;
  }
  for (int i = 0; i < n; ++i) {
    (void)process_sample(samples_[i], now, false);  // the simulator owns time: no age
  }
  check_link(now);
  watch_peers();
  maybe_publish_health(now);
  return n;
}

int Executive::realtime_tick(std::int64_t wake_ns) noexcept {
  ++health_.ticks;
  handle_commands(wake_ns);
  const int n = bus_->take_samples(samples_, Bus::kMaxTake);
  if (n < 0) {
    return -1;
  }
  if (n == 0) {
    ++health_.samples_stale;  // a tick with no new sample
  } else {
    // Answer the newest sample this tick can use: try from the newest back, so that a
    // newest one refused before the controller (another writer's, a duplicate, a clock
    // ahead) does not cost the tick its control step; the older ones are superseded
    // (bookkept, counted stale).
    int answered = -1;
    for (int i = n - 1; i >= 0 && answered < 0; --i) {
      if (process_sample(samples_[i], wake_ns, true)) {
        answered = i;
      }
    }
    for (int i = 0; i < answered; ++i) {
      supersede(samples_[i], wake_ns);
    }
  }
  check_link(wake_ns);
  if (!health_.link_ok) {
    publish_zero_torque();  // no rate known: command nothing, every tick
  }
  watch_peers();
  maybe_publish_health(wake_ns);
  return n;
}

int Executive::run_realtime(const std::atomic<bool>& stop) noexcept {
  heap_after_init_bytes_ = heap_in_use_bytes();
  const std::int64_t period = period_ns_;
  std::int64_t next = clock_->monotonic_ns() + period;
  int rc = 0;
  while (!stop.load(std::memory_order_relaxed)) {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(next / 1'000'000'000LL);
    ts.tv_nsec = static_cast<long>(next % 1'000'000'000LL);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
      if (stop.load(std::memory_order_relaxed)) {
        break;
      }
    }
    const std::int64_t wake = clock_->monotonic_ns();
    const std::int64_t late = wake - next;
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
    if (realtime_tick(wake) < 0) {
      rc = 1;
      break;
    }
    note_loop_pass();
    next += period;
  }
  alloc_probe_stop();
  log_line(Severity::kInfo,
           "wake-up lateness over %llu ticks: p50 %lld ns, p99 %lld ns, max %lld ns "
           "(histogram, 1 us bins below 2 ms)",
           static_cast<unsigned long long>(lateness_.count()),
           static_cast<long long>(lateness_.quantile_ns(0.50)),
           static_cast<long long>(lateness_.quantile_ns(0.99)),
           static_cast<long long>(lateness_.max_ns()));
  report_heap(heap_after_init_bytes_);
  return rc;
}

int Executive::run_lockstep(const std::atomic<bool>& stop) noexcept {
  heap_after_init_bytes_ = heap_in_use_bytes();
  int rc = 0;
  while (!stop.load(std::memory_order_relaxed)) {
    const bool got = bus_->wait_for_data(100'000'000LL);
    if (!got && (health_.cycles != cycles_at_last_health_ ||
                 health_.samples_received != received_at_last_health_)) {
      publish_health();  // the simulator paused or finished: report the final counts now
    }
    if (lockstep_cycle() < 0) {
      rc = 1;
      break;
    }
    note_loop_pass();
  }
  alloc_probe_stop();
  report_heap(heap_after_init_bytes_);
  return rc;
}

}  // namespace acs::task
