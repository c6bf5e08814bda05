// SPDX-License-Identifier: Apache-2.0
// Publishes ControllerHealth and the task's events from a thread of its own (the telemetry
// thread), so that the control thread never waits on, or allocates in, the telemetry path:
// Cyclone's serializer grows its buffer (realloc) for samples larger than 128 bytes, and
// ControllerHealth is one. The control thread hands over a copy under a mutex (no
// allocation) and signals; the telemetry thread (created at init) writes it.
//  - Health: only the newest snapshot matters; an unsent one is replaced.
//  - Events: every one matters; they wait in a fixed FIFO (kEventQueue), are numbered as
//    they enter it (1, 2, ...), published in order, and each is also written on stderr as a
//    log line at its syslog priority (acs/task/log.hpp). One that finds the FIFO full is
//    lost and counted; the thread then publishes an EVENTS_DROPPED event with the count.
//    Any thread may submit (the control thread, the service watchdog).
#pragma once

#include <pthread.h>

#include <cstdint>

#include "acs/task/dds_io.hpp"
#include "acs/task/events.hpp"

namespace acs::task {

class HealthPublisher {
 public:
  HealthPublisher() = default;
  HealthPublisher(const HealthPublisher&) = delete;
  HealthPublisher& operator=(const HealthPublisher&) = delete;
  ~HealthPublisher() { stop(); }

  // Starts the telemetry thread (init time). false if the thread could not be created.
  bool start(DdsIo& io) noexcept;
  // Stops and joins it after publishing what is pending.
  void stop() noexcept;
  static constexpr std::uint32_t kEventQueue = 64;

  // Hands a snapshot over (control thread; never blocks for long, never allocates).
  void submit(const acs_msg_ControllerHealth& h) noexcept;
  // Queues an event (numbered here; e.sequence is ignored). false: the FIFO was full, lost.
  bool submit_event(const EventMsg& e) noexcept;

  std::uint64_t published() const noexcept { return published_; }
  std::uint64_t replaced() const noexcept { return replaced_; }  // overwritten before sent

 private:
  static void* thread_main(void* self) noexcept;
  void run() noexcept;

  DdsIo* io_ = nullptr;
  pthread_t thread_{};
  bool running_ = false;
  pthread_mutex_t mutex_ = PTHREAD_MUTEX_INITIALIZER;
  pthread_cond_t cond_ = PTHREAD_COND_INITIALIZER;
  acs_msg_ControllerHealth pending_{};
  bool have_pending_ = false;
  bool stop_requested_ = false;
  EventMsg events_[kEventQueue] = {};
  std::uint32_t event_head_ = 0;
  std::uint32_t event_count_ = 0;
  std::uint64_t event_sequence_ = 0;
  std::uint64_t dropped_unreported_ = 0;  // lost since the last EVENTS_DROPPED
  // Written by the telemetry thread, read after stop() (or approximately while it runs).
  std::uint64_t published_ = 0;
  std::uint64_t replaced_ = 0;
};

}  // namespace acs::task
