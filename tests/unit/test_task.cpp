// SPDX-License-Identifier: Apache-2.0
// The task's configuration loading (every bad file gives file:line:column, the key and the
// reason). The executive, its gates and conversions: test_executive.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>

#include "acs/task/config.hpp"

namespace {

using acs::task::ConfigError;
using acs::task::TaskConfig;

std::string base_config() {
  std::ifstream f(std::string(ACS_SOURCE_DIR) + "/config/acs.toml");
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// Replaces the first occurrence of `from` (which must exist) by `to`.
std::string edit(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) {
    text.replace(at, from.size(), to);
  }
  return text;
}

std::uint32_t line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  std::uint32_t line = 1;
  for (std::size_t i = 0; i < at; ++i) {
    line += text[i] == '\n' ? 1 : 0;
  }
  return line;
}

bool parse(const std::string& text, TaskConfig& cfg, ConfigError& err) {
  return acs::task::parse_task_config(text.c_str(), static_cast<std::uint32_t>(text.size()),
                                      "acs.toml", cfg, err);
}

TEST(TaskConfig, ShippedConfigurationsLoad) {
  for (const char* name : {"acs.toml", "acs-example2.toml", "acs-realistic.toml", "acs-pass.toml",
                           "acs-pass-svalbard.toml"}) {
    TaskConfig cfg;
    ConfigError err;
    const std::string path = std::string(ACS_SOURCE_DIR) + "/config/" + name;
    EXPECT_TRUE(acs::task::load_task_config(path.c_str(), cfg, err)) << err.message;
  }
  TaskConfig cfg;
  ConfigError err;
  ASSERT_TRUE(parse(base_config(), cfg, err)) << err.message;
  EXPECT_DOUBLE_EQ(cfg.executive.rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(cfg.controller.J_B(1, 1), 121.0);
  EXPECT_NEAR(cfg.controller.guidance.station_lat_rad, 45.0 * 3.14159265358979323846 / 180.0,
              1e-15);
  EXPECT_EQ(cfg.controller.guidance.kind, acs::GuidanceKind::kGroundStation);
  EXPECT_EQ(cfg.dds.reliability, acs::task::Reliability::kReliable);
}

struct BadCase {
  const char* name;
  const char* from;
  const char* to;
  const char* key;          // expected in the message
  const char* line_needle;  // the text on the line the error must point at
};

const BadCase kBad[] = {
    {"negative_rate", "rate_hz = 10.0", "rate_hz = -10.0", "executive.rate_hz", "rate_hz = -10.0"},
    {"wrong_type", "station_lon_deg = 60.0", "station_lon_deg = \"east\"",
     "guidance.station_lon_deg", "station_lon_deg = \"east\""},
    {"unknown_key", "rate_hz = 10.0", "rate_hz = 10.0\nrate_hertz = 5.0", "executive.rate_hertz",
     "rate_hertz = 5.0"},
    {"unknown_section", "[planner]", "[planer]", "planer", "[planer]"},
    {"negative_gain", "k1 = [4.0e-4, 4.0e-4, 4.0e-4]", "k1 = [4.0e-4, -4.0e-4, 4.0e-4]",
     "stabilization.k1", "k1 = [4.0e-4, -4.0e-4"},
    {"short_vector", "torque_Nm = [2.0, 2.0, 2.0]", "torque_Nm = [2.0, 2.0]", "limits.torque_Nm",
     "torque_Nm = [2.0, 2.0]"},
    {"axis_not_unit", "pointing_axis_B = [0.25, 0.433012701892219, -0.866025403784439]",
     "pointing_axis_B = [0.25, 0.43, -0.87]", "vehicle.pointing_axis_B",
     "pointing_axis_B = [0.25, 0.43, -0.87]"},
    {"singular_inertia", "[0.0, 121.0, 0.0]", "[0.0, 0.0, 0.0]", "vehicle.inertia_kg_m2",
     "inertia_kg_m2"},
    {"asymmetric_inertia", "[[195.0, 0.0, 0.0]", "[[195.0, 5.0, 0.0]", "vehicle.inertia_kg_m2",
     "inertia_kg_m2"},
    {"bad_mode", "initial_mode = \"STABILIZE\"", "initial_mode = \"REORIENT\"",
     "executive.initial_mode", "initial_mode = \"REORIENT\""},
    {"bad_kind", "kind = \"ground_station\"", "kind = \"moon\"", "guidance.kind", "kind = \"moon\""},
    {"zero_deadline", "deadline_s = 1.0", "deadline_s = 0.0", "dds.deadline_s", "deadline_s = 0.0"},
    {"domain_out_of_range", "domain_id = 0", "domain_id = 400", "dds.domain_id", "domain_id = 400"},
    {"age_over_timeout", "max_sample_age_s = 0.5", "max_sample_age_s = 5.0",
     "executive.max_sample_age_s", "max_sample_age_s = 5.0"},
    {"missing_key", "sample_timeout_s = 1.0", "", "executive.sample_timeout_s", "[executive]"},
    {"nan_value", "station_lat_deg = 45.0", "station_lat_deg = nan", "guidance.station_lat_deg",
     "station_lat_deg = nan"},
    {"syntax", "rate_hz = 10.0", "rate_hz = = 10.0", "syntax", "rate_hz = = 10.0"},
};

TEST(TaskConfig, EveryBadFileNamesFileLineKeyAndReason) {
  for (const BadCase& c : kBad) {
    const std::string text = edit(base_config(), c.from, c.to);
    TaskConfig cfg;
    cfg.executive.rate_hz = 123.0;  // must stay untouched
    ConfigError err;
    EXPECT_FALSE(parse(text, cfg, err)) << c.name;
    EXPECT_DOUBLE_EQ(cfg.executive.rate_hz, 123.0) << c.name;
    const std::string msg = err.message;
    EXPECT_NE(msg.find(c.key), std::string::npos) << c.name << ": " << msg;
    const std::uint32_t line = line_of(text, c.line_needle);
    EXPECT_EQ(err.line, line) << c.name << ": " << msg;
    EXPECT_EQ(msg.rfind("acs.toml:" + std::to_string(line) + ":", 0), 0u) << c.name << ": " << msg;
  }
}

TEST(TaskConfig, MissingFileIsReported) {
  TaskConfig cfg;
  ConfigError err;
  EXPECT_FALSE(acs::task::load_task_config("/nonexistent/acs.toml", cfg, err));
  EXPECT_NE(std::string(err.message).find("/nonexistent/acs.toml: cannot open"),
            std::string::npos)
      << err.message;
}

}  // namespace
