// Task health: the counters and timing the executive keeps (F Prime rate-group style:
// cycle slips and max execution time), published as ControllerHealth.
#pragma once

#include <cstdint>

namespace acs::task {

struct TaskHealth {
  std::uint64_t cycles = 0;             // control cycles run (samples answered)
  std::uint64_t ticks = 0;              // realtime ticks
  std::uint64_t cycle_slips = 0;        // ticks woken later than one whole period
  std::int64_t last_exec_ns = 0;
  std::int64_t max_exec_ns = 0;
  std::int64_t last_wake_late_ns = 0;
  std::int64_t max_wake_late_ns = 0;
  std::uint64_t samples_received = 0;   // valid samples taken from the bus
  std::uint64_t samples_stale = 0;      // too old at their tick, or a tick with no new sample
  std::uint64_t samples_rejected = 0;   // data the controller refused
  std::uint64_t samples_out_of_order = 0;  // duplicate, older sequence, or time not increasing
  std::uint64_t samples_missing = 0;    // sequence gaps
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_rejected = 0;
  std::uint64_t torques_published = 0;
  std::uint64_t publish_errors = 0;
  std::uint64_t link_losses = 0;        // sample timeouts
  std::uint64_t peer_restarts = 0;      // the sample source started again (sequence 1)
  bool link_ok = false;
};

}  // namespace acs::task
