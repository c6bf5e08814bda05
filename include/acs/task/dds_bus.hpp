// SPDX-License-Identifier: Apache-2.0
// The bus seam over Cyclone DDS (the controller role of DdsIo): what acs_task runs on.
// Takes convert the IDL types to the bus messages (idl_convert) and give each sample its
// writer (publication handle), source timestamp and reception time. Health snapshots go to
// the telemetry thread (HealthPublisher), so the control thread never waits on, or
// allocates in, the serializer.
//
// No heap on the control thread, middleware included (docs/allocations.md): Cyclone 0.10.2
// recycles what a write needs (a serdata, a writer-history node, an xmsg) and what a take
// frees (the sample's serdata) through free lists of per-thread magazines, and a thread whose
// magazine runs dry while the shared list is empty mallocs. Which thread empties a magazine
// and which refills it depends on Cyclone's threads (the receive thread frees the
// writer-history nodes the peer's ACKNACK releases; a contended lock moves a thread to
// another magazine), so the control thread keeps out of those lists altogether:
//  - torques are written by the output thread (created at init, at the control thread's
//    scheduling policy and priority from the first torque on): the control thread queues a
//    copy (fixed FIFO, mutex, condition variable: no allocation) and goes on;
//  - samples and commands are taken by reference (DdsIo::Refs): the control thread
//    deserializes them into its fixed buffers and hands the serdatas to the output thread,
//    which releases them (and so recycles them for its own writes);
//  - a writer-pin verdict still pending (secure profile, first contact) is resolved on the
//    output thread too (the lookup allocates).
#pragma once

#include <pthread.h>

#include <atomic>
#include <cstdint>

#include "acs/task/bus.hpp"
#include "acs/task/dds_io.hpp"
#include "acs/task/health_publisher.hpp"
#include "acs/task/lateness_histogram.hpp"

namespace acs::task {

// Where the task's part of a round trip goes (acs_task --stage-timing; off by default, then no
// clock is read for it). Wall clock (dds_time(), the clock of Cyclone's source timestamps), so
// that the first stage spans the two processes on one host. Fixed histograms, no heap.
struct StageTimes {
  LatenessHistogram sample_delivery;  // sample's source timestamp (in the writer's dds_write) → taken here
  LatenessHistogram control;          // sample taken → its torque queued (validation, step)
  LatenessHistogram handoff;          // torque queued → the output thread calls dds_write
  LatenessHistogram torque_write;     // dds_write of the torque, on the output thread
};

// The thread that writes torques and releases taken serdatas for the control thread.
class OutputThread {
 public:
  static constexpr std::uint32_t kTorqueQueue = 64;    // torques not yet written
  static constexpr std::uint32_t kReleaseQueue = 256;  // serdatas not yet released

  OutputThread() = default;
  OutputThread(const OutputThread&) = delete;
  OutputThread& operator=(const OutputThread&) = delete;
  ~OutputThread() { stop(); }

  // Starts the thread (init time). false if it could not be created.
  bool start(DdsIo& io) noexcept;
  // Stops and joins it after it has written and released everything queued.
  void stop() noexcept;

  // Control thread. Queues a torque; false if the queue is full (the torque is lost) or if
  // a write queued earlier failed on the output thread (each failure is reported once, by
  // the next call; this torque is queued all the same).
  bool submit(const acs_msg_TorqueCommand& cmd) noexcept;
  // Control thread. Hands the serdatas of a take by reference over (refs is emptied); if
  // the release queue is full they are released here (counted: fallback_releases()).
  void release(DdsIo::Refs& refs) noexcept;
  // Control thread. Wakes the thread to resolve a pending writer-pin verdict.
  void kick() noexcept;

  // Init time, before the first torque: time hand-off and write into `stages` (which must
  // outlive the thread); read it only after stop().
  void time_stages(StageTimes* stages) noexcept { stages_ = stages; }

  std::uint64_t written() const noexcept { return written_.load(); }
  std::uint64_t failed() const noexcept { return failed_.load(); }
  std::uint64_t fallback_releases() const noexcept { return fallback_releases_.load(); }

 private:
  static void* thread_main(void* self) noexcept;
  void run() noexcept;
  void follow_caller_priority() noexcept;

  DdsIo* io_ = nullptr;
  pthread_t thread_{};
  bool running_ = false;
  bool priority_set_ = false;  // control thread only
  pthread_mutex_t mutex_ = PTHREAD_MUTEX_INITIALIZER;
  pthread_cond_t cond_ = PTHREAD_COND_INITIALIZER;
  // Under mutex_.
  acs_msg_TorqueCommand torques_[kTorqueQueue] = {};
  std::int64_t queued_ns_[kTorqueQueue] = {};  // wall clock at submit (stage timing only)
  StageTimes* stages_ = nullptr;
  std::uint32_t torque_head_ = 0;
  std::uint32_t torque_count_ = 0;
  ddsi_serdata* releases_[kReleaseQueue] = {};
  std::uint32_t release_count_ = 0;
  bool kicked_ = false;
  bool stop_requested_ = false;
  // Counters.
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> failed_{0};
  std::atomic<std::uint64_t> fallback_releases_{0};
  std::uint64_t failures_reported_ = 0;  // control thread only
};

class DdsBus final : public Bus {
 public:
  // io must be open in the controller role. Starts the output and telemetry threads (init
  // time).
  bool start(DdsIo& io) noexcept;
  // Stops the output thread after it has written what is queued, then the telemetry thread
  // after it has written what is pending.
  void stop() noexcept {
    output_.stop();
    health_pub_.stop();
  }

  int take_samples(ReceivedSample* out, std::uint32_t max) noexcept override;
  int take_commands(ReceivedCommand* out, std::uint32_t max) noexcept override;
  bool write_torque(const TorqueCommandMsg& cmd) noexcept override;
  bool write_health(const ControllerHealthMsg& h) noexcept override;
  // Queued to the telemetry thread (thread-safe), which publishes it and logs it on stderr.
  bool write_event(const EventMsg& e) noexcept override;
  bool wait_for_data(std::int64_t timeout_ns) noexcept override;
  bool writer_alive(WriterId w) noexcept override;
  std::int64_t wall_time_ns() noexcept override;
  std::uint32_t sample_writers_alive() noexcept override;
  std::uint64_t refused_by_pin() noexcept override;
  std::uint32_t torque_readers_matched() noexcept override;

  const OutputThread& output() const noexcept { return output_; }
  // Init time: time the task's stages of the round trip (StageTimes); read after stop().
  void enable_stage_timing() noexcept {
    timing_ = true;
    output_.time_stages(&stages_);
  }
  const StageTimes* stage_times() const noexcept { return timing_ ? &stages_ : nullptr; }

 private:
  StageTimes stages_{};
  bool timing_ = false;
  std::int64_t last_reception_ns_ = 0;  // stage timing: the newest sample taken
  DdsIo* io_ = nullptr;
  OutputThread output_{};
  HealthPublisher health_pub_{};
  acs_msg_SensorSample samples_[Bus::kMaxTake] = {};
  acs_msg_ModeCommand commands_[Bus::kMaxTake] = {};
  DdsIo::TakeInfo info_[Bus::kMaxTake] = {};
  DdsIo::Refs refs_{};
};

}  // namespace acs::task
