// SPDX-License-Identifier: Apache-2.0
// ACS task configuration: config/acs.toml → a validated parameter set.
//
// Parsing uses toml++ header-only with exceptions disabled, and allocates: it runs at init
// only, before the control loop starts. The whole file is checked (syntax, unknown keys,
// missing keys, types, ranges, and the controller's validate()) before anything is used; the
// first problem is reported as "file:line:column: key: reason". Every key is one row of the
// loader's table (task_config_rows()); the bounds: docs/config-reference.md (generated from
// it), the rules: docs/configuration.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "acs/controller.hpp"
#include "acs/task/config_schema.hpp"

namespace acs::task {

enum class Reliability : std::uint8_t { kBestEffort = 0, kReliable = 1 };

struct DdsConfig {
  std::uint32_t domain_id = 0;            // overridden by --domain
  Reliability reliability = Reliability::kReliable;
  std::uint32_t history_depth = 1;        // KEEP_LAST depth of the readers and writers
  double deadline_s = 1.0;                // offered by writers and requested by readers; >= 3 periods
  double liveliness_lease_s = 2.0;        // automatic liveliness lease; >= 3 control periods
  // Samples and torques eligible for Cyclone's shared-memory transport (iceoryx): no deadline
  // QoS on them (iceoryx carries none); commands, health and events keep theirs. The transport itself is enabled by the Cyclone XML
  // (<SharedMemory><Enable>true</Enable>) and needs the iox-roudi daemon.
  bool shared_memory = false;
};

struct ExecutiveConfig {
  double rate_hz = 10.0;                  // control rate
  double sample_timeout_s = 1.0;          // no valid sample for this long → SAFE
  double max_sample_age_s = 0.5;          // a sample older than this at its tick is stale
  // Source timestamp ahead of the reception clock by more than this: the sample is refused
  // (a writer's clock that runs ahead cannot make its samples look fresh forever).
  double max_clock_ahead_s = 0.5;
  // A sensor writer whose samples have all been refused (out of order, time not increasing)
  // for this long is resynchronized: its next valid sample is accepted and its sequence and
  // time restart from there (counted as a resync). The active sensor writer that has sent no
  // accepted sample for this long, or that the bus reports gone, yields to another writer.
  double resync_window_s = 1.0;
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

// The table: one row per key of the file (acs/task/config_schema.hpp). It drives the schema
// check, the reading, the location of a value validate() rejects and the reference.
using TaskRow = config::Row<TaskConfig>;
const TaskRow* task_config_rows(std::size_t& count) noexcept;

// The row whose key sets the controller field `field` (ValidationResult::field), or nullptr:
// the loader then fails saying that no row maps the field (it never blames another key).
const TaskRow* task_config_row_for_field(const char* field) noexcept;

// The reference (docs/config-reference.md), generated from the table, as markdown. Init time
// only (it allocates): --print-config-reference and the tests, never the control loop.
std::string config_reference_markdown();
// Writes it to `out` (acs_task --print-config-reference); false on a write error.
bool print_config_reference(std::FILE* out) noexcept;

// Refused before reading: not a regular file (directory, FIFO, device), or larger than this.
inline constexpr std::size_t kMaxConfigBytes = 1u << 20;

// Reads and validates the file; on failure `out` is untouched and `err` says why.
bool load_task_config(const char* path, TaskConfig& out, ConfigError& err) noexcept;

// The same for text already in memory; `source_name` is used in messages.
bool parse_task_config(const char* text, std::uint32_t length, const char* source_name,
                       TaskConfig& out, ConfigError& err) noexcept;

namespace detail {
// parse_task_config with another validator in place of acs::validate (tests: the mapping of
// every field validate() can name, and of a field no row maps).
using Validator = ValidationResult (*)(const ControllerParams&) noexcept;
bool parse_task_config_with(const char* text, std::uint32_t length, const char* source_name,
                            TaskConfig& out, ConfigError& err, Validator validator) noexcept;
}  // namespace detail

}  // namespace acs::task
