// SPDX-License-Identifier: Apache-2.0
// Strong definitions of the executive's allocation probe, for the acs_task_probe build:
// counts heap allocations made by the control thread between alloc_probe_start() (after the
// warm-up) and alloc_probe_stop() (end of the run), prints the count and asserts it.
// What is counted: malloc, calloc, realloc, aligned allocations and operator new (which goes
// through malloc) on the thread that runs the control loop. Each one is attributed by its
// call stack: to Cyclone DDS when a frame lies in libddsc (inside dds_take/dds_write on our
// thread), else to the project's code (executive, controller, DDS adapter). What is not
// counted: Cyclone's own receive, delivery and discovery threads, the telemetry thread
// (src/task/health_publisher.*) and the output thread (src/task/dds_bus.*, torques and the
// release of taken samples), which allocate as messages come and go.
//
// Two assertions (docs/allocations.md), both for the control thread after the warm-up:
//  1. no allocation at all, Cyclone's included;
//  2. no call into the Cyclone entry points that take from or give back to its free lists
//     of serdatas, writer-history nodes and xmsgs (the write family, by-value read/take, loan
//     return; wrapped below). An allocation there happens only when a free-list magazine runs
//     dry at the wrong moment (a few runs in ten under CPU load, none in others), so (1) alone
//     catches a regression only now and then; (2) catches the call itself, every run.
// The first kMaxStacks allocations keep their call stack; alloc_probe_stop() prints them
// (module, symbol, offset: a frame in the stripped libddsc is named by its exported symbol
// or by its offset, for gdb's `info symbol`), the calls of (2) by name, and a PASS or FAIL
// line; on FAIL the process exits with status kFailExit instead of its own, after main
// returns (a test that expects exit 0 fails).
#include <dlfcn.h>
#include <execinfo.h>
#include <unistd.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "../support/malloc_interposer.hpp"
#include "dds/dds.h"

namespace {
constexpr int kFrames = 48;
constexpr int kMaxStacks = 8;
constexpr int kFailExit = 3;

thread_local bool t_counting = false;
std::atomic<unsigned long long> g_count{0};
std::atomic<unsigned long long> g_dds{0};
std::atomic<bool> g_failed{false};

// Written only by the counting (control) thread, read after counting stops on that thread.
struct Stack {
  void* frames[kFrames];
  int depth;
  bool cyclone;
};
Stack g_stacks[kMaxStacks];
int g_stacks_kept = 0;

// Calls of assertion (2), per entry point (control thread only, while counting).
enum Entry : int {
  kWrite, kWriteTs, kWritecdr, kForwardcdr, kWritedispose, kDispose, kUnregister,
  kTake, kTakeMask, kTakeWl, kRead, kReadMask, kReadWl, kReturnLoan, kEntries
};
const char* const kEntryNames[kEntries] = {
    "dds_write", "dds_write_ts", "dds_writecdr", "dds_forwardcdr", "dds_writedispose",
    "dds_dispose", "dds_unregister_instance", "dds_take", "dds_take_mask", "dds_take_wl",
    "dds_read", "dds_read_mask", "dds_read_wl", "dds_return_loan"};
unsigned long long g_entry_calls[kEntries] = {};

void note_entry(Entry e) noexcept {
  if (t_counting) {
    ++g_entry_calls[e];
  }
}

// libddsc's definitions, looked up before main (dlsym may allocate: never while counting).
void* g_real[kEntries] = {};
__attribute__((constructor)) void find_real_entries() {
  for (int i = 0; i < kEntries; ++i) {
    g_real[i] = dlsym(RTLD_NEXT, kEntryNames[i]);
  }
}
template <typename F>
F real(Entry e) noexcept {
  return reinterpret_cast<F>(g_real[e]);
}

bool in_cyclone(void* const* frames, int n) {
  for (int i = 0; i < n; ++i) {
    Dl_info info{};
    if (dladdr(frames[i], &info) != 0 && info.dli_fname != nullptr &&
        std::strstr(info.dli_fname, "libddsc") != nullptr) {
      return true;
    }
  }
  return false;
}

void print_stack(int k, const Stack& s) {
  std::fprintf(stderr, "alloc_probe: allocation %d (%s):\n", k + 1,
               s.cyclone ? "cyclone" : "project");
  // Frame 0 is note_allocation, 1 the interposed malloc: start at the caller of malloc.
  for (int i = 2; i < s.depth; ++i) {
    Dl_info info{};
    const bool known = dladdr(s.frames[i], &info) != 0;
    const char* module = known && info.dli_fname != nullptr ? info.dli_fname : "?";
    const char* slash = std::strrchr(module, '/');
    const auto addr = reinterpret_cast<std::uintptr_t>(s.frames[i]);
    const auto base = known ? reinterpret_cast<std::uintptr_t>(info.dli_fbase) : 0;
    if (known && info.dli_sname != nullptr) {
      std::fprintf(stderr, "alloc_probe:   #%-2d %s+0x%lx (%s+0x%lx)\n", i - 2, info.dli_sname,
                   static_cast<unsigned long>(addr - reinterpret_cast<std::uintptr_t>(info.dli_saddr)),
                   slash != nullptr ? slash + 1 : module, static_cast<unsigned long>(addr - base));
    } else {
      std::fprintf(stderr, "alloc_probe:   #%-2d ? (%s+0x%lx)\n", i - 2,
                   slash != nullptr ? slash + 1 : module, static_cast<unsigned long>(addr - base));
    }
  }
}

// After main returns (the task has stopped cleanly and printed its exit line): a failed
// assertion replaces the exit status.
void exit_with_verdict() {
  if (g_failed.load()) {
    std::fflush(nullptr);
    _exit(kFailExit);
  }
}
}  // namespace

