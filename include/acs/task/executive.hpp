// SPDX-License-Identifier: Apache-2.0
// The ACS task's executive: moves data between the bus and the controller and keeps time.
// The controller computes; the executive only schedules, gates what arrives and reports. It
// is written against the bus seam (acs/task/bus.hpp) and a clock, so the same code runs over
// Cyclone DDS (acs_task), over the in-memory bus (the simulator's in-process runs, the unit
// tests and the fuzzers) and under a fake clock.
//
//   realtime: a fixed-rate loop on clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME); each
//             tick handles the commands, takes the samples, answers the newest admissible
//             one (older ones are superseded, counted stale), checks the link.
//   lockstep: each cycle answers every sample with the sample's own time, so the simulator
//             owns time and the loop runs as fast as the exchange allows.
//
// Sample rules, in order (acs/task/sample_gate.hpp has the per-writer rules):
//   1. writer: samples of a writer other than the active one are refused and counted
//      (samples_other_writer) while the active one is alive and not silent for the resync
//      window;
//   2. stream: sequence and time must increase per writer (duplicates, older ones and time
//      not increasing are refused: samples_out_of_order) until the resync window of
//      refusals passes (resyncs); an explicit stream restart is honoured on valid data;
//   3. clock: a source time ahead of the reception clock by more than max_clock_ahead_s is
//      refused (samples_ahead); in realtime one older than max_sample_age_s is stale;
//   4. data: the controller validates the values (samples_rejected). Only a sample that
//      passes all four advances its writer's stream. A stream that starts again (a writer
//      switch, a restart, a resync) tells the controller (Controller::resume_stream), which
//      keeps the commanded mode, the fault latch, and replans a REORIENT whose t1 is ahead.
// Commands: replay protection per writer (a new writer starts fresh, a repeat of its own
// counter is refused: commands_replayed); every handled command is acknowledged at once in
// ControllerHealth (last_command_counter, last_command_writer, last_command_status).
// Link: no committed sample for sample_timeout_s → the controller latches SAFE and a zero
// torque is published each cycle until samples return (a link loss, or a start-up timeout
// when no sample has ever been committed).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "acs/controller.hpp"
#include "acs/task/bus.hpp"
#include "acs/task/config.hpp"
#include "acs/task/events.hpp"
#include "acs/task/health.hpp"
#include "acs/task/lateness_histogram.hpp"
#include "acs/task/sample_gate.hpp"

namespace acs::task {

// CLOCK_MONOTONIC.
class MonotonicClock final : public Clock {
 public:
  std::int64_t monotonic_ns() noexcept override;
};

class Executive {
 public:
  // Configures the controller; the config has been validated by the loader (the executive
  // checks again what it depends on: rate, timeouts, windows). false: refused, nothing runs.
  bool init(const TaskConfig& cfg, Bus& bus, Clock& clock) noexcept;

  // One lockstep cycle: commands, then every sample taken (each answered), then the link.
  // Returns the number of samples taken, or -1 on a bus error.
  int lockstep_cycle() noexcept;
  // One realtime tick at monotonic time wake_ns, late_ns behind its schedule (the caller
  // counts slips). Returns the number of samples taken, or -1 on a bus error.
  int realtime_tick(std::int64_t wake_ns) noexcept;

  // Loops until *stop becomes true (the DDS task). Return 0, or 1 on a bus error.
  int run_realtime(const std::atomic<bool>& stop) noexcept;
  int run_lockstep(const std::atomic<bool>& stop) noexcept;

  // Publishes a zero torque marked SAFE (on shutdown).
  void publish_zero_torque() noexcept;
  // Publishes the health snapshot now (the executive also does so on its own schedule).
  void publish_health() noexcept;
  // Emits an event with the executive's time and mode (acs/task/events.hpp): the task's
  // start and stop, the configuration loaded. Control thread (or before / after the loop).
  void announce(EventCode code, std::int64_t a0 = 0, std::int64_t a1 = 0, std::int64_t a2 = 0,
                double x0 = 0.0, double x1 = 0.0) noexcept;
  // The mode the health reports (SAFE while the link is lost).
  Mode reported_mode() const noexcept;
  // Passes of the control loop so far (run_realtime / run_lockstep; each tick or wait). Read
  // by the service watchdog on another thread: it pings systemd only while this advances.
  const std::atomic<std::uint64_t>& loop_pass_counter() const noexcept { return loop_passes_; }

