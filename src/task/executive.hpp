// The ACS task's executive: moves data between the bus and the controller and keeps time.
// The controller computes; the executive only schedules, validates freshness and reports.
//
//   realtime: a fixed-rate loop on clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME); each tick
//             takes the newest sample, checks it (sequence, time, age from its source
//             timestamp), steps the controller and publishes the torque.
//   lockstep: steps on each new sample, with the sample's own time, so the simulator owns
//             time and the loop runs as fast as the exchange allows.
// Faults: no valid sample for sample_timeout_s → the controller is told (SAFE) and a zero
// torque is published each cycle until samples return (no rate is known). Ticks and samples
// that are late, repeated, out of order or missing are counted, never silently dropped.
#pragma once

#include <atomic>
#include <cstdint>

#include "acs/controller.hpp"
#include "task/config.hpp"
#include "task/dds_io.hpp"
#include "task/health.hpp"
#include "task/health_publisher.hpp"
#include "task/lateness_histogram.hpp"
#include "task/sample_gate.hpp"

namespace acs::task {

// Conversions between the bus types and the controller's (pure; tested on their own).
ControllerInputs to_inputs(const acs_msg_SensorSample& s) noexcept;
void fill_torque(const ControllerOutputs& out, std::uint64_t sequence,
                 const acs_msg_SensorSample& answered, acs_msg_TorqueCommand& cmd) noexcept;

// Applies one ModeCommand to the controller; returns the controller's status (kBadMode for
// an unknown kind).
Status apply_mode_command(Controller& c, const acs_msg_ModeCommand& m) noexcept;

class Executive {
 public:
  // Configures the controller (the config has been validated by the loader).
  bool init(const TaskConfig& cfg, DdsIo& io) noexcept;

  // Runs until *stop becomes true. Returns 0, or 1 on a bus error.
  int run_realtime(const std::atomic<bool>& stop) noexcept;
  int run_lockstep(const std::atomic<bool>& stop) noexcept;

  // Publishes a zero torque marked SAFE (on shutdown).
  void publish_zero_torque() noexcept;
  // Publishes a last health snapshot and stops the telemetry thread.
  void shutdown() noexcept;

  const TaskHealth& health() const noexcept { return health_; }
  // Wake-up lateness of the realtime loop (every tick); printed with its p50/p99/max and the
  // heap in use at the end of run_realtime() (benchmarks: tests/bench/run.sh).
  const LatenessHistogram& wake_lateness() const noexcept { return lateness_; }
  const Controller& controller() const noexcept { return controller_; }

  // Allocation probe hooks (tests): called on the control thread after `warmup` cycles and
  // at exit. No-ops unless a test build links strong definitions.
  void set_alloc_probe_warmup(std::uint64_t cycles) noexcept { probe_warmup_ = cycles; }

 private:
  void handle_commands() noexcept;
  // Checks and answers one sample; returns false if it was refused before the controller.
  bool process_sample(const acs_msg_SensorSample& s, std::int64_t now_ns,
                      bool check_age) noexcept;
  void check_link(std::int64_t now_ns) noexcept;
  void maybe_publish_health(bool force) noexcept;
  void publish_health() noexcept;

  TaskConfig cfg_{};
  DdsIo* io_ = nullptr;
  HealthPublisher health_pub_{};
  Controller controller_{};
  SampleGate gate_{};
  TaskHealth health_{};
  ControllerOutputs out_{};
  acs_msg_SensorSample samples_[DdsIo::kMaxTake] = {};
  acs_msg_ModeCommand commands_[DdsIo::kMaxTake] = {};
  std::uint64_t torque_sequence_ = 0;
  std::uint64_t last_command_counter_ = 0;
  bool have_command_counter_ = false;
  std::int64_t last_valid_rx_ns_ = 0;   // monotonic time of the last accepted valid sample
  std::int64_t last_health_ns_ = 0;
  std::int64_t last_sample_t_ns_ = 0;
  std::uint64_t cycles_at_last_health_ = 0;
  std::uint64_t received_at_last_health_ = 0;  // refused samples change no cycle count
  LatenessHistogram lateness_{};
  std::size_t heap_after_init_bytes_ = 0;  // mallinfo2 as the loop starts
  std::uint64_t probe_warmup_ = 0;
  bool probe_started_ = false;
  bool lost_announced_ = false;
};

// Allocation probe (weak no-op defaults in executive.cpp; tests/task provides real ones).
void alloc_probe_start() noexcept;
void alloc_probe_stop() noexcept;

}  // namespace acs::task
