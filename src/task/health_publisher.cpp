// SPDX-License-Identifier: Apache-2.0
#include "acs/task/health_publisher.hpp"

#include "acs/task/idl_convert.hpp"
#include "acs/task/log.hpp"

namespace acs::task {

bool HealthPublisher::start(DdsIo& io) noexcept {
  stop();
  io_ = &io;
  stop_requested_ = false;
  have_pending_ = false;
  event_head_ = event_count_ = 0;
  event_sequence_ = 0;
  dropped_unreported_ = 0;
  running_ = pthread_create(&thread_, nullptr, &HealthPublisher::thread_main, this) == 0;
  return running_;
}

void HealthPublisher::stop() noexcept {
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

void HealthPublisher::submit(const acs_msg_ControllerHealth& h) noexcept {
  pthread_mutex_lock(&mutex_);
  if (have_pending_) {
    ++replaced_;
  }
  pending_ = h;
  have_pending_ = true;
  pthread_cond_signal(&cond_);
  pthread_mutex_unlock(&mutex_);
}

bool HealthPublisher::submit_event(const EventMsg& e) noexcept {
  pthread_mutex_lock(&mutex_);
  const bool queued = event_count_ < kEventQueue;
  if (queued) {
    EventMsg& slot = events_[(event_head_ + event_count_) % kEventQueue];
    slot = e;
    slot.sequence = ++event_sequence_;
    ++event_count_;
  } else {
    ++event_sequence_;  // the number is used up: a reader sees the gap
    ++dropped_unreported_;
  }
  pthread_cond_signal(&cond_);
  pthread_mutex_unlock(&mutex_);
  return queued;
}

void* HealthPublisher::thread_main(void* self) noexcept {
  static_cast<HealthPublisher*>(self)->run();
  return nullptr;
}

void HealthPublisher::run() noexcept {
  acs_msg_ControllerHealth out{};
  EventMsg ev{};
  pthread_mutex_lock(&mutex_);
  while (true) {
    while (!have_pending_ && event_count_ == 0 && dropped_unreported_ == 0 && !stop_requested_) {
      pthread_cond_wait(&cond_, &mutex_);
    }
    // Events first, in order (a health that follows an event reflects it).
    if (event_count_ > 0 || dropped_unreported_ > 0) {
      if (event_count_ > 0) {
        ev = events_[event_head_];
        event_head_ = (event_head_ + 1) % kEventQueue;
        --event_count_;
      } else {
        ev = EventMsg{};
        ev.code = EventCode::kEventsDropped;
        ev.severity = severity_of(ev.code);
        ev.a[0] = static_cast<std::int64_t>(dropped_unreported_);
        ev.wall_ns = dds_time();
        ev.sequence = ++event_sequence_;
        dropped_unreported_ = 0;
      }
      pthread_mutex_unlock(&mutex_);
      (void)io_->write_event(to_idl(ev));  // a failed write is still logged below
      log_event(ev);
      pthread_mutex_lock(&mutex_);
      continue;
    }
    if (have_pending_) {
      out = pending_;
      have_pending_ = false;
      pthread_mutex_unlock(&mutex_);
      if (io_->write_health(out)) {
        ++published_;
      }
      pthread_mutex_lock(&mutex_);
      continue;
    }
    if (stop_requested_) {
      break;
    }
  }
  pthread_mutex_unlock(&mutex_);
}

}  // namespace acs::task