  const TaskHealth& health() const noexcept { return health_; }
  const ControllerHealthMsg& last_health() const noexcept { return health_msg_; }
  const LatenessHistogram& wake_lateness() const noexcept { return lateness_; }
  const Controller& controller() const noexcept { return controller_; }
  const ControllerOutputs& last_outputs() const noexcept { return out_; }
  const SampleGate& sample_gate() const noexcept { return gate_; }
  std::int64_t period_ns() const noexcept { return period_ns_; }

  // Allocation probe hooks (tests): called on the control thread after `warmup` cycles and
  // at exit. No-ops unless a test build links strong definitions.
  void set_alloc_probe_warmup(std::uint64_t cycles) noexcept { probe_warmup_ = cycles; }

 private:
  void handle_commands(std::int64_t now) noexcept;
  // Admits, checks and answers one sample; true if the controller was stepped (answered,
  // whether its data were valid or not), false if it was refused before the controller.
  bool process_sample(const ReceivedSample& r, std::int64_t now, bool realtime) noexcept;
  // Realtime: bookkeeping of a sample superseded by a newer one of the same tick.
  void supersede(const ReceivedSample& r, std::int64_t now) noexcept;
  bool clock_checks(const ReceivedSample& r, bool realtime) noexcept;
  void check_link(std::int64_t now) noexcept;
  void maybe_publish_health(std::int64_t now) noexcept;
  // Publishes a health as soon as the torque readers matched or the sensor writers alive
  // change (a simulator waits for one showing its reader before its first sample).
  void watch_peers() noexcept;
  void count_refusal(SampleVerdict v) noexcept;
  // Events: compares what the health would report with what was last reported as events and
  // emits the differences (mode, plans, pass phase, visibility, sensor writers); `context` is
  // the cause of a mode change that the controller's counters do not explain.
  void observe(EventCause context) noexcept;
  void emit(EventCode code, const std::int64_t (&a)[4], const double (&x)[2]) noexcept;
  void note_loop_pass() noexcept {
    loop_passes_.store(loop_passes_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }

  TaskConfig cfg_{};
  Bus* bus_ = nullptr;
  Clock* clock_ = nullptr;
  Controller controller_{};
  SampleGate gate_{};
  CommandGate commands_gate_{};
  TaskHealth health_{};
  ControllerHealthMsg health_msg_{};
  ControllerOutputs out_{};
  ReceivedSample samples_[Bus::kMaxTake] = {};
  ReceivedCommand commands_[Bus::kMaxTake] = {};
  std::int64_t period_ns_ = 100'000'000;
  std::int64_t sample_timeout_ns_ = 1'000'000'000;
  std::int64_t max_age_ns_ = 500'000'000;
  std::int64_t max_ahead_ns_ = 500'000'000;
  std::uint64_t torque_sequence_ = 0;
  std::uint64_t last_command_counter_ = 0;
  WriterId last_command_writer_ = 0;
  Status last_command_status_ = Status::kOk;
  bool ever_committed_ = false;
  std::int64_t last_valid_rx_ns_ = 0;   // monotonic time of the last committed sample
  std::int64_t last_health_ns_ = 0;
  std::int64_t last_sample_t_ns_ = 0;
  std::uint64_t cycles_at_last_health_ = 0;
  std::uint64_t received_at_last_health_ = 0;  // refused samples change no cycle count
  LatenessHistogram lateness_{};
  std::size_t heap_after_init_bytes_ = 0;  // mallinfo2 as the loop starts
  std::uint64_t probe_warmup_ = 0;
  bool probe_started_ = false;
  bool lost_announced_ = false;
  std::uint32_t torque_readers_ = 0;  // as in the last health
  std::uint32_t sample_writers_ = 0;  // as in the last health
  std::atomic<std::uint64_t> loop_passes_{0};
  // What the events have reported so far (observe()).
  struct Reported {
    Mode mode = Mode::kStandby;
    PassPhase phase = PassPhase::kTrack;
    bool visibility_known = false;
    bool visible = false;
    std::uint64_t plans_built = 0, plans_repaired = 0, plans_refused = 0;
    std::uint64_t safe_entries = 0, recoveries = 0;
    std::uint64_t writers_seen = 0, switches = 0, restarts = 0, resyncs = 0;
  };
  Reported reported_{};
};

// Allocation probe (weak no-op defaults in executive.cpp; tests/integration provides real ones).
void alloc_probe_start() noexcept;
void alloc_probe_stop() noexcept;

}  // namespace acs::task
