// SPDX-License-Identifier: Apache-2.0
#include "alloc_counter.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#include "malloc_interposer.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::uint64_t> g_count{0};
}  // namespace

// operator new in libstdc++ calls malloc, but count it here too in case it is inlined away.
void* operator new(std::size_t n) {
  acs::test::note_allocation();
  void* p = __libc_malloc(n == 0 ? 1 : n);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  acs::test::note_allocation();
  return __libc_malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }

namespace acs::test {

// Every interposed C allocation (malloc_interposer.cpp) and every operator new above, on any
// thread.
void note_allocation() noexcept {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_count.fetch_add(1, std::memory_order_relaxed);
  }
}

void start_counting_allocations() noexcept {
  g_count.store(0);
  g_counting.store(true);
}

std::uint64_t stop_counting_allocations() noexcept {
  g_counting.store(false);
  return g_count.load();
}

}  // namespace acs::test
