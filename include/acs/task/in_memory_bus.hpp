// SPDX-License-Identifier: Apache-2.0
// The bus seam in fixed-size memory (no heap, no threads, no clock of its own): the
// controller's side is acs::task::Bus; the other side (the simulator's in-process port, the
// unit tests, the fuzzers) pushes samples and commands with the writer identity and source
// time of its choice, and takes the torques and health snapshots the executive wrote.
// Each queue keeps the newest kCapacity entries (like a KEEP_LAST history); what an
// overflow pushed out is counted, never silently lost.
#pragma once

#include <cstdint>

#include "acs/task/bus.hpp"

namespace acs::task {

template <typename T, std::uint32_t N>
class FixedQueue {
 public:
  // Appends; when full the oldest entry is dropped and false returned.
  bool push(const T& v) noexcept {
    bool kept_all = true;
    if (size_ == N) {
      head_ = (head_ + 1) % N;
      --size_;
      kept_all = false;
    }
    items_[(head_ + size_) % N] = v;
    ++size_;
    return kept_all;
  }
  bool pop(T& out) noexcept {
    if (size_ == 0) {
      return false;
    }
    out = items_[head_];
    head_ = (head_ + 1) % N;
    --size_;
    return true;
  }
  std::uint32_t size() const noexcept { return size_; }
  void clear() noexcept { head_ = size_ = 0; }

 private:
  T items_[N] = {};
  std::uint32_t head_ = 0;
  std::uint32_t size_ = 0;
};

class InMemoryBus final : public Bus {
 public:
  static constexpr std::uint32_t kCapacity = 64;
  static constexpr std::uint32_t kMaxWriters = 16;

  // --- the other side -------------------------------------------------------------------
  // The bus's wall clock: reception times are read from it at each take.
  void set_wall_time_ns(std::int64_t t) noexcept { wall_ns_ = t; }
  // A writer is alive from its first push until disconnect_writer (a process that ended).
  bool push_sample(const SensorSampleMsg& s, WriterId writer, std::int64_t source_time_ns) noexcept;
  bool push_command(const ModeCommandMsg& c, WriterId writer, std::int64_t source_time_ns) noexcept;
  void disconnect_writer(WriterId writer) noexcept;
  // Torques written by the executive, oldest first.
  int take_torques(TorqueCommandMsg* out, std::uint32_t max) noexcept;
  // The newest health snapshot; false if none was written since the last call.
  bool take_health(ControllerHealthMsg& out) noexcept;
  const ControllerHealthMsg& latest_health() const noexcept { return health_; }
  std::uint64_t health_written() const noexcept { return health_written_; }
  // Events written by the executive, oldest first (numbered 1, 2, ... by this bus; the
  // newest kCapacity are kept, the oldest unread pushed out and counted in event_overflows()).
  int take_events(EventMsg* out, std::uint32_t max) noexcept;
  std::uint64_t events_written() const noexcept { return event_sequence_; }
  std::uint64_t event_overflows() const noexcept { return event_overflows_; }
  std::uint64_t overflows() const noexcept { return overflows_; }
  std::uint32_t pending_samples() const noexcept { return samples_.size(); }
  void set_write_failures(bool fail) noexcept { fail_writes_ = fail; }
  // Readers the torque stream reports (default 1: the test or the in-process simulator).
  void set_torque_readers(std::uint32_t n) noexcept { torque_readers_ = n; }
  void reset() noexcept;

  // --- acs::task::Bus (the executive's side) --------------------------------------------
  int take_samples(ReceivedSample* out, std::uint32_t max) noexcept override;
  int take_commands(ReceivedCommand* out, std::uint32_t max) noexcept override;
  bool write_torque(const TorqueCommandMsg& cmd) noexcept override;
  bool write_health(const ControllerHealthMsg& h) noexcept override;
  // Single-threaded, as the rest of this bus (the in-process runs have no watchdog thread).
  bool write_event(const EventMsg& e) noexcept override;
  bool wait_for_data(std::int64_t timeout_ns) noexcept override;
  bool writer_alive(WriterId w) noexcept override;
  std::int64_t wall_time_ns() noexcept override { return wall_ns_; }
  std::uint32_t sample_writers_alive() noexcept override;
  std::uint32_t torque_readers_matched() noexcept override { return torque_readers_; }

 private:
  void note_writer(WriterId w, bool sample_writer) noexcept;

  struct WriterEntry {
    WriterId id = 0;
    bool alive = false;
    bool writes_samples = false;
  };
  FixedQueue<ReceivedSample, kCapacity> samples_{};
  FixedQueue<ReceivedCommand, kCapacity> commands_{};
  FixedQueue<TorqueCommandMsg, kCapacity> torques_{};
  FixedQueue<EventMsg, kCapacity> events_{};
  std::uint64_t event_sequence_ = 0;
  std::uint64_t event_overflows_ = 0;
  ControllerHealthMsg health_{};
  bool health_new_ = false;
  std::uint64_t health_written_ = 0;
  std::uint64_t overflows_ = 0;
  WriterEntry writers_[kMaxWriters] = {};
  std::int64_t wall_ns_ = 0;
  bool fail_writes_ = false;
  std::uint32_t torque_readers_ = 1;
};

}  // namespace acs::task
