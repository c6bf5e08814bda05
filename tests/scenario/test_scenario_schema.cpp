// SPDX-License-Identifier: Apache-2.0
// The scenario loader's table (sim/scenario/src/scenario.cpp kRows): absurd but finite values
// that used to hang or flood the simulator (issue 12 item 7) are refused at their key, every
// key is in the generated reference, and files that are not regular files are refused before
// a byte is read (items 7, 8).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <string>
#include <vector>

#include "acs_sim/scenario.hpp"
#include "scenario_test_support.hpp"

namespace {

using namespace scenario_test;
using acs::sim::ScenarioSpec;

const std::string kSource = ACS_SOURCE_DIR;
const std::string kScenarios = kSource + "/config/scenarios";

std::vector<std::string> base_lines() { return scenario_lines("unit", "../acs.toml"); }

bool parse(const std::vector<std::string>& lines, ScenarioSpec& spec, std::string& err) {
  return acs::sim::parse_scenario(join(lines), "unit.toml", kScenarios, spec, err);
}

// Refused at `line` (1-based, the last line when 0), naming `key`, with `reason` in it.
void expect_refused(const std::vector<std::string>& lines, int line, const std::string& key,
                    const std::string& reason = "") {
  ScenarioSpec spec;
  std::string err;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_FALSE(parse(lines, spec, err)) << join(lines);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  const int l = line > 0 ? line : static_cast<int>(lines.size());
  const std::string where = "unit.toml:" + std::to_string(l) + ":";
  EXPECT_EQ(err.rfind(where, 0), 0u) << "expected " << where << " in: " << err;
  EXPECT_NE(err.find(" " + key + ": "), std::string::npos) << "expected " << key << " in: " << err;
  if (!reason.empty()) {
    EXPECT_NE(err.find(reason), std::string::npos) << err;
  }
}

TEST(ScenarioBounds, SensorRatesThatHangTheScheduleAreRefused) {
  for (const char* s : {"gyro", "star_tracker", "direction", "navigation"}) {
    expect_refused(plus(base_lines(), {std::string("[sensors.") + s + "]", "rate_hz = 1e300"}), 0,
                   std::string("sensors.") + s + ".rate_hz", "1000");
  }
  ScenarioSpec spec;
  std::string err;
  ASSERT_TRUE(parse(plus(base_lines(), {"[sensors.gyro]", "rate_hz = 1000"}), spec, err)) << err;
  expect_refused(plus(base_lines(), {"[sensors.gyro]", "latency_s = 1e6"}), 0,
                 "sensors.gyro.latency_s");
  expect_refused(plus(base_lines(), {"[sensors.gyro]", "noise_sigma_rad_s = 1e300"}), 0,
                 "sensors.gyro.noise_sigma_rad_s");
  expect_refused(plus(base_lines(), {"[sensors.navigation]", "position_sigma_m = 1e300"}), 0,
                 "sensors.navigation.position_sigma_m");
}

TEST(ScenarioBounds, IntegratorSettingsThatStallTheTruthAreRefused) {
  expect_refused(plus(base_lines(), {"[integrator]", "max_step_s = 1e-300"}), 0,
                 "integrator.max_step_s", ">= 0.001");
  expect_refused(plus(base_lines(), {"[integrator]", "abs_tol = 1e-300"}), 0,
                 "integrator.abs_tol");
  expect_refused(plus(base_lines(), {"[integrator]", "rel_tol = 1e-300"}), 0,
                 "integrator.rel_tol");
}

TEST(ScenarioBounds, TruthInertiaIsARigidBodyWithinRange) {
  expect_refused(plus(base_lines(), {"[vehicle]",
                                     "inertia_kg_m2 = [[1e-6, 0, 0], [0, 1e-6, 0], [0, 0, 1e-6]]"}),
                 0, "vehicle.inertia_kg_m2", "principal moment");
  expect_refused(plus(base_lines(), {"[vehicle]",
                                     "inertia_kg_m2 = [[1e300, 0, 0], [0, 1e300, 0], [0, 0, 1e300]]"}),
                 0, "vehicle.inertia_kg_m2", "principal moment");
  expect_refused(plus(base_lines(), {"[vehicle]", "inertia_kg_m2 = [[1, 0, 0], [0, 1, 0], [0, 0, 3]]"}),
                 0, "vehicle.inertia_kg_m2", "triangle inequality");
  // Within the range, but 2 N·m (acs.toml) on 1e-3 kg·m² is 2000 rad/s²: the run would crawl.
  expect_refused(plus(base_lines(), {"[vehicle]",
                                     "inertia_kg_m2 = [[1e-3, 0, 0], [0, 1e-3, 0], [0, 0, 1e-3]]"}),
                 0, "vehicle.inertia_kg_m2", "rad/s²");
  ScenarioSpec spec;
  std::string err;
  EXPECT_TRUE(parse(plus(base_lines(), {"[vehicle]",
                                        "inertia_kg_m2 = [[1e-3, 0, 0], [0, 1e-3, 0], [0, 0, 1e-3]]",
                                        "[actuator]", "torque_limit_Nm = 1e-3"}),
                    spec, err))
      << err;
}

TEST(ScenarioBounds, DurationIsCappedInControlSteps) {
  // 1e7 control periods of 0.1 s (acs.toml at 10 Hz) = 1e6 s.
  expect_refused(with(base_lines(), 4, "duration_s = 2e6"), 4, "scenario.duration_s",
                 "1e7 control periods");
  expect_refused(with(base_lines(), 4, "duration_s = 1e300"), 4, "scenario.duration_s");
  ScenarioSpec spec;
  std::string err;
  ASSERT_TRUE(parse(with(base_lines(), 4, "duration_s = 1e6"), spec, err)) << err;
}

TEST(ScenarioBounds, OtherAbsurdButFiniteValuesAreRefused) {
  expect_refused(with(base_lines(), 20, "theta0_deg = 1e300"), 20, "earth.theta0_deg");
  expect_refused(with(base_lines(), 12, "a_m = 1e300"), 12, "orbit.a_m");
  expect_refused(plus(base_lines(), {"[actuator]", "torque_limit_Nm = 1e308"}), 0,
                 "actuator.torque_limit_Nm");
  expect_refused(plus(base_lines(), {"[actuator]", "lag_time_constant_s = 1e300"}), 0,
                 "actuator.lag_time_constant_s");
  expect_refused(plus(base_lines(), {"[[command]]", "t_s = 1e300", "mode = \"SAFE\""}), 27,
                 "command[0].t_s");
  expect_refused(with(base_lines(), 4, "duration_s = 10.0\npsi_threshold_deg = 1e300"), 5,
                 "scenario.psi_threshold_deg");
}

TEST(ScenarioReference, EveryKeyHasARow) {
  const std::string md = acs::sim::scenario_reference_markdown();
  for (const char* row :
       {"| `scenario` | `duration_s` |", "| `orbit` | `a_m` |", "| `earth` | `epoch_utc` |",
        "| `command` | `q_B_dot_t1` |", "| `sensors.gyro` | `rate_hz` |",
        "| `sensors.navigation` | `velocity_sigma_m_s` |", "| `integrator` | `max_step_s` |",
        "| `vehicle` | `inertia_kg_m2` |", "| `actuator` | `torque_limit_Nm` |"}) {
    EXPECT_NE(md.find(row), std::string::npos) << row;
  }
}

// ---------------------------------------------------------------------------------------------
struct Timed {
  bool ok;
  std::string err;
  double seconds;
};
Timed load(const std::string& path) {
  Timed t{};
  ScenarioSpec spec;
  const auto t0 = std::chrono::steady_clock::now();
  t.ok = acs::sim::load_scenario(path, spec, t.err);
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return t;
}

TEST(ScenarioFilesRefused, ADirectory) {
  const Timed t = load(kScenarios);
  EXPECT_FALSE(t.ok);
  EXPECT_NE(t.err.find("is a directory, not a regular file"), std::string::npos) << t.err;
}

TEST(ScenarioFilesRefused, AFifoWithoutBlocking) {
  const std::string fifo = ::testing::TempDir() + "/acs_scenario_fifo_" + std::to_string(::getpid());
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const Timed t = load(fifo);
  ::unlink(fifo.c_str());
  EXPECT_FALSE(t.ok);
  EXPECT_NE(t.err.find("is a FIFO"), std::string::npos) << t.err;
  EXPECT_LT(t.seconds, 1.0);
}

TEST(ScenarioFilesRefused, DevZeroBeforeReading) {
  const Timed t = load("/dev/zero");
  EXPECT_FALSE(t.ok);
  EXPECT_EQ(t.err.rfind("/dev/zero: is a character device", 0), 0u) << t.err;
  EXPECT_LT(t.seconds, 1.0);
}

TEST(ScenarioFilesRefused, AnOversizedFileByItsSize) {
  const std::string big = ::testing::TempDir() + "/acs_scenario_big_" + std::to_string(::getpid());
  {
    std::ofstream f(big);
    f << join(base_lines()) << std::string(acs::sim::kMaxScenarioBytes, '#');
  }
  const Timed t = load(big);
  ::unlink(big.c_str());
  EXPECT_FALSE(t.ok);
  EXPECT_NE(t.err.find("larger than the limit of 4194304 bytes"), std::string::npos) << t.err;
}

}  // namespace
