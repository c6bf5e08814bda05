// SPDX-License-Identifier: Apache-2.0
// Per-writer accounting of sensor samples and mode commands, before the controller sees them.
// Pure logic, no I/O and no clock of its own: the executive passes the reception time in.
//
// Sensor samples (SampleGate)
//   - Each writer has its own stream: its sequence must increase (a repeat is a duplicate,
//     a lower one out of order, a gap counted as missing) and so must its sample time.
//   - The stream advances only when the executive commits a sample, i.e. one that also
//     passed the clock checks and the controller's validation: a sample with a huge sequence
//     or time and bad data moves nothing.
//   - One writer is active. The first writer whose sample is committed becomes active; the
//     samples of other writers are refused and counted while the active one is alive and has
//     had a sample committed within the resynchronization window. A writer that has gone
//     (the bus says so) or fallen silent for the window yields: the next writer with a valid
//     sample takes over (a writer switch: its stream starts fresh).
//   - A restart of the same writer's stream is explicit (kSensorStreamRestart on a sample
//     whose data pass validation), never "sequence 1" alone.
//   - A forward jump of the sequence (more than 10^6) or of the time (more than a day) is a
//     glitch, refused, not a gap: one corrupt counter or clock costs one sample.
//   - Resynchronization: a writer whose samples have all been refused by its stream rules
//     (duplicate, out of order, time not increasing, jump) for the resync window gets its stream
//     restarted at its next valid sample. No single sample and no sequence of samples can
//     make the gate refuse a well-behaved writer for longer than the window.
//
// Mode commands (CommandGate): replay protection per writer. A new writer starts fresh; a
// counter not above its writer's last one is a repeat and refused; no counter of one writer
// affects another. Slots of the least recently heard writers are reused when full.
#pragma once

#include <cstdint>

#include "acs/task/bus.hpp"

namespace acs::task {

enum class SampleVerdict : std::uint8_t {
  kAccept = 0,          // in order (or a stream start): may be committed
  kDuplicate,           // same sequence as the last committed one
  kOutOfOrder,          // sequence lower than the last committed one
  kTimeNotIncreasing,   // sequence higher but sample time not
  kOtherWriter,         // not the active writer, and the active one holds its role
  kJump,                // sequence or time far ahead of the last committed one: a glitch
};

// Why a stream starts again at an admitted sample (none for an ordinary in-order sample).
enum class StreamStart : std::uint8_t {
  kNone = 0,
  kFirst,               // the first writer ever
  kSwitch,              // another writer took over
  kRestart,             // explicit kSensorStreamRestart
  kResync,              // the resync window of refusals passed
};

struct Admission {
  SampleVerdict verdict = SampleVerdict::kAccept;
  StreamStart start = StreamStart::kNone;
  std::uint8_t slot = 0;        // the writer's slot (valid for kAccept)
  bool first_contact = false;   // this writer had not been seen before
};

class SampleGate {
 public:
  static constexpr std::uint8_t kMaxWriters = 8;

  // resync_window_ns > 0.
  void configure(std::int64_t resync_window_ns) noexcept;
  void reset() noexcept;

  // Classifies a sample from `writer` received at now_ns; changes no stream (only the
  // writer table and the refusal timers). `active_alive` says whether the bus still has the
  // active writer (asked only when it matters: pass the bus's answer through the callback).
  template <typename AliveFn>
  Admission admit(WriterId writer, std::uint64_t sequence, std::int64_t t_ns, bool restart_flag,
                  std::int64_t now_ns, AliveFn&& active_alive) noexcept;
  // The sample was refused after admission (clock checks or bad data): the stream does not
  // advance, but its sequence is remembered so that it does not count as missing.
  void note_refused_in_order(const Admission& a, std::uint64_t sequence) noexcept;
  // A forward jump of the sequence by more than kMaxGap, or of the sample time by more
  // than kMaxTimeJumpNs, over the last committed sample is no gap but a glitch (a corrupt
  // counter or clock): refused (kJump) like an out-of-order sample, so that one such sample
  // costs one sample, not the resync window. A writer that really jumped is resynchronized.
  static constexpr std::uint64_t kMaxGap = 1'000'000;
  static constexpr std::int64_t kMaxTimeJumpNs = 86'400'000'000'000;  // one day
  // The admitted sample was used: its writer becomes active and its stream advances.
  // Returns the sequence numbers skipped since the last committed (or seen) sample.
  std::uint64_t commit(const Admission& a, std::uint64_t sequence, std::int64_t t_ns,
                       std::int64_t now_ns) noexcept;

