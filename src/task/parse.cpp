// SPDX-License-Identifier: Apache-2.0
#include "acs/task/parse.hpp"

namespace acs::task {

bool parse_decimal(const char* s, std::uint64_t max, std::uint64_t& out) noexcept {
  if (s == nullptr || *s == '\0') {
    return false;
  }
  std::uint64_t v = 0;
  for (const char* c = s; *c != '\0'; ++c) {
    if (*c < '0' || *c > '9') {
      return false;
    }
    const auto d = static_cast<std::uint64_t>(*c - '0');
    if (d > max || v > (max - d) / 10) {
      return false;  // v * 10 + d would exceed max
    }
    v = v * 10 + d;
  }
  out = v;
  return true;
}

}  // namespace acs::task
