// SPDX-License-Identifier: Apache-2.0
// Strict decimal numbers from the command line and the environment (acs_task, acs_ctl, the
// systemd notify variables): digits only (no sign, no space, no base prefix), no overflow.
#pragma once

#include <cstdint>

namespace acs::task {

// true and out = the value if s is 1+ decimal digits whose value is at most max.
bool parse_decimal(const char* s, std::uint64_t max, std::uint64_t& out) noexcept;

}  // namespace acs::task
