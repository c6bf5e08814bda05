// SPDX-License-Identifier: Apache-2.0
// The raw Cyclone DDS baseline for the loopback round trip: takes each SensorSample and
// answers at once with a TorqueCommand carrying its sequence number — the same types, QoS,
// topics and DdsIo code as acs_task, without the executive and the controller. Run it in
// place of acs_task and the simulator's lockstep round trip is the middleware's own.
//   dds_echo --domain N [--shared-memory]   (CYCLONEDDS_URI as for acs_task; SIGINT/SIGTERM
//   stop it; --shared-memory: the QoS of [dds] shared_memory = true)
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include "acs/task/dds_io.hpp"

namespace {
std::atomic<bool> g_stop{false};
std::int64_t mono_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}
extern "C" void on_signal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  unsigned long domain = 0;
  acs::task::DdsConfig cfg;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--domain") == 0 && i + 1 < argc) {
      domain = std::strtoul(argv[++i], nullptr, 10);
    } else if (std::strcmp(argv[i], "--shared-memory") == 0) {
      cfg.shared_memory = true;  // the QoS of [dds] shared_memory = true
    } else {
      std::fprintf(stderr, "usage: dds_echo --domain N [--shared-memory]\n");
      return 2;
    }
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  acs::task::DdsIo io;
  char err[256];
  if (!io.open(acs::task::DdsIo::Role::kController, static_cast<std::uint32_t>(domain),
               cfg, err, sizeof err)) {
    std::fprintf(stderr, "dds_echo: %s\n", err);
    return 1;
  }
  static acs_msg_SensorSample in[acs::task::DdsIo::kMaxTake];
  std::uint64_t seq = 0;
  // The simulator starts once the controller's health reports its torque reader matched and
  // its sample writer alive (as acs_task does): a health at most every 100 ms, and at once
  // when those counts change, from the answering thread, as the task sends its own.
  acs_msg_ControllerHealth health{};
  health.mode = acs_msg_MODE_STABILIZE;
  std::int64_t health_due_ns = 0;
  while (!g_stop.load()) {
    const std::int64_t now = mono_ns();
    const std::uint32_t readers = io.output_matched();
    const std::uint32_t writers = io.peers_alive();
    if (now >= health_due_ns || readers != health.torque_readers_matched ||
        writers != health.sample_writers_alive) {
      health.torque_readers_matched = readers;
      health.sample_writers_alive = writers;
      health.cycles = seq;
      io.write_health(health);
      health_due_ns = now + 100'000'000LL;
    }
    io.wait_for_data(100'000'000LL);
    const int n = io.take_samples(in, acs::task::DdsIo::kMaxTake);
    for (int i = 0; i < n; ++i) {
      acs_msg_TorqueCommand out{};
      out.sequence_number = ++seq;
      out.sample_sequence = in[i].sequence_number;
      out.t_ns = in[i].t_ns;
      io.write_torque(out);
    }
  }
  std::fprintf(stderr, "dds_echo: answered %llu samples\n", static_cast<unsigned long long>(seq));
  return 0;
}