  bool has_active() const noexcept { return active_ >= 0; }
  // The bus says the active writer has gone: the next writer with a valid sample takes over
  // without waiting for the window (also done by admit() when another writer competes).
  void mark_active_gone() noexcept { active_gone_ = active_ >= 0; }
  bool active_gone() const noexcept { return active_gone_; }
  WriterId active_writer() const noexcept;
  std::uint64_t writers_seen() const noexcept { return writers_seen_; }

 private:
  struct Stream {
    WriterId writer = 0;
    bool used = false;
    bool have_last = false;            // a committed sample exists
    std::uint64_t last_sequence = 0;   // of the last committed sample
    std::int64_t last_t_ns = 0;
    std::uint64_t highest_seen = 0;    // highest in-order sequence seen (committed or not)
    std::int64_t last_commit_ns = 0;   // reception time of the last committed sample
    std::int64_t last_heard_ns = 0;
    bool refusing = false;             // every sample refused by the stream rules since...
    std::int64_t refusing_since_ns = 0;
  };

  int find_or_add(WriterId writer, std::int64_t now_ns, bool& first_contact) noexcept;

  Stream streams_[kMaxWriters] = {};
  int active_ = -1;
  bool active_gone_ = false;
  std::int64_t window_ns_ = 1'000'000'000;
  std::uint64_t writers_seen_ = 0;
};

enum class CommandVerdict : std::uint8_t { kFresh = 0, kRepeat };

class CommandGate {
 public:
  static constexpr std::uint8_t kMaxWriters = 8;
  void reset() noexcept { *this = CommandGate{}; }
  // Records the command if fresh (a new writer, or a counter above its writer's last).
  CommandVerdict check(WriterId writer, std::uint64_t counter, std::int64_t now_ns) noexcept;
  std::uint64_t writers_seen() const noexcept { return writers_seen_; }

 private:
  struct Slot {
    WriterId writer = 0;
    bool used = false;
    std::uint64_t last_counter = 0;
    std::int64_t last_heard_ns = 0;
  };
  Slot slots_[kMaxWriters] = {};
  std::uint64_t writers_seen_ = 0;
};

// ---------------------------------------------------------------------------------------------

template <typename AliveFn>
Admission SampleGate::admit(WriterId writer, std::uint64_t sequence, std::int64_t t_ns,
                            bool restart_flag, std::int64_t now_ns,
                            AliveFn&& active_alive) noexcept {
  Admission a;
  const int slot = find_or_add(writer, now_ns, a.first_contact);
  a.slot = static_cast<std::uint8_t>(slot);
  Stream& s = streams_[slot];
  s.last_heard_ns = now_ns;
  if (active_ >= 0 && slot != active_) {
    const Stream& act = streams_[active_];
    const bool silent = active_gone_ || now_ns - act.last_commit_ns > window_ns_;
    if (!silent && active_alive(act.writer)) {
      a.verdict = SampleVerdict::kOtherWriter;
      return a;
    }
    a.start = StreamStart::kSwitch;  // the active writer has gone or fallen silent
    return a;
  }
  if (active_ < 0 && !s.have_last) {
    a.start = StreamStart::kFirst;
    return a;
  }
  if (restart_flag) {
    a.start = StreamStart::kRestart;
    return a;
  }
  SampleVerdict v = SampleVerdict::kAccept;
  if (sequence == s.last_sequence) {
    v = SampleVerdict::kDuplicate;
  } else if (sequence < s.last_sequence) {
    v = SampleVerdict::kOutOfOrder;
  } else if (t_ns <= s.last_t_ns) {
    v = SampleVerdict::kTimeNotIncreasing;
  } else if (sequence - s.last_sequence > kMaxGap ||
             static_cast<std::uint64_t>(t_ns) - static_cast<std::uint64_t>(s.last_t_ns) >
                 static_cast<std::uint64_t>(kMaxTimeJumpNs)) {
    v = SampleVerdict::kJump;  // both differences are positive here: no overflow
  }
  if (v == SampleVerdict::kAccept) {
    s.refusing = false;
    return a;
  }
  if (!s.refusing) {
    s.refusing = true;
    s.refusing_since_ns = now_ns;
  } else if (now_ns - s.refusing_since_ns >= window_ns_) {
    a.start = StreamStart::kResync;
    return a;
  }
  a.verdict = v;
  return a;
}

}  // namespace acs::task
