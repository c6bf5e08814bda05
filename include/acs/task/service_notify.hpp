// SPDX-License-Identifier: Apache-2.0
// systemd's service notification protocol (sd_notify(3)), for acs_task as a Type=notify
// unit: READY=1 after init, WATCHDOG=1 while the control loop advances, STOPPING=1 on
// shutdown, STATUS=... for `systemctl status`. The protocol is one datagram per message on
// the AF_UNIX socket named by $NOTIFY_SOCKET (a path, or "@name" in the abstract
// namespace); systemd documents it as a stable interface that programs may speak without
// libsystemd, which keeps the board image free of that library. Outside systemd (no
// NOTIFY_SOCKET) every call is a no-op that reports "not enabled".
//
// ServiceWatchdog is the thread that pings: every WATCHDOG_USEC / 2 it reads the control
// loop's pass counter (Executive::loop_passes, an atomic) and pings only if it advanced
// since the last look, so systemd restarts a task whose loop has stalled (blocked in a call,
// starved of the CPU) even though the process is alive. The control thread does nothing for
// it: no system call, no allocation. A stall and the recovery from it are also reported as
// events (LOOP_STALLED, LOOP_RESUMED) through the bus, from the watchdog thread.
#pragma once

#include <pthread.h>
#include <sys/socket.h>
#include <sys/un.h>

#include <atomic>
#include <cstdint>

#include "acs/task/bus.hpp"

namespace acs::task {

class ServiceNotifier {
 public:
  // Reads NOTIFY_SOCKET, WATCHDOG_USEC and WATCHDOG_PID (init time). false with a reason in
  // err if NOTIFY_SOCKET is set but unusable (a malformed value; the socket cannot be made).
  bool open_from_environment(char* err, std::size_t err_size) noexcept;
  bool enabled() const noexcept { return fd_ >= 0; }
  // WATCHDOG_USEC for this process (0: no watchdog asked for).
  std::int64_t watchdog_usec() const noexcept { return watchdog_usec_; }
  // Sends one message ("READY=1", "WATCHDOG=1\nSTATUS=..."); false if not enabled or the
  // send failed.
  bool send(const char* state) noexcept;
  void close() noexcept;
  ~ServiceNotifier() { close(); }

 private:
  int fd_ = -1;
  sockaddr_un addr_{};
  socklen_t addr_len_ = 0;
  std::int64_t watchdog_usec_ = 0;
};

class ServiceWatchdog {
 public:
  ServiceWatchdog() = default;
  ServiceWatchdog(const ServiceWatchdog&) = delete;
  ServiceWatchdog& operator=(const ServiceWatchdog&) = delete;
  ~ServiceWatchdog() { stop(); }

  // Starts the pinging thread: every interval_ns it pings if *passes advanced. bus (may be
  // null) gets the LOOP_STALLED / LOOP_RESUMED events. false if the thread could not start.
  bool start(ServiceNotifier& n, const std::atomic<std::uint64_t>& passes, std::int64_t interval_ns,
             Bus* bus) noexcept;
  void stop() noexcept;
  std::uint64_t pings() const noexcept { return pings_.load(); }
  std::uint64_t withheld() const noexcept { return withheld_.load(); }

 private:
  static void* thread_main(void* self) noexcept;
  void run() noexcept;

  ServiceNotifier* notifier_ = nullptr;
  const std::atomic<std::uint64_t>* passes_ = nullptr;
  Bus* bus_ = nullptr;
  std::int64_t interval_ns_ = 0;
  pthread_t thread_{};
  bool running_ = false;
  pthread_mutex_t mutex_ = PTHREAD_MUTEX_INITIALIZER;
  pthread_cond_t cond_{};
  bool stop_requested_ = false;
  std::atomic<std::uint64_t> pings_{0};
  std::atomic<std::uint64_t> withheld_{0};
};

}  // namespace acs::task