// The wrapped entry points (the executable's definitions take precedence over libddsc's for
// every caller in the program): counted on the control thread, then forwarded.
extern "C" {
dds_return_t dds_write(dds_entity_t w, const void* d) {
  note_entry(kWrite);
  return real<dds_return_t (*)(dds_entity_t, const void*)>(kWrite)(w, d);
}
dds_return_t dds_write_ts(dds_entity_t w, const void* d, dds_time_t t) {
  note_entry(kWriteTs);
  return real<dds_return_t (*)(dds_entity_t, const void*, dds_time_t)>(kWriteTs)(w, d, t);
}
dds_return_t dds_writecdr(dds_entity_t w, struct ddsi_serdata* s) {
  note_entry(kWritecdr);
  return real<dds_return_t (*)(dds_entity_t, struct ddsi_serdata*)>(kWritecdr)(w, s);
}
dds_return_t dds_forwardcdr(dds_entity_t w, struct ddsi_serdata* s) {
  note_entry(kForwardcdr);
  return real<dds_return_t (*)(dds_entity_t, struct ddsi_serdata*)>(kForwardcdr)(w, s);
}
dds_return_t dds_writedispose(dds_entity_t w, const void* d) {
  note_entry(kWritedispose);
  return real<dds_return_t (*)(dds_entity_t, const void*)>(kWritedispose)(w, d);
}
dds_return_t dds_dispose(dds_entity_t w, const void* d) {
  note_entry(kDispose);
  return real<dds_return_t (*)(dds_entity_t, const void*)>(kDispose)(w, d);
}
dds_return_t dds_unregister_instance(dds_entity_t w, const void* d) {
  note_entry(kUnregister);
  return real<dds_return_t (*)(dds_entity_t, const void*)>(kUnregister)(w, d);
}
dds_return_t dds_take(dds_entity_t r, void** b, dds_sample_info_t* si, size_t n, uint32_t m) {
  note_entry(kTake);
  return real<dds_return_t (*)(dds_entity_t, void**, dds_sample_info_t*, size_t, uint32_t)>(
      kTake)(r, b, si, n, m);
}
dds_return_t dds_take_mask(dds_entity_t r, void** b, dds_sample_info_t* si, size_t n, uint32_t m,
                           uint32_t mask) {
  note_entry(kTakeMask);
  return real<dds_return_t (*)(dds_entity_t, void**, dds_sample_info_t*, size_t, uint32_t,
                               uint32_t)>(kTakeMask)(r, b, si, n, m, mask);
}
dds_return_t dds_take_wl(dds_entity_t r, void** b, dds_sample_info_t* si, uint32_t m) {
  note_entry(kTakeWl);
  return real<dds_return_t (*)(dds_entity_t, void**, dds_sample_info_t*, uint32_t)>(kTakeWl)(
      r, b, si, m);
}
dds_return_t dds_read(dds_entity_t r, void** b, dds_sample_info_t* si, size_t n, uint32_t m) {
  note_entry(kRead);
  return real<dds_return_t (*)(dds_entity_t, void**, dds_sample_info_t*, size_t, uint32_t)>(
      kRead)(r, b, si, n, m);
}
dds_return_t dds_read_mask(dds_entity_t r, void** b, dds_sample_info_t* si, size_t n, uint32_t m,
                           uint32_t mask) {
  note_entry(kReadMask);
  return real<dds_return_t (*)(dds_entity_t, void**, dds_sample_info_t*, size_t, uint32_t,
                               uint32_t)>(kReadMask)(r, b, si, n, m, mask);
}
dds_return_t dds_read_wl(dds_entity_t r, void** b, dds_sample_info_t* si, uint32_t m) {
  note_entry(kReadWl);
  return real<dds_return_t (*)(dds_entity_t, void**, dds_sample_info_t*, uint32_t)>(kReadWl)(
      r, b, si, m);
}
dds_return_t dds_return_loan(dds_entity_t e, void** b, int32_t n) {
  note_entry(kReturnLoan);
  return real<dds_return_t (*)(dds_entity_t, void**, int32_t)>(kReturnLoan)(e, b, n);
}
}

