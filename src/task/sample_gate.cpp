// SPDX-License-Identifier: Apache-2.0
#include "acs/task/sample_gate.hpp"

namespace acs::task {

void SampleGate::configure(std::int64_t resync_window_ns) noexcept {
  reset();
  window_ns_ = resync_window_ns > 0 ? resync_window_ns : 1;
}

void SampleGate::reset() noexcept {
  for (Stream& s : streams_) {
    s = Stream{};
  }
  active_ = -1;
  active_gone_ = false;
  writers_seen_ = 0;
}

WriterId SampleGate::active_writer() const noexcept {
  return active_ >= 0 ? streams_[active_].writer : 0;
}

int SampleGate::find_or_add(WriterId writer, std::int64_t now_ns, bool& first_contact) noexcept {
  first_contact = false;
  int free_slot = -1;
  int oldest = -1;
  for (int i = 0; i < kMaxWriters; ++i) {
    const Stream& s = streams_[i];
    if (s.used && s.writer == writer) {
      return i;
    }
    if (!s.used) {
      if (free_slot < 0) {
        free_slot = i;
      }
    } else if (i != active_ && (oldest < 0 || s.last_heard_ns < streams_[oldest].last_heard_ns)) {
      oldest = i;
    }
  }
  // A new writer: a free slot, else the least recently heard one that is not active.
  const int slot = free_slot >= 0 ? free_slot : oldest;
  streams_[slot] = Stream{};
  streams_[slot].used = true;
  streams_[slot].writer = writer;
  streams_[slot].last_heard_ns = now_ns;
  first_contact = true;
  ++writers_seen_;
  return slot;
}

void SampleGate::note_refused_in_order(const Admission& a, std::uint64_t sequence) noexcept {
  if (a.verdict != SampleVerdict::kAccept || a.start != StreamStart::kNone) {
    return;
  }
  Stream& s = streams_[a.slot];
  if (sequence > s.highest_seen) {
    s.highest_seen = sequence;
  }
}

std::uint64_t SampleGate::commit(const Admission& a, std::uint64_t sequence, std::int64_t t_ns,
                                 std::int64_t now_ns) noexcept {
  Stream& s = streams_[a.slot];
  std::uint64_t missing = 0;
  if (a.start == StreamStart::kNone && s.have_last) {
    const std::uint64_t last = s.highest_seen > s.last_sequence ? s.highest_seen : s.last_sequence;
    if (sequence > last) {
      missing = sequence - last - 1;  // <= kMaxGap: larger jumps are refused in admit()
    }
  }
  s.have_last = true;
  s.last_sequence = sequence;
  s.highest_seen = sequence;
  s.last_t_ns = t_ns;
  s.last_commit_ns = now_ns;
  s.refusing = false;
  active_ = a.slot;
  active_gone_ = false;
  return missing;
}

CommandVerdict CommandGate::check(WriterId writer, std::uint64_t counter,
                                  std::int64_t now_ns) noexcept {
  int free_slot = -1;
  int oldest = -1;
  for (int i = 0; i < kMaxWriters; ++i) {
    Slot& s = slots_[i];
    if (s.used && s.writer == writer) {
      s.last_heard_ns = now_ns;
      if (counter <= s.last_counter) {
        return CommandVerdict::kRepeat;
      }
      s.last_counter = counter;
      return CommandVerdict::kFresh;
    }
    if (!s.used) {
      if (free_slot < 0) {
        free_slot = i;
      }
    } else if (oldest < 0 || s.last_heard_ns < slots_[oldest].last_heard_ns) {
      oldest = i;
    }
  }
  Slot& s = slots_[free_slot >= 0 ? free_slot : oldest];
  s.used = true;
  s.writer = writer;
  s.last_counter = counter;
  s.last_heard_ns = now_ns;
  ++writers_seen_;
  return CommandVerdict::kFresh;
}

}  // namespace acs::task
