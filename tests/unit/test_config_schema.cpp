// SPDX-License-Identifier: Apache-2.0
// The task configuration's table (src/task/config.cpp kRows, acs/task/config_schema.hpp):
// every field validate() can name maps to its key (or fails loudly), the physical bounds of
// issue 12 (items 3, 4, 11, 13) are refused at the key with file:line:column, the controller's
// validate() agrees with the table, and the loader refuses what is not a regular file
// (item 7/8) before reading it.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "acs/task/config.hpp"

namespace {

using acs::ControllerParams;
using acs::Status;
using acs::ValidationResult;
using acs::Vec3;
using acs::task::ConfigError;
using acs::task::TaskConfig;

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string base_config() { return read_text(std::string(ACS_SOURCE_DIR) + "/config/acs.toml"); }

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
  for (std::size_t i = 0; i < at && i < text.size(); ++i) {
    line += text[i] == '\n' ? 1 : 0;
  }
  return line;
}

bool parse(const std::string& text, TaskConfig& cfg, ConfigError& err) {
  return acs::task::parse_task_config(text.c_str(), static_cast<std::uint32_t>(text.size()),
                                      "acs.toml", cfg, err);
}

// Expects `text` refused at the line holding `line_needle`, naming `key`, with `reason`.
void expect_refused(const std::string& text, const std::string& key,
                    const std::string& line_needle, const std::string& reason = "") {
  TaskConfig cfg;
  ConfigError err;
  ASSERT_FALSE(parse(text, cfg, err)) << key << " " << line_needle;
  const std::string msg = err.message;
  const std::string where = "acs.toml:" + std::to_string(line_of(text, line_needle)) + ":";
  EXPECT_EQ(msg.rfind(where, 0), 0u) << "expected " << where << " in: " << msg;
  EXPECT_NE(msg.find(": " + key + ": "), std::string::npos) << "expected " << key << " in: " << msg;
  if (!reason.empty()) {
    EXPECT_NE(msg.find(reason), std::string::npos) << msg;
  }
}

void expect_accepted(const std::string& text, TaskConfig& cfg) {
  ConfigError err;
  ASSERT_TRUE(parse(text, cfg, err)) << err.message;
}