namespace acs::test {

// Every C allocation on any thread (tests/support/malloc_interposer.cpp; operator new goes
// through malloc): counted while counting is on for the calling thread, the control thread.
void note_allocation() noexcept {
  if (t_counting) {
    t_counting = false;  // the attribution itself must not count (nor recurse)
    g_count.fetch_add(1, std::memory_order_relaxed);
    void* frames[kFrames];
    const int n = backtrace(frames, kFrames);
    const bool cyclone = in_cyclone(frames, n);
    if (cyclone) {
      g_dds.fetch_add(1, std::memory_order_relaxed);
    }
    if (g_stacks_kept < kMaxStacks) {
      Stack& s = g_stacks[g_stacks_kept++];
      std::memcpy(s.frames, frames, sizeof(void*) * static_cast<std::size_t>(n));
      s.depth = n;
      s.cyclone = cyclone;
    }
    t_counting = true;
  }
}

}  // namespace acs::test

namespace acs::task {

void alloc_probe_start() noexcept {
  void* warm[kFrames];
  const int n = backtrace(warm, kFrames);  // the first call loads the unwinder (and allocates)
  (void)in_cyclone(warm, n);
  Dl_info info{};
  (void)dladdr(warm[0], &info);
  std::atexit(&exit_with_verdict);  // may allocate: before counting starts
  for (int i = 0; i < kEntries; ++i) {
    if (g_real[i] == nullptr) {
      std::fprintf(stderr, "alloc_probe: %s not found in libddsc\n", kEntryNames[i]);
      g_failed.store(true);
    }
    g_entry_calls[i] = 0;
  }
  g_count.store(0);
  g_dds.store(0);
  g_stacks_kept = 0;
  t_counting = true;
  std::fprintf(stderr, "alloc_probe: counting on the control thread\n");
}

void alloc_probe_stop() noexcept {
  const bool was = t_counting;
  t_counting = false;
  if (!was) {
    return;
  }
  const unsigned long long all = g_count.load();
  const unsigned long long dds = g_dds.load();
  std::fprintf(stderr, "alloc_probe: allocations=%llu project=%llu cyclone=%llu\n", all,
               all - dds, dds);
  for (int k = 0; k < g_stacks_kept; ++k) {
    print_stack(k, g_stacks[k]);
  }
  unsigned long long calls = 0;
  for (int i = 0; i < kEntries; ++i) {
    calls += g_entry_calls[i];
  }
  std::fprintf(stderr, "alloc_probe: calls into Cyclone's free-list paths=%llu", calls);
  for (int i = 0; i < kEntries; ++i) {
    if (g_entry_calls[i] > 0) {
      std::fprintf(stderr, " %s=%llu", kEntryNames[i], g_entry_calls[i]);
    }
  }
  std::fprintf(stderr, "\n");
  constexpr unsigned long long want = 0;  // none, middleware included
  if (all != want || calls != 0 || g_failed.load()) {
    g_failed.store(true);
    std::fprintf(stderr,
                 "alloc_probe: FAIL: %llu allocation(s) and %llu call(s) into Cyclone's free-list "
                 "paths on the control thread after the warm-up, expected 0 and 0 "
                 "(docs/allocations.md); exit status %d\n",
                 all, calls, kFailExit);
  } else {
    std::fprintf(stderr,
                 "alloc_probe: PASS: 0 allocations and 0 calls into Cyclone's free-list paths on "
                 "the control thread\n");
  }
}

}  // namespace acs::task
