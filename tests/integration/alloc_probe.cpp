// Strong definitions of the executive's allocation probe, for the acs_task_probe build:
// counts heap allocations made by the control thread between alloc_probe_start() (after the
// warm-up) and alloc_probe_stop() (end of the run), and prints the count.
// What is counted: malloc, calloc, realloc, aligned allocations and operator new (which goes
// through malloc) on the thread that runs the control loop — that includes every allocation
// Cyclone DDS makes inside dds_take/dds_write on that thread. What is not: Cyclone's own
// receive, delivery and discovery threads, which allocate as messages arrive.
#include <atomic>
#include <cstddef>
#include <cstdio>

extern "C" {
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t n, std::size_t m);
void* __libc_realloc(void* p, std::size_t n);
void* __libc_memalign(std::size_t a, std::size_t n);
void __libc_free(void* p);
}

namespace {
thread_local bool t_counting = false;
std::atomic<unsigned long long> g_count{0};
inline void note() {
  if (t_counting) {
    g_count.fetch_add(1, std::memory_order_relaxed);
  }
}
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  note();
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  note();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  note();
  void* p = __libc_memalign(a, n);
  if (p == nullptr) {
    return 12;
  }
  *out = p;
  return 0;
}
void free(void* p) { __libc_free(p); }
}

namespace acs::task {

void alloc_probe_start() noexcept {
  g_count.store(0);
  t_counting = true;
  std::fprintf(stderr, "alloc_probe: counting on the control thread\n");
}

void alloc_probe_stop() noexcept {
  const bool was = t_counting;
  t_counting = false;
  if (was) {
    std::fprintf(stderr, "alloc_probe: allocations=%llu\n", g_count.load());
  }
}

}  // namespace acs::task
