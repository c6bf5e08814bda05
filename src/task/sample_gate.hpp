// Freshness checks on samples as they arrive from the bus, before the controller sees them:
// the sequence must increase (a repeat or an older one is refused, a gap is counted as
// missing samples) and the sample time must increase. Pure logic, no I/O: the executive
// calls it, the tests and the fuzzer drive it directly.
#pragma once

#include <cstdint>

namespace acs::task {

enum class SampleVerdict : std::uint8_t {
  kAccept = 0,
  kDuplicate,       // same sequence as the last accepted one
  kOutOfOrder,      // sequence lower than the last accepted one
  kTimeNotIncreasing,
};

struct GateCounters {
  std::uint64_t accepted = 0;
  std::uint64_t duplicates = 0;
  std::uint64_t out_of_order = 0;   // includes time not increasing
  std::uint64_t missing = 0;        // sequence numbers skipped between accepted samples
};

class SampleGate {
 public:
  SampleVerdict check(std::uint64_t sequence, std::int64_t t_ns) noexcept;
  // After a publisher restart (its sequence starts again), the executive resets the gate
  // once it has seen the restart on the bus (a sequence of 1).
  void reset() noexcept { have_last_ = false; }
  const GateCounters& counters() const noexcept { return counters_; }
  std::uint64_t last_sequence() const noexcept { return last_sequence_; }

 private:
  bool have_last_ = false;
  std::uint64_t last_sequence_ = 0;
  std::int64_t last_t_ns_ = 0;
  GateCounters counters_{};
};

}  // namespace acs::task
