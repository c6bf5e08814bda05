// SPDX-License-Identifier: Apache-2.0
// Counts every heap allocation made by the process while counting is on: operator new (all
// forms, through malloc) and the C allocation functions, interposed over glibc's.
// Link tests/support/alloc_counter.cpp and tests/support/malloc_interposer.cpp into exactly one
// test program to use it.
#pragma once

#include <cstdint>

namespace acs::test {

void start_counting_allocations() noexcept;
// Stops counting and returns the number of allocations seen since start.
std::uint64_t stop_counting_allocations() noexcept;

}  // namespace acs::test
