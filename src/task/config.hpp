// ACS task configuration: config/acs.toml → a validated parameter set.
//
// Parsing uses toml++ header-only with exceptions disabled, and allocates: it runs at init
// only, before the control loop starts. The whole file is checked (syntax, unknown keys,
// missing keys, types, ranges, and the controller's validate()) before anything is used; the
// first problem is reported as "file:line:column: key: reason".
#pragma once

#include <cstdint>

#include "acs/controller.hpp"

namespace acs::task {

enum class Reliability : std::uint8_t { kBestEffort = 0, kReliable = 1 };

struct DdsConfig {
  std::uint32_t domain_id = 0;            // overridden by --domain
  Reliability reliability = Reliability::kReliable;
  std::uint32_t history_depth = 1;        // KEEP_LAST depth of the readers and writers
  double deadline_s = 1.0;                // offered by writers and requested by readers; > 0
  double liveliness_lease_s = 2.0;        // automatic liveliness lease; > 0
};

struct ExecutiveConfig {
  double rate_hz = 10.0;                  // control rate
  double sample_timeout_s = 1.0;          // no valid sample for this long → SAFE
  double max_sample_age_s = 0.5;          // a sample older than this at its tick is stale
  std::uint32_t health_every_cycles = 10; // ControllerHealth every N cycles
  bool mlockall = true;                   // lock memory when permitted
  int realtime_priority = 0;              // SCHED_FIFO priority, 0 = normal scheduling
};

struct TaskConfig {
  ControllerParams controller{};
  ExecutiveConfig executive{};
  DdsConfig dds{};
};

// The first problem found, formatted for a person: "acs.toml:12:3: limits.torque_Nm: ...".
struct ConfigError {
  static constexpr std::uint32_t kCapacity = 512;
  char message[kCapacity] = {};
  std::uint32_t line = 0;                 // 0 when the problem has no position (a missing file)
  std::uint32_t column = 0;
};

// Reads and validates the file; on failure `out` is untouched and `err` says why.
bool load_task_config(const char* path, TaskConfig& out, ConfigError& err) noexcept;

// The same for text already in memory; `source_name` is used in messages.
bool parse_task_config(const char* text, std::uint32_t length, const char* source_name,
                       TaskConfig& out, ConfigError& err) noexcept;

}  // namespace acs::task
