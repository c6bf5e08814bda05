// SPDX-License-Identifier: Apache-2.0
// Scenario files (config/scenarios/*.toml) → a SimulationConfig plus the controller
// configuration the scenario names. Host code: toml++ header-only, ordinary C++.
//
// The whole file is checked before anything runs: syntax, unknown sections and keys, missing
// keys, types, values (ranges, unit vectors, probabilities), and the cross-checks against the
// controller configuration (θ0 must agree; REORIENT commands must be accepted by the
// controller). The first problem is reported as "FILE:LINE:COLUMN: key: reason"; a problem in
// the controller configuration is reported with the task loader's own "file:line:column"
// message. Schema: docs/scenario-reference.md (generated from the loader's table, one row per
// key; scenario_reference_markdown()) and the README of sim/scenario.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "acs_sim/simulation.hpp"
#include "acs/task/config.hpp"

namespace acs::sim {

struct ScenarioSpec {
  std::string path;                    // the scenario file, as given
  std::string name;                    // [scenario] name (a file-name-safe string)
  std::string controller_config_path;  // resolved relative to the scenario file's directory
  acs::task::TaskConfig task{};        // the loaded controller configuration
  SimulationConfig sim{};              // ready for Simulation::configure
  // Where θ0 came from: "scenario earth.theta0_deg", "scenario earth.epoch_utc = ...", or
  // "controller guidance.theta0_deg" (no [earth] section).
  std::string theta0_source;
  // Non-fatal observations (truth and controller model differ, ...), one line each.
  std::vector<std::string> warnings;
};

// Reads and checks a scenario file. On failure `out` is unspecified and `error` holds one
// line "FILE:LINE:COLUMN: key: reason" (or "FILE: reason" when there is no position).
bool load_scenario(const std::string& path, ScenarioSpec& out, std::string& error);

// The same for text in memory: `source_name` is used in messages and `base_dir` resolves a
// relative controller_config.
bool parse_scenario(std::string_view text, const std::string& source_name,
                    const std::string& base_dir, ScenarioSpec& out, std::string& error);

// A scenario file larger than this, or not a regular file (a directory, a FIFO, a device),
// is refused before it is read.
inline constexpr std::size_t kMaxScenarioBytes = 4u << 20;

// The reference of every key (docs/scenario-reference.md), generated from the loader's
// table, as markdown.
std::string scenario_reference_markdown();

// Earth rotation angle (IAU 2000, ERFA eraEra00) at a UTC epoch written in ISO 8601:
// "YYYY-MM-DDTHH:MM:SS[.fff][Z|+00:00]" (a space may replace the T; UTC only). UT1 is taken
// equal to UTC (dUT1 = 0, error < 0.9 s ⇒ < 6.6e-5 rad). Returns the angle in [0, 2π).
bool earth_rotation_angle_utc(std::string_view iso_utc, double& era_rad, std::string& why);

// The mode name a [[command]] uses ("STANDBY", "STABILIZE", "SAFE", "REORIENT").
const char* command_mode_name(TimedCommand::Kind k);

}  // namespace acs::sim
