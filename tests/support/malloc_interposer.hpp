// SPDX-License-Identifier: Apache-2.0
// Interposition of glibc's C allocation functions for the allocation counters of the tests
// (tests/support/alloc_counter.cpp: process-wide, for test_controller; tests/integration/
// alloc_probe.cpp: the control thread of acs_task_probe, with attribution).
// tests/support/malloc_interposer.cpp defines malloc, calloc, realloc, aligned_alloc,
// posix_memalign and free over glibc's __libc_* functions; each allocating one first calls
// acs::test::note_allocation(), which the program defines once (the counter's own policy).
// Link malloc_interposer.cpp and exactly one definition of note_allocation() into a program.
#pragma once

#include <cstddef>

// glibc's own allocator entry points, which the interposed functions forward to.
extern "C" {
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t n, std::size_t m);
void* __libc_realloc(void* p, std::size_t n);
void* __libc_memalign(std::size_t a, std::size_t n);
void __libc_free(void* p);
}

namespace acs::test {

// Called at the start of every interposed allocation (not by free). It runs inside malloc:
// it must not throw, and whatever it allocates itself comes back here.
void note_allocation() noexcept;

}  // namespace acs::test
