// Strong definitions of the executive's allocation probe, for the acs_task_probe build:
// counts heap allocations made by the control thread between alloc_probe_start() (after the
// warm-up) and alloc_probe_stop() (end of the run), and prints the count.
// What is counted: malloc, calloc, realloc, aligned allocations and operator new (which goes
// through malloc) on the thread that runs the control loop. Each one is attributed by its
// call stack: to Cyclone DDS when a frame lies in libddsc (inside dds_take/dds_write on our
// thread), else to the project's code (executive, controller, DDS adapter). What is not
// counted: Cyclone's own receive, delivery and discovery threads, and the telemetry thread
// (src/task/health_publisher.*), which allocate as messages come and go.
#include <dlfcn.h>
#include <execinfo.h>

#include <atomic>
#include <cstddef>
#include <cstdio>
#include <cstring>

#include "../support/malloc_interposer.hpp"

namespace {
thread_local bool t_counting = false;
std::atomic<unsigned long long> g_count{0};
std::atomic<unsigned long long> g_dds{0};

bool called_from_cyclone() {
  void* frames[48];
  const int n = backtrace(frames, 48);
  for (int i = 0; i < n; ++i) {
    Dl_info info{};
    if (dladdr(frames[i], &info) != 0 && info.dli_fname != nullptr &&
        std::strstr(info.dli_fname, "libddsc") != nullptr) {
      return true;
    }
  }
  return false;
}
}  // namespace

namespace acs::test {

// Every C allocation on any thread (tests/support/malloc_interposer.cpp; operator new goes
// through malloc): counted while counting is on for the calling thread, the control thread.
void note_allocation() noexcept {
  if (t_counting) {
    t_counting = false;  // the attribution itself must not count (nor recurse)
    g_count.fetch_add(1, std::memory_order_relaxed);
    if (called_from_cyclone()) {
      g_dds.fetch_add(1, std::memory_order_relaxed);
    }
    t_counting = true;
  }
}

}  // namespace acs::test

namespace acs::task {

void alloc_probe_start() noexcept {
  void* warm[4];
  (void)backtrace(warm, 4);  // the first call loads the unwinder (and allocates): do it now
  (void)called_from_cyclone();
  g_count.store(0);
  g_dds.store(0);
  t_counting = true;
  std::fprintf(stderr, "alloc_probe: counting on the control thread\n");
}

void alloc_probe_stop() noexcept {
  const bool was = t_counting;
  t_counting = false;
  if (was) {
    const unsigned long long all = g_count.load();
    const unsigned long long dds = g_dds.load();
    std::fprintf(stderr, "alloc_probe: allocations=%llu project=%llu cyclone=%llu\n", all,
                 all - dds, dds);
  }
}

}  // namespace acs::task