// ---------------------------------------------------------------------------------------------
// The field → key mapping, for every field validate() can return (grepped from its source).
std::set<std::string> fields_validate_can_return() {
  const std::string src = read_text(std::string(ACS_SOURCE_DIR) + "/src/core/controller.cpp");
  const std::size_t begin = src.find("ValidationResult validate(const ControllerParams& p)");
  EXPECT_NE(begin, std::string::npos);
  const std::size_t end = src.find("\n}\n", begin);
  const std::string body = src.substr(begin, end - begin);
  std::set<std::string> fields;
  const std::regex re(R"re(bad\([^;]*?,\s*"([^"]+)"\)\s*;)re");
  for (std::sregex_iterator it(body.begin(), body.end(), re), e; it != e; ++it) {
    fields.insert((*it)[1].str());
  }
  return fields;
}

// Fields of ControllerParams that no key of the file sets (the default is used).
const std::set<std::string> kNoKey = {"planner.unit_tol"};

const char* g_field = "";
ValidationResult fake_validate(const ControllerParams&) noexcept {
  return ValidationResult{Status::kBadLimit, g_field};
}

TEST(ConfigTable, EveryFieldValidateCanReturnMapsToItsKey) {
  const std::set<std::string> fields = fields_validate_can_return();
  ASSERT_GE(fields.size(), 30u);  // the grep found them
  const std::string text = base_config();
  for (const std::string& f : fields) {
    g_field = f.c_str();
    TaskConfig cfg;
    ConfigError err;
    ASSERT_FALSE(acs::task::detail::parse_task_config_with(
        text.c_str(), static_cast<std::uint32_t>(text.size()), "acs.toml", cfg, err,
        &fake_validate));
    const std::string msg = err.message;
    const acs::task::TaskRow* row = acs::task::task_config_row_for_field(f.c_str());
    if (kNoKey.count(f) != 0) {
      EXPECT_EQ(row, nullptr) << f;
      EXPECT_NE(msg.find("controller." + f + ": "), std::string::npos) << msg;
      EXPECT_NE(msg.find("no configuration key maps this parameter"), std::string::npos) << msg;
      continue;
    }
    ASSERT_NE(row, nullptr) << "validate() can return field \"" << f << "\" but no row maps it";
    EXPECT_STREQ(row->field, f.c_str());
    const std::string key = std::string(row->section) + "." + row->key;
    EXPECT_NE(msg.find(": " + key + ": "), std::string::npos) << f << ": " << msg;
    EXPECT_NE(msg.find("parameter " + f), std::string::npos) << msg;
    // At the key's line when the file has it, else at its section's header.
    const std::size_t sec = text.find("[" + std::string(row->section) + "]");
    ASSERT_NE(sec, std::string::npos) << row->section;
    const std::size_t next = text.find("\n[", sec + 1);
    const std::size_t at = text.find("\n" + std::string(row->key) + " ", sec);
    std::uint32_t line = 1;
    for (std::size_t i = 0; i < (at < next ? at + 1 : sec); ++i) {
      line += text[i] == '\n' ? 1 : 0;
    }
    EXPECT_EQ(err.line, line) << f << ": " << msg;
  }
}

TEST(ConfigTable, AFieldWithNoRowFailsLoudlyAndBlamesNoKey) {
  g_field = "no.such.field";
  const std::string text = base_config();
  TaskConfig cfg;
  ConfigError err;
  ASSERT_FALSE(acs::task::detail::parse_task_config_with(
      text.c_str(), static_cast<std::uint32_t>(text.size()), "acs.toml", cfg, err,
      &fake_validate));
  const std::string msg = err.message;
  EXPECT_EQ(msg.rfind("acs.toml:1:1: controller.no.such.field: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("no configuration key maps this parameter"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("initial_mode"), std::string::npos) << msg;  // the old fallback's victim
}

TEST(ConfigTable, EveryRowIsUniqueAndInTheReference) {
  std::size_t n = 0;
  const acs::task::TaskRow* rows = acs::task::task_config_rows(n);
  ASSERT_GT(n, 40u);
  std::set<std::string> keys;
  const std::string md = acs::task::config_reference_markdown();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string k = std::string(rows[i].section) + "." + rows[i].key;
    EXPECT_TRUE(keys.insert(k).second) << k << " declared twice";
    EXPECT_NE(md.find("| `" + std::string(rows[i].section) + "` | `" + rows[i].key + "` |"),
              std::string::npos)
        << k;
    EXPECT_NE(rows[i].doc[0], '\0') << k;
  }
  EXPECT_NE(md.find("`max_clock_ahead_s`"), std::string::npos);
  EXPECT_NE(md.find("`resync_window_s`"), std::string::npos);
}

// Every numeric key of acs.toml set to an absurd but finite value (1e300, or -1e300 for a
// key whose range is below zero) is refused at its line, naming it.
TEST(ConfigTable, AbsurdFiniteValuesAreRefusedAtTheirKey) {
  std::size_t n = 0;
  const acs::task::TaskRow* rows = acs::task::task_config_rows(n);
  const std::string base = base_config();
  int tried = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const acs::task::TaskRow& r = rows[i];
    if (r.kind != acs::config::Kind::kReal) continue;
    const std::string head = std::string(r.key) + " = ";
    const std::size_t at = base.find("\n" + head);
    if (at == std::string::npos) continue;
    const std::size_t vbeg = at + 1 + head.size();
    const std::size_t vend = base.find_first_of(" \n#", vbeg);
    for (const char* absurd : {"1e300", "-1e300", "1e-300"}) {
      std::string text = base;
      text.replace(vbeg, vend - vbeg, absurd);
      TaskConfig cfg;
      ConfigError err;
      const bool ok = parse(text, cfg, err);
      if (std::string(absurd) == "1e-300" && r.min <= 0.0) continue;  // 0 allowed: so is 1e-300
      EXPECT_FALSE(ok) << r.section << "." << r.key << " = " << absurd;
      EXPECT_NE(std::string(err.message).find(std::string(r.section) + "." + r.key),
                std::string::npos)
          << err.message;
      ++tried;
    }
  }
  EXPECT_GE(tried, 60);
}

// ---------------------------------------------------------------------------------------------
// Regressions of issue 12 (each accepted by the loader before the table).
TEST(ConfigBounds, NanosecondQosIsRefused) {  // item 3
  expect_refused(edit(base_config(), "deadline_s = 1.0", "deadline_s = 1e-9"), "dds.deadline_s",
                 "deadline_s = 1e-9");
  expect_refused(edit(base_config(), "liveliness_lease_s = 2.0", "liveliness_lease_s = 1e-10"),
                 "dds.liveliness_lease_s", "liveliness_lease_s = 1e-10");
  // Relative to the control period: 0.2 s is two periods at 10 Hz.
  expect_refused(edit(base_config(), "deadline_s = 1.0", "deadline_s = 0.2"), "dds.deadline_s",
                 "deadline_s = 0.2", "3 / executive.rate_hz");
  TaskConfig cfg;
  expect_accepted(edit(base_config(), "deadline_s = 1.0", "deadline_s = 0.3"), cfg);
  EXPECT_EQ(cfg.dds.deadline_s, 0.3);
}

TEST(ConfigBounds, RateWithinWhatTheExecutiveCanSchedule) {  // item 4
  expect_refused(edit(base_config(), "rate_hz = 10.0", "rate_hz = 1e-10"), "executive.rate_hz",
                 "rate_hz = 1e-10", "0.1");
  expect_refused(edit(base_config(), "rate_hz = 10.0", "rate_hz = 5000.0"), "executive.rate_hz",
                 "rate_hz = 5000.0", "1000");
}

TEST(ConfigBounds, SampleTimeoutAtLeastTwoPeriods) {  // item 11
  expect_refused(edit(base_config(), "sample_timeout_s = 1.0", "sample_timeout_s = 1e-300"),
                 "executive.sample_timeout_s", "sample_timeout_s = 1e-300");
  expect_refused(edit(base_config(), "sample_timeout_s = 1.0", "sample_timeout_s = 0.15"),
                 "executive.sample_timeout_s", "sample_timeout_s = 0.15", "2 / executive.rate_hz");
  expect_refused(edit(base_config(), "max_sample_age_s = 0.5", "max_sample_age_s = 0.05"),
                 "executive.max_sample_age_s", "max_sample_age_s = 0.05", "1 / executive.rate_hz");
}

TEST(ConfigBounds, GainsAndTorqueWithinPhysicalRanges) {  // item 11
  expect_refused(edit(base_config(), "torque_Nm = [2.0, 2.0, 2.0]", "torque_Nm = [2.0, 1e308, 2.0]"),
                 "limits.torque_Nm", "torque_Nm = [2.0, 1e308");
  expect_refused(edit(base_config(), "k1 = [4.0e-4, 4.0e-4, 4.0e-4]", "k1 = [1e300, 4.0e-4, 4.0e-4]"),
                 "stabilization.k1", "k1 = [1e300");
  // k2 = 10 1/s at 10 Hz: k2 T = 1, beyond the sampled loop's margin.
  expect_refused(edit(base_config(), "k2 = [1.2e-1, 1.2e-1, 1.2e-1]", "k2 = [1.2e-1, 10.0, 1.2e-1]"),
                 "tracking.k2", "k2 = [1.2e-1, 10.0", "0.5 · executive.rate_hz");
  expect_refused(edit(base_config(), "safe_rate_gain_per_s = 0.05", "safe_rate_gain_per_s = 6.0"),
                 "limits.safe_rate_gain_per_s", "safe_rate_gain_per_s = 6.0");
}

TEST(ConfigBounds, InertiaIsARigidBodyWithinRange) {  // item 11
  const std::string j = "inertia_kg_m2 = [[195.0, 0.0, 0.0],\n                 [0.0, 121.0, 0.0],\n                 [0.0, 0.0, 189.0]]";
  ASSERT_NE(base_config().find(j), std::string::npos);
  expect_refused(edit(base_config(), j, "inertia_kg_m2 = [[1, 0, 0], [0, 1, 0], [0, 0, 3]]"),
                 "vehicle.inertia_kg_m2", "inertia_kg_m2 = [[1, 0, 0]", "triangle inequality");
  expect_refused(edit(base_config(), j, "inertia_kg_m2 = [[1e300, 0, 0], [0, 1e300, 0], [0, 0, 1e300]]"),
                 "vehicle.inertia_kg_m2", "inertia_kg_m2 = [[1e300", "principal moment");
  expect_refused(edit(base_config(), j, "inertia_kg_m2 = [[1e-300, 0, 0], [0, 1e-300, 0], [0, 0, 1e-300]]"),
                 "vehicle.inertia_kg_m2", "inertia_kg_m2 = [[1e-300", "principal moment");
  TaskConfig cfg;
  expect_accepted(edit(base_config(), j, "inertia_kg_m2 = [[1, 0, 0], [0, 1, 0], [0, 0, 2]]"), cfg);
}

TEST(ConfigBounds, AnglesAndRangesArePhysical) {  // item 11
  expect_refused(edit(base_config(), "theta0_deg = 0.0", "theta0_deg = 1e300"),
                 "guidance.theta0_deg", "theta0_deg = 1e300");
  expect_refused(edit(base_config(), "theta0_deg = 0.0", "theta0_deg = 361.0"),
                 "guidance.theta0_deg", "theta0_deg = 361.0");
  expect_refused(edit(base_config(), "min_range_m = 1000.0", "min_range_m = 1e9"),
                 "guidance.min_range_m", "min_range_m = 1e9");
  expect_refused(edit(base_config(), "elevation_mask_deg = 5.0", "elevation_mask_deg = 75.0"),
                 "guidance.elevation_mask_deg", "elevation_mask_deg = 75.0");
}

TEST(ConfigBounds, PassPolicyNameAndPredictionBudget) {  // issue 13 item 2
  const std::string mask = "elevation_mask_deg = 5.0";
  expect_refused(edit(base_config(), mask, mask + "\npolicy = \"follow\""), "guidance.policy",
                 "policy = \"follow\"", "track");
  // A pass policy needs a ground station and navigation-based pointing.
  expect_refused(edit(edit(base_config(), mask, mask + "\npolicy = \"hold\""),
                      "use_measured_q_B = false", "use_measured_q_B = true"),
                 "guidance.policy", "policy = \"hold\"");
  // At 2 Hz one 1 s step per cycle covers 2 s of prediction per second: a 6000 s search
  // takes 3000 s, twice that exceeds 6000 s − the 300 s lead.
  const std::string slow = edit(edit(base_config(), "rate_hz = 10.0", "rate_hz = 2.0"),
                                "deadline_s = 1.0", "deadline_s = 2.0");
  const std::string pass = mask + "\npolicy = \"preposition\"\nprediction_horizon_s = 6000.0\n"
                           "prediction_step_s = 1.0\nprediction_steps_per_cycle = 1";
  expect_refused(edit(slow, mask, pass), "guidance.prediction_horizon_s",
                 "prediction_horizon_s = 6000.0", "budget cannot cover the horizon");
  TaskConfig cfg;
  expect_accepted(edit(edit(slow, mask, pass), "prediction_steps_per_cycle = 1",
                       "prediction_steps_per_cycle = 4"),
                  cfg);
  EXPECT_EQ(cfg.controller.guidance.policy, acs::PassPolicy::kPreposition);
  EXPECT_DOUBLE_EQ(cfg.controller.control_period_s, 0.5);
  expect_refused(edit(base_config(), mask, mask + "\npolicy = \"preposition\"\npreposition_lead_s = 0.5"),
                 "guidance.preposition_lead_s", "preposition_lead_s = 0.5");
}

TEST(ConfigBounds, DomainWithinTheSecurityPermissions) {  // item 13
  expect_refused(edit(base_config(), "domain_id = 0", "domain_id = 231"), "dds.domain_id",
                 "domain_id = 231", "[0, 230]");
  TaskConfig cfg;
  expect_accepted(edit(base_config(), "domain_id = 0", "domain_id = 230"), cfg);
  EXPECT_EQ(cfg.dds.domain_id, 230u);
}

TEST(ConfigBounds, ClockAheadAndResyncWindowAreOptionalAndBounded) {
  TaskConfig cfg;
  expect_accepted(base_config(), cfg);
  EXPECT_EQ(cfg.executive.max_clock_ahead_s, 0.5);
  EXPECT_EQ(cfg.executive.resync_window_s, 1.0);
  const std::string with = edit(base_config(), "initial_mode = \"STABILIZE\"",
                                "initial_mode = \"STABILIZE\"\nmax_clock_ahead_s = 0.25\n"
                                "resync_window_s = 2.5");
  expect_accepted(with, cfg);
  EXPECT_EQ(cfg.executive.max_clock_ahead_s, 0.25);
  EXPECT_EQ(cfg.executive.resync_window_s, 2.5);
  expect_refused(edit(with, "max_clock_ahead_s = 0.25", "max_clock_ahead_s = 1e-4"),
                 "executive.max_clock_ahead_s", "max_clock_ahead_s = 1e-4");
  expect_refused(edit(with, "max_clock_ahead_s = 0.25", "max_clock_ahead_s = 100"),
                 "executive.max_clock_ahead_s", "max_clock_ahead_s = 100");
  expect_refused(edit(with, "resync_window_s = 2.5", "resync_window_s = 11"),
                 "executive.resync_window_s", "resync_window_s = 11");
  expect_refused(edit(with, "resync_window_s = 2.5", "resync_window_s = 0.15"),
                 "executive.resync_window_s", "resync_window_s = 0.15", "2 / executive.rate_hz");
  // A default that no longer fits another key's value is reported at the table.
  const std::string slow = edit(edit(edit(base_config(), "rate_hz = 10.0", "rate_hz = 0.2"),
                                     "sample_timeout_s = 1.0", "sample_timeout_s = 20.0"),
                                "max_sample_age_s = 0.5", "max_sample_age_s = 10.0");
  const std::string slow_dds = edit(edit(slow, "deadline_s = 1.0", "deadline_s = 20.0"),
                                    "liveliness_lease_s = 2.0", "liveliness_lease_s = 20.0");
  expect_refused(slow_dds, "executive.resync_window_s", "[executive]", "the default");
}

// validate() protects a programmatic user with the same physical bounds as the table.
TEST(ConfigBounds, ValidateAgreesWithTheTable) {
  TaskConfig base;
  expect_accepted(base_config(), base);
  ASSERT_EQ(acs::validate(base.controller).status, Status::kOk);
  auto rejects = [&](auto change, const char* field, bool expect_reject = true) {
    ControllerParams p = base.controller;
    change(p);
    const ValidationResult v = acs::validate(p);
    if (expect_reject) {
      EXPECT_NE(v.status, Status::kOk) << field;
      EXPECT_STREQ(v.field, field);
    } else {
      EXPECT_EQ(v.status, Status::kOk) << field << ": " << v.field;
    }
  };
  rejects([](ControllerParams& p) { p.J_B = Vec3(1, 1, 3).asDiagonal(); }, "J_B");
  rejects([](ControllerParams& p) { p.J_B = Vec3(1, 1, 2).asDiagonal(); }, "J_B", false);
  rejects([](ControllerParams& p) { p.J_B = Vec3(1e300, 1e300, 1e300).asDiagonal(); }, "J_B");
  rejects([](ControllerParams& p) { p.J_B = Vec3(0.9e-4, 1e-4, 1e-4).asDiagonal(); }, "J_B");
  rejects([](ControllerParams& p) { p.J_B = Vec3(1e-4, 1e-4, 1e-4).asDiagonal(); }, "J_B", false);
  rejects([](ControllerParams& p) { p.J_B = Vec3(1e6, 1e6, 1e6).asDiagonal(); }, "J_B", false);
  rejects([](ControllerParams& p) { p.J_B = Vec3(1e6, 1e6, 1.1e6).asDiagonal(); }, "J_B");
  rejects([](ControllerParams& p) { p.torque_limit_B_Nm = Vec3(1, 1e308, 1); }, "torque_limit_B_Nm");
  rejects([](ControllerParams& p) { p.torque_limit_B_Nm = Vec3(1, 1e4, 1); }, "torque_limit_B_Nm", false);
  rejects([](ControllerParams& p) { p.stabilization.k1 = Vec3(1e300, 1, 1); }, "stabilization.k1");
  rejects([](ControllerParams& p) { p.stabilization.k2 = Vec3(1, 100.5, 1); }, "stabilization.k2");
  rejects([](ControllerParams& p) { p.tracking.k1 = Vec3(100, 1, 1); }, "tracking.k1", false);
  rejects([](ControllerParams& p) { p.tracking.k2 = Vec3(1, 1, 1e300); }, "tracking.k2");
  rejects([](ControllerParams& p) { p.spin_damping_per_s = 101; }, "spin_damping_per_s");
  rejects([](ControllerParams& p) { p.safe_rate_gain_per_s = 1e300; }, "safe_rate_gain_per_s");
  const double deg = 3.14159265358979323846 / 180.0;
  rejects([](ControllerParams& p) { p.guidance.earth.theta0_rad = 1e300; }, "guidance.earth.theta0_rad");
  rejects([&](ControllerParams& p) { p.guidance.earth.theta0_rad = 360.0 * deg; },
          "guidance.earth.theta0_rad", false);
  rejects([&](ControllerParams& p) { p.guidance.earth.theta0_rad = -361.0 * deg; },
          "guidance.earth.theta0_rad");
  rejects([](ControllerParams& p) { p.guidance.min_range_m = 1e9; }, "guidance.min_range_m");
  rejects([](ControllerParams& p) { p.guidance.min_range_m = 0.5; }, "guidance.min_range_m");
  rejects([](ControllerParams& p) { p.guidance.min_range_m = 1e5; }, "guidance.min_range_m", false);
  {
    const double d = 3.14159265358979323846 / 180.0;
    rejects([d](ControllerParams& p) { p.guidance.elevation_mask_rad = 61.0 * d; },
            "guidance.elevation_mask_rad");
    rejects([d](ControllerParams& p) { p.guidance.elevation_mask_rad = -6.0 * d; },
            "guidance.elevation_mask_rad");
    rejects([d](ControllerParams& p) { p.guidance.elevation_mask_rad = 60.0 * d; },
            "guidance.elevation_mask_rad", false);
  }
  // The table states the same bounds.
  auto row = [](const char* field) { return acs::task::task_config_row_for_field(field); };
  EXPECT_EQ(row("J_B")->min, 1e-4);
  EXPECT_EQ(row("J_B")->max, 1e6);
  EXPECT_EQ(row("torque_limit_B_Nm")->max, 1e4);
  for (const char* g : {"stabilization.k1", "stabilization.k2", "tracking.k1", "tracking.k2",
                        "spin_damping_per_s", "safe_rate_gain_per_s"}) {
    EXPECT_EQ(row(g)->max, 100.0) << g;
  }
  EXPECT_EQ(row("guidance.earth.theta0_rad")->max, 360.0);
  EXPECT_EQ(row("guidance.min_range_m")->min, 1.0);
  EXPECT_EQ(row("guidance.min_range_m")->max, 1e5);
}

// ---------------------------------------------------------------------------------------------
// Files that are not regular files are refused before a byte is read (items 7, 8, 13).
struct Timed {
  bool ok;
  ConfigError err;
  double seconds;
};
Timed load(const std::string& path) {
  Timed t{};
  TaskConfig cfg;
  const auto t0 = std::chrono::steady_clock::now();
  t.ok = acs::task::load_task_config(path.c_str(), cfg, t.err);
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return t;
}

TEST(ConfigFiles, ADirectoryIsRefusedWithTheReason) {
  const Timed t = load(std::string(ACS_SOURCE_DIR) + "/config");
  EXPECT_FALSE(t.ok);
  EXPECT_NE(std::string(t.err.message).find("is a directory, not a regular file"), std::string::npos)
      << t.err.message;
  EXPECT_EQ(std::string(t.err.message).find("read error"), std::string::npos) << t.err.message;
}

TEST(ConfigFiles, AFifoIsRefusedWithoutBlocking) {
  const std::string fifo = ::testing::TempDir() + "/acs_config_fifo_" + std::to_string(::getpid());
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const Timed t = load(fifo);  // no writer: a blocking open would hang here
  ::unlink(fifo.c_str());
  EXPECT_FALSE(t.ok);
  EXPECT_NE(std::string(t.err.message).find("FIFO"), std::string::npos) << t.err.message;
  EXPECT_LT(t.seconds, 1.0);
}

TEST(ConfigFiles, ADeviceIsRefusedBeforeReading) {
  const Timed t = load("/dev/zero");
  EXPECT_FALSE(t.ok);
  EXPECT_NE(std::string(t.err.message).find("/dev/zero: is a character device"), std::string::npos)
      << t.err.message;
  EXPECT_LT(t.seconds, 1.0);
}

TEST(ConfigFiles, AnOversizedFileIsRefusedByItsSize) {
  const std::string big = ::testing::TempDir() + "/acs_config_big_" + std::to_string(::getpid());
  {
    std::ofstream f(big);
    f << base_config() << std::string(acs::task::kMaxConfigBytes, '#');
  }
  const Timed t = load(big);
  ::unlink(big.c_str());
  EXPECT_FALSE(t.ok);
  EXPECT_NE(std::string(t.err.message).find("larger than the limit of 1048576 bytes"),
            std::string::npos)
      << t.err.message;
}

TEST(ConfigFiles, AMissingFileSaysCannotOpen) {
  const Timed t = load("/nonexistent/acs.toml");
  EXPECT_FALSE(t.ok);
  EXPECT_EQ(std::string(t.err.message).rfind("/nonexistent/acs.toml: cannot open: ", 0), 0u)
      << t.err.message;
}

}  // namespace
