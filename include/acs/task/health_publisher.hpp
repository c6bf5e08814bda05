// Publishes ControllerHealth from a thread of its own, so that the control thread never
// waits on, or allocates in, the telemetry path: Cyclone's serializer grows its buffer
// (realloc) for samples larger than 128 bytes, and ControllerHealth is one. The control
// thread hands over a copy under a mutex (no allocation) and signals; the telemetry thread
// (created at init) writes it. Only the newest snapshot matters: an unsent one is replaced.
#pragma once

#include <pthread.h>

#include <cstdint>

#include "acs/task/dds_io.hpp"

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
  // Hands a snapshot over (control thread; never blocks for long, never allocates).
  void submit(const acs_msg_ControllerHealth& h) noexcept;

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
  std::uint64_t published_ = 0;
  std::uint64_t replaced_ = 0;
};

}  // namespace acs::task
