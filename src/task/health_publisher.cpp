#include "acs/task/health_publisher.hpp"

namespace acs::task {

bool HealthPublisher::start(DdsIo& io) noexcept {
  stop();
  io_ = &io;
  stop_requested_ = false;
  have_pending_ = false;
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

void* HealthPublisher::thread_main(void* self) noexcept {
  static_cast<HealthPublisher*>(self)->run();
  return nullptr;
}

void HealthPublisher::run() noexcept {
  acs_msg_ControllerHealth out{};
  pthread_mutex_lock(&mutex_);
  while (true) {
    while (!have_pending_ && !stop_requested_) {
      pthread_cond_wait(&cond_, &mutex_);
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
