#include "task/sample_gate.hpp"

namespace acs::task {

SampleVerdict SampleGate::check(std::uint64_t sequence, std::int64_t t_ns) noexcept {
  if (have_last_) {
    if (sequence == last_sequence_) {
      ++counters_.duplicates;
      return SampleVerdict::kDuplicate;
    }
    if (sequence < last_sequence_) {
      ++counters_.out_of_order;
      return SampleVerdict::kOutOfOrder;
    }
    if (t_ns <= last_t_ns_) {
      ++counters_.out_of_order;
      return SampleVerdict::kTimeNotIncreasing;
    }
    counters_.missing += sequence - last_sequence_ - 1;
  }
  have_last_ = true;
  last_sequence_ = sequence;
  last_t_ns_ = t_ns;
  ++counters_.accepted;
  return SampleVerdict::kAccept;
}

}  // namespace acs::task
