// SPDX-License-Identifier: Apache-2.0
#include "acs/task/service_notify.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include "acs/task/log.hpp"
#include "acs/task/parse.hpp"

namespace acs::task {

namespace {

std::int64_t monotonic_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

}  // namespace

bool ServiceNotifier::open_from_environment(char* err, std::size_t err_size) noexcept {
  close();
  watchdog_usec_ = 0;
  const char* path = std::getenv("NOTIFY_SOCKET");
  if (path == nullptr || *path == '\0') {
    return true;  // not under systemd (or not Type=notify): nothing to tell
  }
  const std::size_t len = std::strlen(path);
  if ((path[0] != '/' && path[0] != '@') || len < 2 || len >= sizeof addr_.sun_path) {
    std::snprintf(err, err_size,
                  "NOTIFY_SOCKET='%s': expected an absolute socket path or @abstract name of at "
                  "most %zu characters",
                  path, sizeof addr_.sun_path - 1);
    return false;
  }
  addr_ = sockaddr_un{};
  addr_.sun_family = AF_UNIX;
  std::memcpy(addr_.sun_path, path, len);
  if (path[0] == '@') {
    addr_.sun_path[0] = '\0';  // the abstract namespace
  }
  addr_len_ = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + len);
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    std::snprintf(err, err_size, "NOTIFY_SOCKET: socket(AF_UNIX, SOCK_DGRAM): %s", std::strerror(errno));
    return false;
  }
  // The watchdog: WATCHDOG_USEC, for this process if WATCHDOG_PID names it (or is unset).
  const char* usec = std::getenv("WATCHDOG_USEC");
  if (usec != nullptr && *usec != '\0') {
    std::uint64_t v = 0;
    if (!parse_decimal(usec, 3'600'000'000ULL, v) || v == 0) {
      std::snprintf(err, err_size, "WATCHDOG_USEC='%s': expected microseconds 1..3600000000", usec);
      close();
      return false;
    }
    const char* wpid = std::getenv("WATCHDOG_PID");
    std::uint64_t pid = 0;
    const bool ours = wpid == nullptr || *wpid == '\0' ||
                      (parse_decimal(wpid, 4'194'304ULL, pid) && pid == static_cast<std::uint64_t>(getpid()));
    watchdog_usec_ = ours ? static_cast<std::int64_t>(v) : 0;
  }
  return true;
}

bool ServiceNotifier::send(const char* state) noexcept {
  if (fd_ < 0 || state == nullptr) {
    return false;
  }
  const std::size_t n = std::strlen(state);
  ssize_t rc = 0;
  do {
    rc = ::sendto(fd_, state, n, MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&addr_), addr_len_);
  } while (rc < 0 && errno == EINTR);
  return rc == static_cast<ssize_t>(n);
}

void ServiceNotifier::close() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
  }
  fd_ = -1;
}

bool ServiceWatchdog::start(ServiceNotifier& n, const std::atomic<std::uint64_t>& passes,
                            std::int64_t interval_ns, Bus* bus) noexcept {
  stop();
  if (interval_ns <= 0) {
    return false;
  }
  notifier_ = &n;
  passes_ = &passes;
  bus_ = bus;
  interval_ns_ = interval_ns;
  stop_requested_ = false;
  pthread_condattr_t ca;
  pthread_condattr_init(&ca);
  pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
  pthread_cond_init(&cond_, &ca);
  pthread_condattr_destroy(&ca);
  running_ = pthread_create(&thread_, nullptr, &ServiceWatchdog::thread_main, this) == 0;
  if (!running_) {
    pthread_cond_destroy(&cond_);
  }
  return running_;
}

void ServiceWatchdog::stop() noexcept {
  if (!running_) {
    return;
  }
  pthread_mutex_lock(&mutex_);
  stop_requested_ = true;
  pthread_cond_signal(&cond_);
  pthread_mutex_unlock(&mutex_);
  pthread_join(thread_, nullptr);
  pthread_cond_destroy(&cond_);
  running_ = false;
}

void* ServiceWatchdog::thread_main(void* self) noexcept {
  static_cast<ServiceWatchdog*>(self)->run();
  return nullptr;
}

void ServiceWatchdog::run() noexcept {
  std::uint64_t last = passes_->load(std::memory_order_relaxed);
  std::int64_t last_advance_ns = monotonic_now_ns();
  bool stalled = false;
  std::int64_t next = last_advance_ns + interval_ns_;
  auto event = [this](EventCode code, double x0) {
    if (bus_ == nullptr) {
      return;
    }
    EventMsg e;
    e.code = code;
    e.severity = severity_of(code);
    e.wall_ns = bus_->wall_time_ns();
    e.x[0] = x0;
    (void)bus_->write_event(e);  // a full queue counts it there
  };
  pthread_mutex_lock(&mutex_);
  while (!stop_requested_) {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(next / 1'000'000'000LL);
    ts.tv_nsec = static_cast<long>(next % 1'000'000'000LL);
    const int rc = pthread_cond_timedwait(&cond_, &mutex_, &ts);
    if (stop_requested_) {
      break;
    }
    if (rc != ETIMEDOUT) {
      continue;  // spurious wake-up: wait on for the same deadline
    }
    pthread_mutex_unlock(&mutex_);
    const std::int64_t now = monotonic_now_ns();
    const std::uint64_t p = passes_->load(std::memory_order_relaxed);
    if (p != last) {
      last = p;
      if (stalled) {
        stalled = false;
        const double s = static_cast<double>(now - last_advance_ns) * 1e-9;
        log_line(Severity::kNotice, "the control loop advances again after %.3f s: watchdog pings resume", s);
        event(EventCode::kLoopResumed, s);
        notifier_->send("STATUS=running");
      }
      last_advance_ns = now;
      if (notifier_->send("WATCHDOG=1")) {
        pings_.fetch_add(1, std::memory_order_relaxed);
      }
    } else {
      withheld_.fetch_add(1, std::memory_order_relaxed);
      if (!stalled) {
        stalled = true;
        const double s = static_cast<double>(now - last_advance_ns) * 1e-9;
        log_line(Severity::kError,
                 "the control loop has not advanced for %.3f s: watchdog pings withheld "
                 "(systemd restarts the service when WatchdogSec runs out)",
                 s);
        event(EventCode::kLoopStalled, s);
        notifier_->send("STATUS=control loop stalled");
      }
    }
    // The next look one interval on; after a long delay (the machine suspended) from now.
    next += interval_ns_;
    if (next < now) {
      next = now + interval_ns_;
    }
    pthread_mutex_lock(&mutex_);
  }
  pthread_mutex_unlock(&mutex_);
}

}  // namespace acs::task
