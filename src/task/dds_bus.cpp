// SPDX-License-Identifier: Apache-2.0
#include "acs/task/dds_bus.hpp"

#include <sched.h>

#include <algorithm>

#include "acs/task/idl_convert.hpp"

namespace acs::task {

bool OutputThread::start(DdsIo& io) noexcept {
  stop();
  io_ = &io;
  stop_requested_ = false;
  kicked_ = false;
  torque_head_ = torque_count_ = release_count_ = 0;
  priority_set_ = false;
  running_ = pthread_create(&thread_, nullptr, &OutputThread::thread_main, this) == 0;
  return running_;
}

void OutputThread::stop() noexcept {
  if (!running_) {
    return;
  }
  pthread_mutex_lock(&mutex_);
  stop_requested_ = true;
  pthread_cond_signal(&cond_);
  pthread_mutex_unlock(&mutex_);
  pthread_join(thread_, nullptr);
  running_ = false;
}

// The output thread answers for the control thread: it runs at the control thread's policy
// and priority (acs_task sets them after init, before the loop), taken once, at the first
// torque. No allocation (two system calls); a refusal leaves the output thread as it is.
void OutputThread::follow_caller_priority() noexcept {
  priority_set_ = true;
  int policy = 0;
  sched_param sp{};
  if (pthread_getschedparam(pthread_self(), &policy, &sp) == 0 && policy != SCHED_OTHER) {
    (void)pthread_setschedparam(thread_, policy, &sp);
  }
}

bool OutputThread::submit(const acs_msg_TorqueCommand& cmd) noexcept {
  if (!running_) {
    return false;
  }
  if (!priority_set_) {
    follow_caller_priority();
  }
  pthread_mutex_lock(&mutex_);
  const bool queued = torque_count_ < kTorqueQueue;
  if (queued) {
    const std::uint32_t slot = (torque_head_ + torque_count_) % kTorqueQueue;
    torques_[slot] = cmd;
    queued_ns_[slot] = stages_ != nullptr ? dds_time() : 0;
    ++torque_count_;
    pthread_cond_signal(&cond_);
  }
  pthread_mutex_unlock(&mutex_);
  const std::uint64_t failed = failed_.load(std::memory_order_relaxed);
  if (failures_reported_ < failed) {
    ++failures_reported_;  // an earlier write failed: counted now
    return false;
  }
  return queued;
}

void OutputThread::release(DdsIo::Refs& refs) noexcept {
  if (refs.n == 0) {
    return;
  }
  bool handed = false;
  if (running_) {
    pthread_mutex_lock(&mutex_);
    if (release_count_ + refs.n <= kReleaseQueue) {
      for (std::uint32_t i = 0; i < refs.n; ++i) {
        releases_[release_count_++] = refs.d[i];
        refs.d[i] = nullptr;
      }
      refs.n = 0;
      handed = true;
      // Normally released after the torque this take leads to; wake the thread early only
      // when the queue fills up (a run of cycles without a torque).
      if (release_count_ >= kReleaseQueue / 2) {
        pthread_cond_signal(&cond_);
      }
    }
    pthread_mutex_unlock(&mutex_);
  }
  if (!handed) {
    fallback_releases_.fetch_add(refs.n, std::memory_order_relaxed);
    DdsIo::release(refs);  // the output thread is stuck or gone: release here
  }
}

void OutputThread::kick() noexcept {
  if (!running_) {
    return;
  }
  pthread_mutex_lock(&mutex_);
  kicked_ = true;
  pthread_cond_signal(&cond_);
  pthread_mutex_unlock(&mutex_);
}

void* OutputThread::thread_main(void* self) noexcept {
  static_cast<OutputThread*>(self)->run();
  return nullptr;
}

void OutputThread::run() noexcept {
  acs_msg_TorqueCommand torques[kTorqueQueue];
  std::int64_t queued_ns[kTorqueQueue];
  DdsIo::Refs batch{};
  pthread_mutex_lock(&mutex_);
  while (true) {
    while (torque_count_ == 0 && release_count_ == 0 && !kicked_ && !stop_requested_) {
      pthread_cond_wait(&cond_, &mutex_);
    }
    const bool stopping = stop_requested_;
    const std::uint32_t nt = torque_count_;
    for (std::uint32_t i = 0; i < nt; ++i) {
      torques[i] = torques_[(torque_head_ + i) % kTorqueQueue];
      queued_ns[i] = queued_ns_[(torque_head_ + i) % kTorqueQueue];
    }
    torque_head_ = (torque_head_ + nt) % kTorqueQueue;
    torque_count_ = 0;
    const bool kicked = kicked_;
    kicked_ = false;
    pthread_mutex_unlock(&mutex_);
    // The torques first (the peer is waiting for them), in order.
    for (std::uint32_t i = 0; i < nt; ++i) {
      const std::int64_t t_write = stages_ != nullptr ? dds_time() : 0;
      const bool ok = io_->write_torque(torques[i]);
      if (stages_ != nullptr) {
        stages_->handoff.add(t_write - queued_ns[i]);
        stages_->torque_write.add(dds_time() - t_write);
      }
      if (ok) {
        written_.fetch_add(1, std::memory_order_relaxed);
      } else {
        failed_.fetch_add(1, std::memory_order_relaxed);
      }
    }
    if (kicked || io_->pins_pending()) {
      io_->resolve_pins();
    }
    // Then the serdatas, a batch at a time.
    pthread_mutex_lock(&mutex_);
    while (release_count_ > 0) {
      const std::uint32_t nr = std::min(release_count_, DdsIo::kMaxTake);
      release_count_ -= nr;
      for (std::uint32_t i = 0; i < nr; ++i) {
        batch.d[i] = releases_[release_count_ + i];
      }
      batch.n = nr;
      pthread_mutex_unlock(&mutex_);
      DdsIo::release(batch);
      pthread_mutex_lock(&mutex_);
    }
    if (stopping && torque_count_ == 0) {
      break;
    }
  }
  pthread_mutex_unlock(&mutex_);
}

bool DdsBus::start(DdsIo& io) noexcept {
  io_ = &io;
  // Both threads are created here, at init.
  return output_.start(io) && health_pub_.start(io);
}

int DdsBus::take_samples(ReceivedSample* out, std::uint32_t max) noexcept {
  const std::uint32_t m = max < Bus::kMaxTake ? max : Bus::kMaxTake;
  const int n = io_->take_samples(samples_, m, info_, &refs_);
  output_.release(refs_);  // the serdatas go back to Cyclone on the output thread
  if (io_->pins_pending()) {
    output_.kick();
  }
  for (int i = 0; i < n; ++i) {
    out[i].msg = from_idl(samples_[i]);
    out[i].writer = info_[i].writer;
    out[i].source_time_ns = info_[i].source_time_ns;
    out[i].reception_time_ns = info_[i].reception_time_ns;
    if (timing_) {
      stages_.sample_delivery.add(info_[i].reception_time_ns - info_[i].source_time_ns);
      last_reception_ns_ = info_[i].reception_time_ns;
    }
  }
  return n;
}

int DdsBus::take_commands(ReceivedCommand* out, std::uint32_t max) noexcept {
  const std::uint32_t m = max < Bus::kMaxTake ? max : Bus::kMaxTake;
  const int n = io_->take_mode_commands(commands_, m, info_, &refs_);
  output_.release(refs_);
  if (io_->pins_pending()) {
    output_.kick();
  }
  for (int i = 0; i < n; ++i) {
    out[i].msg = from_idl(commands_[i]);
    out[i].writer = info_[i].writer;
    out[i].source_time_ns = info_[i].source_time_ns;
    out[i].reception_time_ns = info_[i].reception_time_ns;
  }
  return n;
}

bool DdsBus::write_torque(const TorqueCommandMsg& cmd) noexcept {
  if (timing_ && last_reception_ns_ != 0) {
    stages_.control.add(dds_time() - last_reception_ns_);
    last_reception_ns_ = 0;  // one control stage per sample taken (a SAFE torque has none)
  }
  return output_.submit(to_idl(cmd));
}

bool DdsBus::write_health(const ControllerHealthMsg& h) noexcept {
  health_pub_.submit(to_idl(h));
  return true;
}

bool DdsBus::write_event(const EventMsg& e) noexcept { return health_pub_.submit_event(e); }

bool DdsBus::wait_for_data(std::int64_t timeout_ns) noexcept { return io_->wait_for_data(timeout_ns); }

bool DdsBus::writer_alive(WriterId w) noexcept {
  return io_->writer_matched(DdsIo::WriterKind::kSample, w);
}

std::int64_t DdsBus::wall_time_ns() noexcept { return dds_time(); }

std::uint32_t DdsBus::sample_writers_alive() noexcept { return io_->peers_alive(); }

// Counted only as far as the health writer matches as many readers too: the health that
// announces a new reader must reach it (matching is per endpoint, and either may come first).
std::uint32_t DdsBus::torque_readers_matched() noexcept {
  return std::min(io_->output_matched(), io_->health_matched());
}

// ModeCommands and SensorSamples that the secure profile's pins refused.
std::uint64_t DdsBus::refused_by_pin() noexcept {
  return io_->refused_samples() + io_->sample_refused_samples();
}

}  // namespace acs::task
