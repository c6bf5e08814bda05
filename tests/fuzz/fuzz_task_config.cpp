// SPDX-License-Identifier: Apache-2.0
// The ACS task's configuration loader (src/task/config.*) on arbitrary text, through its
// in-memory entry point parse_task_config() (load_task_config() reads the file and calls the
// same code).
//
// Properties (abort on violation), for every input:
//   * accepted ⇒ the controller's validate() accepts the parameter set, and the executive and
//     DDS values are inside the ranges the loader's table states (docs/config-reference.md:
//     rate_hz in [0.1, 1000], 1/rate_hz <= max_sample_age_s <= sample_timeout_s <= 3600,
//     sample_timeout_s >= 2/rate_hz, max_clock_ahead_s in [0.001, 60], resync_window_s in
//     [2/rate_hz, 10], health_every_cycles >= 1, realtime_priority in [0, 99],
//     domain_id <= 230, history_depth in [1, 1000], deadline and lease in
//     [3/rate_hz, 3600]);
//   * refused ⇒ `out` is untouched, and the message has the documented form
//     "fuzz.toml:LINE:COLUMN: key: reason" with LINE, COLUMN >= 1 equal to err.line and
//     err.column, a key (empty for the quoted key "") and a non-empty reason (cut at
//     ConfigError::kCapacity − 1 characters, then only the position prefix is checked), on
//     one line without control characters;
//   * the same text gives the same answer twice (no hidden state).
#include <cstdlib>
#include <cstring>
#include <string>

#include "fuzz_common.hpp"
#include "acs/task/config.hpp"

using namespace acs;

namespace {

constexpr const char* kSource = "fuzz.toml";

// Parses "<digits>" at p, returns the value and advances p; -1 when there is none.
long digits(const char*& p) {
  if (*p < '0' || *p > '9') return -1;
  long v = 0;
  while (*p >= '0' && *p <= '9') {
    v = v * 10 + (*p - '0');
    if (v > 100000000L) return -1;
    ++p;
  }
  return v;
}

void check_error(const task::ConfigError& err) {
  const std::size_t len = strnlen(err.message, task::ConfigError::kCapacity);
  FUZZ_CHECK(len < task::ConfigError::kCapacity);  // terminated
  for (std::size_t i = 0; i < len; ++i) {
    const auto ch = static_cast<unsigned char>(err.message[i]);
    FUZZ_CHECK(ch >= 0x20 && ch != 0x7f);  // one line, no control characters
  }
  const std::size_t src = std::strlen(kSource);
  FUZZ_CHECK(std::strncmp(err.message, kSource, src) == 0 && err.message[src] == ':');
  const char* p = err.message + src + 1;
  const long line = digits(p);
  FUZZ_CHECK(line >= 1 && static_cast<std::uint32_t>(line) == err.line);
  FUZZ_CHECK(*p == ':');
  ++p;
  const long column = digits(p);
  FUZZ_CHECK(column >= 1 && static_cast<std::uint32_t>(column) == err.column);
  FUZZ_CHECK(p[0] == ':' && p[1] == ' ');
  p += 2;
  const bool cut = len == task::ConfigError::kCapacity - 1;
  if (cut) {
    return;
  }
  // "key: reason": a key (it may itself hold ": " when the TOML key is quoted, or be empty:
  // "" is a valid quoted key), then a non-empty reason.
  const char* sep = std::strstr(p, ": ");
  FUZZ_CHECK(sep != nullptr && sep[2] != '\0');
}

void check_config(const task::TaskConfig& c) {
  FUZZ_CHECK(validate(c.controller).status == Status::kOk);
  const task::ExecutiveConfig& e = c.executive;
  // The loader compares relative bounds to 1e-12 (a computed bound, a decimal value).
  const double period = (1.0 - 1e-9) / e.rate_hz;
  FUZZ_CHECK(e.rate_hz >= 0.1 && e.rate_hz <= 1000.0);
  FUZZ_CHECK(e.max_sample_age_s >= period && e.max_sample_age_s <= e.sample_timeout_s * (1.0 + 1e-9));
  FUZZ_CHECK(e.sample_timeout_s >= 2.0 * period && e.sample_timeout_s <= 3600.0);
  FUZZ_CHECK(e.max_clock_ahead_s >= 0.001 && e.max_clock_ahead_s <= 60.0);
  FUZZ_CHECK(e.resync_window_s >= 2.0 * period && e.resync_window_s <= 10.0);
  FUZZ_CHECK(e.health_every_cycles >= 1);
  FUZZ_CHECK(e.realtime_priority >= 0 && e.realtime_priority <= 99);
  const task::DdsConfig& d = c.dds;
  FUZZ_CHECK(d.domain_id <= 230);
  FUZZ_CHECK(d.history_depth >= 1 && d.history_depth <= 1000);
  FUZZ_CHECK(d.deadline_s >= 3.0 * period && d.deadline_s <= 3600.0);
  FUZZ_CHECK(d.liveliness_lease_s >= 3.0 * period && d.liveliness_lease_s <= 3600.0);
  FUZZ_CHECK(d.reliability == task::Reliability::kBestEffort ||
             d.reliability == task::Reliability::kReliable);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > task::kMaxConfigBytes) {
    return 0;  // load_task_config refuses files over 1 MiB before reading them (fstat)
  }
  const char* text = reinterpret_cast<const char*>(data);
  const auto length = static_cast<std::uint32_t>(size);

  task::TaskConfig out;
  out.executive.rate_hz = -12345.0;  // a sentinel: a refused file must leave `out` alone
  out.dds.domain_id = 4242;
  task::ConfigError err;
  const bool ok = task::parse_task_config(text, length, kSource, out, err);
  if (ok) {
    check_config(out);
  } else {
    FUZZ_CHECK(out.executive.rate_hz == -12345.0 && out.dds.domain_id == 4242);
    check_error(err);
  }

  task::TaskConfig again;
  task::ConfigError err2;
  const bool ok2 = task::parse_task_config(text, length, kSource, again, err2);
  FUZZ_CHECK(ok2 == ok);
  if (!ok) {
    FUZZ_CHECK(std::strcmp(err.message, err2.message) == 0);
  }
  return 0;
}
