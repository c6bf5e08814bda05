// SPDX-License-Identifier: Apache-2.0
#include "acs/task/in_memory_bus.hpp"

namespace acs::task {

void InMemoryBus::reset() noexcept {
  samples_.clear();
  commands_.clear();
  torques_.clear();
  events_.clear();
  event_sequence_ = 0;
  event_overflows_ = 0;
  health_ = ControllerHealthMsg{};
  health_new_ = false;
  health_written_ = 0;
  overflows_ = 0;
  for (WriterEntry& w : writers_) {
    w = WriterEntry{};
  }
  fail_writes_ = false;
  torque_readers_ = 1;
}

void InMemoryBus::note_writer(WriterId id, bool sample_writer) noexcept {
  WriterEntry* free_entry = nullptr;
  for (WriterEntry& w : writers_) {
    if (w.id == id && id != 0) {
      w.alive = true;
      w.writes_samples = w.writes_samples || sample_writer;
      return;
    }
    if (free_entry == nullptr && (w.id == 0 || !w.alive)) {
      free_entry = &w;
    }
  }
  if (free_entry != nullptr) {  // full of live writers: it still works, only unlisted
    *free_entry = WriterEntry{id, true, sample_writer};
  }
}

bool InMemoryBus::push_sample(const SensorSampleMsg& s, WriterId writer,
                              std::int64_t source_time_ns) noexcept {
  note_writer(writer, true);
  ReceivedSample r;
  r.msg = s;
  r.writer = writer;
  r.source_time_ns = source_time_ns;
  if (!samples_.push(r)) {
    ++overflows_;
    return false;
  }
  return true;
}

bool InMemoryBus::push_command(const ModeCommandMsg& c, WriterId writer,
                               std::int64_t source_time_ns) noexcept {
  note_writer(writer, false);
  ReceivedCommand r;
  r.msg = c;
  r.writer = writer;
  r.source_time_ns = source_time_ns;
  if (!commands_.push(r)) {
    ++overflows_;
    return false;
  }
  return true;
}

void InMemoryBus::disconnect_writer(WriterId id) noexcept {
  for (WriterEntry& w : writers_) {
    if (w.id == id) {
      w.alive = false;
    }
  }
}

int InMemoryBus::take_torques(TorqueCommandMsg* out, std::uint32_t max) noexcept {
  int n = 0;
  while (static_cast<std::uint32_t>(n) < max && torques_.pop(out[n])) {
    ++n;
  }
  return n;
}

bool InMemoryBus::take_health(ControllerHealthMsg& out) noexcept {
  if (!health_new_) {
    return false;
  }
  out = health_;
  health_new_ = false;
  return true;
}

int InMemoryBus::take_samples(ReceivedSample* out, std::uint32_t max) noexcept {
  int n = 0;
  while (static_cast<std::uint32_t>(n) < max && samples_.pop(out[n])) {
    out[n].reception_time_ns = wall_ns_;
    ++n;
  }
  return n;
}

int InMemoryBus::take_commands(ReceivedCommand* out, std::uint32_t max) noexcept {
  int n = 0;
  while (static_cast<std::uint32_t>(n) < max && commands_.pop(out[n])) {
    out[n].reception_time_ns = wall_ns_;
    ++n;
  }
  return n;
}

bool InMemoryBus::write_torque(const TorqueCommandMsg& cmd) noexcept {
  if (fail_writes_) {
    return false;
  }
  if (!torques_.push(cmd)) {
    ++overflows_;
  }
  return true;
}

bool InMemoryBus::write_health(const ControllerHealthMsg& h) noexcept {
  if (fail_writes_) {
    return false;
  }
  health_ = h;
  health_new_ = true;
  ++health_written_;
  return true;
}

bool InMemoryBus::write_event(const EventMsg& e) noexcept {
  if (fail_writes_) {
    return false;
  }
  EventMsg numbered = e;
  numbered.sequence = ++event_sequence_;
  if (!events_.push(numbered)) {
    ++event_overflows_;  // the oldest unread event was pushed out
    return false;
  }
  return true;
}

int InMemoryBus::take_events(EventMsg* out, std::uint32_t max) noexcept {
  int n = 0;
  while (static_cast<std::uint32_t>(n) < max && events_.pop(out[n])) {
    ++n;
  }
  return n;
}

bool InMemoryBus::wait_for_data(std::int64_t /*timeout_ns*/) noexcept {
  return samples_.size() > 0 || commands_.size() > 0;  // nothing to wait for in memory
}

bool InMemoryBus::writer_alive(WriterId id) noexcept {
  for (const WriterEntry& w : writers_) {
    if (w.id == id) {
      return w.alive;
    }
  }
  return false;
}

std::uint32_t InMemoryBus::sample_writers_alive() noexcept {
  std::uint32_t n = 0;
  for (const WriterEntry& w : writers_) {
    n += (w.alive && w.writes_samples) ? 1U : 0U;
  }
  return n;
}

}  // namespace acs::task
