// SPDX-License-Identifier: Apache-2.0
// The scenario loader without the command line: config/scenarios/*.toml, the schema's forms
// and defaults, the epoch → Earth rotation angle conversion, and bad files reported as
// FILE:LINE:COLUMN: key: reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "acs_sim/scenario.hpp"
#include "scenario_test_support.hpp"

namespace {

using namespace scenario_test;
using acs::sim::ScenarioSpec;
using acs::sim::Vec3;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

const std::string kSource = ACS_SOURCE_DIR;
const std::string kScenarios = kSource + "/config/scenarios";

ScenarioSpec load_ok(const std::string& file) {
  ScenarioSpec spec;
  std::string err;
  EXPECT_TRUE(acs::sim::load_scenario(kScenarios + "/" + file, spec, err)) << err;
  return spec;
}

// A small valid scenario; tests edit single lines (see scenario_test_support.hpp).
std::vector<std::string> base_lines() { return scenario_lines("unit", "../acs.toml"); }

bool parse(const std::vector<std::string>& lines, ScenarioSpec& spec, std::string& err) {
  return acs::sim::parse_scenario(join(lines), "unit.toml", kScenarios, spec, err);
}

// Expects a failure at `line` (and `column` when > 0) naming `key`.
void expect_error(const std::vector<std::string>& lines, int line, int column,
                  const std::string& key, const std::string& reason_part = "") {
  ScenarioSpec spec;
  std::string err;
  ASSERT_FALSE(parse(lines, spec, err)) << join(lines);
  std::string where = "unit.toml:" + std::to_string(line) + ":";
  if (column > 0) {
    where += std::to_string(column) + ":";
  }
  EXPECT_EQ(err.rfind(where, 0), 0u) << "expected " << where << " in: " << err;
  EXPECT_NE(err.find(" " + key + ": "), std::string::npos) << "expected key " << key << " in: " << err;
  if (!reason_part.empty()) {
    EXPECT_NE(err.find(reason_part), std::string::npos) << err;
  }
}

// ---------------------------------------------------------------------------------------------
TEST(ScenarioFiles, Example1HasThePapersData) {
  const ScenarioSpec s = load_ok("example1.toml");
  EXPECT_EQ(s.name, "example1");
  EXPECT_EQ(s.sim.name, "example1");
  EXPECT_EQ(s.controller_config_path, kSource + "/config/acs.toml");
  EXPECT_DOUBLE_EQ(s.sim.duration_s, 1500.0);
  EXPECT_DOUBLE_EQ(s.sim.control_period_s, 0.1);
  EXPECT_DOUBLE_EQ(s.sim.psi_threshold_deg, 0.1);
  EXPECT_EQ(s.sim.e_B, s.task.controller.e_B);
  EXPECT_TRUE(s.sim.commands.empty());
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_EQ(s.sim.plant.theta0_rad, 0.0);
  EXPECT_FALSE(s.sim.plant.j2);
  EXPECT_EQ(s.sim.target.kind, acs::sim::TargetSpec::Kind::kGroundStation);
  EXPECT_DOUBLE_EQ(s.sim.target.lat_rad, 45.0 * kDeg);
  EXPECT_DOUBLE_EQ(s.sim.target.lon_rad, 60.0 * kDeg);
  EXPECT_EQ(s.sim.target.height_m, 0.0);
  // Exactly what tests/scenario/test_examples.cpp builds in code.
  Vec3 r, v;
  acs::sim::kepler_to_cartesian({7028.0e3, 0.001, 1.439897, 1.523599, 0.0, 1.23}, s.sim.plant.mu, r,
                                v);
  EXPECT_EQ(s.sim.initial.r_I_m, r);
  EXPECT_EQ(s.sim.initial.v_I_m_s, v);
  EXPECT_EQ(s.sim.initial.lambda_IB.coeffs(),
            acs::sim::Quat(0.670900566645541, -0.077273729904976, -0.1628015368791540,
                           -0.719316939833235)
                .coeffs());
  EXPECT_EQ(s.sim.initial.omega_BI_B, Vec3(0.0, 0.001, 0.0));
  EXPECT_EQ(s.sim.plant.J_B, Vec3(195.0, 121.0, 189.0).asDiagonal().toDenseMatrix());
  // Ideal sensors and actuator by default.
  EXPECT_EQ(s.sim.sensors.gyro.noise_sigma_rad_s, 0.0);
  EXPECT_EQ(s.sim.sensors.navigation.timing.dropout_probability, 0.0);
  EXPECT_EQ(s.sim.actuator.torque_limit_Nm, acs::sim::ActuatorConfig{}.torque_limit_Nm);
}

TEST(ScenarioFiles, Example2CommandsTheReorientation) {
  const ScenarioSpec s = load_ok("example2.toml");
  EXPECT_EQ(s.controller_config_path, kSource + "/config/acs-example2.toml");
  EXPECT_EQ(s.sim.target.kind, acs::sim::TargetSpec::Kind::kInertialDirection);
  EXPECT_LT((s.sim.target.q_I - s.task.controller.guidance.q_I).norm(), 1e-15);
  // ERRATA: ω(t0) = q̇_B(t0) × q_B(t0).
  const Vec3 q0(-0.162161484770419, 0.635129976541619, -0.755191078969618);
  const Vec3 qd0 = Vec3(0.296186315679564, -0.828484883752114, -0.760371266945204) * 1e-4;
  EXPECT_LT((s.sim.initial.omega_BI_B - qd0.cross(q0)).norm(), 1e-18);
  ASSERT_EQ(s.sim.commands.size(), 1u);
  const acs::sim::TimedCommand& c = s.sim.commands[0];
  EXPECT_EQ(c.kind, acs::sim::TimedCommand::Kind::kReorient);
  EXPECT_EQ(c.t_s, 0.0);
  EXPECT_EQ(c.t1_s, 1000.0);
  EXPECT_LT((c.q_B_t1 - Vec3(0.25, 0.433012701892219, -0.866025403784439)).norm(), 1e-15);
  EXPECT_EQ(c.q_B_dot_t1, Vec3::Zero());
  EXPECT_TRUE(s.warnings.empty());
}

TEST(ScenarioFiles, RealisticHasNoisySensorsAndASmallActuator) {
  const ScenarioSpec s = load_ok("realistic.toml");
  EXPECT_EQ(s.controller_config_path, kSource + "/config/acs-realistic.toml");
  EXPECT_EQ(s.sim.seed, 42u);
  EXPECT_TRUE(s.sim.plant.j2);
  EXPECT_NE(s.sim.plant.J_B, s.task.controller.J_B);  // a model error on purpose
  EXPECT_GT(s.sim.sensors.gyro.noise_sigma_rad_s, 0.0);
  EXPECT_GT(s.sim.sensors.gyro.bias_rad_s.norm(), 0.0);
  EXPECT_NEAR(s.sim.sensors.star_tracker.noise_sigma_rad.x(), 5.0 / 3600.0 * kDeg, 1e-8);
  EXPECT_EQ(s.sim.sensors.star_tracker.noise_sigma_rad.x(),
            s.sim.sensors.star_tracker.noise_sigma_rad.z());  // a scalar applies to every axis
  EXPECT_LT(s.sim.sensors.direction.fov_half_angle_rad, kPi);
  EXPECT_DOUBLE_EQ(s.sim.sensors.navigation.position_sigma_m, 10.0);
  EXPECT_DOUBLE_EQ(s.sim.sensors.navigation.velocity_sigma_m_s, 0.05);
  EXPECT_GE(s.sim.sensors.gyro.timing.latency_s, s.sim.control_period_s);
  EXPECT_EQ(s.sim.actuator.torque_limit_Nm, Vec3::Constant(0.01));
  EXPECT_DOUBLE_EQ(s.sim.actuator.lag_time_constant_s, 0.2);
  // The controller knows the actuator's limit (it reports its own saturation).
  EXPECT_EQ(s.task.controller.torque_limit_B_Nm, Vec3::Constant(0.01));
}

TEST(ScenarioFiles, ARelativeControllerConfigIsResolvedFromTheScenarioDirectory) {
  ScenarioSpec s;
  std::string err;
  ASSERT_TRUE(parse(base_lines(), s, err)) << err;
  EXPECT_EQ(s.controller_config_path, kSource + "/config/acs.toml");
  EXPECT_EQ(s.sim.seed, 3u);
  EXPECT_EQ(s.theta0_source, "scenario earth.theta0_deg");
}

// ---------------------------------------------------------------------------------------------
TEST(EarthRotationAngle, MatchesTheIau2000Formula) {
  // ERA = 2π (0.7790572732640 + 1.00273781191135448 Du), Du = JD(UT1) − 2451545.0.
  const struct {
    const char* iso;
    double jd;
  } cases[] = {{"2000-01-01T12:00:00Z", 2451545.0},
               {"2024-03-20T12:00:00Z", 2460390.0},
               {"2024-03-20 18:00:00", 2460390.25},
               {"2010-07-01T00:00:00.000+00:00", 2455378.5}};
  for (const auto& c : cases) {
    double era = 0.0;
    std::string why;
    ASSERT_TRUE(acs::sim::earth_rotation_angle_utc(c.iso, era, why)) << c.iso << ": " << why;
    const double du = c.jd - 2451545.0;
    // Split the product as ERFA does so the reference keeps its digits.
    const double f = std::fmod(du, 1.0);  // the fraction of JD (2451545.0 is integral)
    double ref = 2.0 * kPi * (f + 0.7790572732640 + 0.00273781191135448 * du);
    ref = std::fmod(ref, 2.0 * kPi);
    ref = ref < 0.0 ? ref + 2.0 * kPi : ref;
    EXPECT_NEAR(std::remainder(era - ref, 2.0 * kPi), 0.0, 1e-9) << c.iso;
    EXPECT_GE(era, 0.0);
    EXPECT_LT(era, 2.0 * kPi);
  }
  double a = 0.0, b = 0.0;
  std::string why;
  ASSERT_TRUE(acs::sim::earth_rotation_angle_utc("2024-03-20T12:00:00Z", a, why));
  ASSERT_TRUE(acs::sim::earth_rotation_angle_utc("2024-03-20T12:00:01.5Z", b, why));
  EXPECT_NEAR(b - a, 1.5 * 1.00273781191135448 * 2.0 * kPi / 86400.0, 1e-10);
}

TEST(EarthRotationAngle, RejectsBadTimes) {
  for (const char* bad : {"2024-13-01T00:00:00Z", "2024-02-30T00:00:00Z", "2024-03-20T25:00:00Z",
                          "2024-03-20T12:00:00+02:00", "yesterday", "2024-03-20", ""}) {
    double era = 0.0;
    std::string why;
    EXPECT_FALSE(acs::sim::earth_rotation_angle_utc(bad, era, why)) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
}

TEST(ScenarioEarth, AnEpochThatAgreesWithTheControllerLoads) {
  double era = 0.0;
  std::string why;
  ASSERT_TRUE(acs::sim::earth_rotation_angle_utc("2024-03-20T12:00:00Z", era, why));
  // A controller config with theta0_deg = that angle.
  std::ifstream in(kSource + "/config/acs.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string key = "theta0_deg = 0.0";
  const std::size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  char deg[64];
  std::snprintf(deg, sizeof deg, "theta0_deg = %.17g", era / kDeg);
  text.replace(at, key.size(), deg);
  const std::string dir = ::testing::TempDir();
  const std::string ctrl = dir + "/acs_epoch_controller.toml";
  std::ofstream(ctrl) << text;

  for (const char* epoch : {"epoch_utc = \"2024-03-20T12:00:00Z\"", "epoch_utc = 2024-03-20T12:00:00Z"}) {
    auto lines = with(with(base_lines(), 3, "controller_config = \"" + ctrl + "\""), 20, epoch);
    ScenarioSpec s;
    std::string err;
    ASSERT_TRUE(parse(lines, s, err)) << epoch << ": " << err;
    EXPECT_NEAR(s.sim.plant.theta0_rad, era, 1e-12);
    EXPECT_NE(s.theta0_source.find("epoch_utc"), std::string::npos);
  }
  // The same epoch against acs.toml (θ0 = 0) is refused, naming both values.
  auto lines = with(base_lines(), 20, "epoch_utc = \"2024-03-20T12:00:00Z\"");
  expect_error(lines, 20, 13, "earth.epoch_utc", "guidance.theta0_deg = 0 deg");
  ScenarioSpec s;
  std::string err;
  parse(lines, s, err);
  char era_deg[32];
  std::snprintf(era_deg, sizeof era_deg, "%.6f", era / kDeg);
  EXPECT_NE(err.find(std::string(era_deg).substr(0, 8)), std::string::npos) << err;
}

TEST(ScenarioEarth, WithoutAnEarthSectionTheControllersAngleIsUsed) {
  auto lines = base_lines();
  lines[18] = "";
  lines[19] = "";
  ScenarioSpec s;
  std::string err;
  ASSERT_TRUE(parse(lines, s, err)) << err;
  EXPECT_EQ(s.sim.plant.theta0_rad, s.task.controller.guidance.earth.theta0_rad);
  EXPECT_EQ(s.theta0_source, "controller guidance.theta0_deg");
  // θ0 = 360° is the same angle as 0°.
  ASSERT_TRUE(parse(with(base_lines(), 20, "theta0_deg = 360.0"), s, err)) << err;
  expect_error(with(base_lines(), 20, "theta0_deg = 1e-5"), 20, 14, "earth.theta0_deg",
               "1e-9 rad");
}

TEST(ScenarioOrbit, TheStateVectorFormLoads) {
  auto lines = base_lines();
  for (int l = 12; l <= 17; ++l) {
    lines[static_cast<std::size_t>(l - 1)] = "";
  }
  lines[11] = "r_I_m = [7.0e6, 0.0, 0.0]";
  lines[12] = "v_I_m_s = [0.0, 7.546e3, 0.0]";
  lines[13] = "j2 = true";
  ScenarioSpec s;
  std::string err;
  ASSERT_TRUE(parse(lines, s, err)) << err;
  EXPECT_EQ(s.sim.initial.r_I_m, Vec3(7.0e6, 0.0, 0.0));
  EXPECT_EQ(s.sim.initial.v_I_m_s, Vec3(0.0, 7.546e3, 0.0));
  EXPECT_TRUE(s.sim.plant.j2);
}

TEST(ScenarioTarget, AMismatchWithTheControllersTargetIsAWarning) {
  ScenarioSpec s;
  std::string err;
  ASSERT_TRUE(parse(with(base_lines(), 24, "lat_deg = 46.0"), s, err)) << err;
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("ground station"), std::string::npos);
}

TEST(ScenarioSensors, EveryFieldIsRead) {
  auto lines = plus(base_lines(),
                    {"[sensors.gyro]", "rate_hz = 20.0", "latency_s = 0.1",
                     "dropout_probability = 0.01", "noise_sigma_rad_s = 1e-5",
                     "bias_rad_s = [1e-6, 2e-6, 3e-6]", "bias_walk_sigma_rad_s_sqrt_s = 1e-8",
                     "quantization_rad_s = 1e-7", "[sensors.star_tracker]", "rate_hz = 4.0",
                     "latency_s = 0.2", "dropout_probability = 0.02",
                     "noise_sigma_rad = [1e-5, 2e-5, 3e-5]", "[sensors.direction]",
                     "rate_hz = 2.0", "latency_s = 0.3", "dropout_probability = 0.03",
                     "noise_sigma_rad = 1e-4", "boresight_B = [0.0, 1.0, 0.0]",
                     "fov_half_angle_rad = 0.5", "[sensors.navigation]", "rate_hz = 1.0",
                     "latency_s = 0.4", "dropout_probability = 0.04", "position_sigma_m = 10",
                     "velocity_sigma_m_s = 0.05", "[actuator]", "torque_limit_Nm = [0.1, 0.2, 0.3]",
                     "lag_time_constant_s = 0.2", "command_timeout_s = 0.5", "[integrator]",
                     "abs_tol = 1e-10", "rel_tol = 1e-11", "max_step_s = 1.0", "[vehicle]",
                     "inertia_kg_m2 = [[200, 1, 0], [1, 120, 0], [0, 0, 190]]"});
  ScenarioSpec s;
  std::string err;
  ASSERT_TRUE(parse(lines, s, err)) << err;
  const acs::sim::SensorConfig& c = s.sim.sensors;
  EXPECT_EQ(c.gyro.timing.rate_hz, 20.0);
  EXPECT_EQ(c.gyro.timing.latency_s, 0.1);
  EXPECT_EQ(c.gyro.timing.dropout_probability, 0.01);
  EXPECT_EQ(c.gyro.noise_sigma_rad_s, 1e-5);
  EXPECT_EQ(c.gyro.bias_rad_s, Vec3(1e-6, 2e-6, 3e-6));
  EXPECT_EQ(c.gyro.bias_walk_sigma_rad_s_sqrt_s, 1e-8);
  EXPECT_EQ(c.gyro.quantization_rad_s, 1e-7);
  EXPECT_EQ(c.star_tracker.timing.rate_hz, 4.0);
  EXPECT_EQ(c.star_tracker.timing.latency_s, 0.2);
  EXPECT_EQ(c.star_tracker.timing.dropout_probability, 0.02);
  EXPECT_EQ(c.star_tracker.noise_sigma_rad, Vec3(1e-5, 2e-5, 3e-5));
  EXPECT_EQ(c.direction.timing.rate_hz, 2.0);
  EXPECT_EQ(c.direction.timing.latency_s, 0.3);
  EXPECT_EQ(c.direction.timing.dropout_probability, 0.03);
  EXPECT_EQ(c.direction.noise_sigma_rad, 1e-4);
  EXPECT_EQ(c.direction.boresight_B, Vec3::UnitY());
  EXPECT_EQ(c.direction.fov_half_angle_rad, 0.5);
  EXPECT_EQ(c.navigation.timing.rate_hz, 1.0);
  EXPECT_EQ(c.navigation.timing.latency_s, 0.4);
  EXPECT_EQ(c.navigation.timing.dropout_probability, 0.04);
  EXPECT_EQ(c.navigation.position_sigma_m, 10.0);
  EXPECT_EQ(c.navigation.velocity_sigma_m_s, 0.05);
  EXPECT_EQ(s.sim.actuator.torque_limit_Nm, Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(s.sim.actuator.lag_time_constant_s, 0.2);
  EXPECT_EQ(s.sim.actuator.command_timeout_s, 0.5);
  EXPECT_EQ(s.sim.plant.abs_tol, 1e-10);
  EXPECT_EQ(s.sim.plant.rel_tol, 1e-11);
  EXPECT_EQ(s.sim.plant.max_step_s, 1.0);
  EXPECT_EQ(s.sim.plant.J_B(0, 1), 1.0);
}

TEST(ScenarioCommands, AllModesLoadInOrder) {
  auto lines = plus(base_lines(), {"[[command]]", "t_s = 1.0", "mode = \"SAFE\"", "[[command]]",
                                   "t_s = 2.0", "mode = \"STABILIZE\"", "[[command]]", "t_s = 3.0",
                                   "mode = \"REORIENT\"", "t1_s = 100.0",
                                   "q_B_t1 = [0.0, 0.0, 1.0]", "[[command]]", "t_s = 200.0",
                                   "mode = \"STANDBY\""});
  ScenarioSpec s;
  std::string err;
  ASSERT_TRUE(parse(lines, s, err)) << err;
  ASSERT_EQ(s.sim.commands.size(), 4u);
  EXPECT_EQ(s.sim.commands[0].kind, acs::sim::TimedCommand::Kind::kSafe);
  EXPECT_EQ(s.sim.commands[1].kind, acs::sim::TimedCommand::Kind::kStabilize);
  EXPECT_EQ(s.sim.commands[2].kind, acs::sim::TimedCommand::Kind::kReorient);
  EXPECT_EQ(s.sim.commands[2].q_B_dot_t1, Vec3::Zero());  // optional, default 0
  EXPECT_EQ(s.sim.commands[3].kind, acs::sim::TimedCommand::Kind::kStandby);
  EXPECT_STREQ(acs::sim::command_mode_name(s.sim.commands[2].kind), "REORIENT");
}

// ---------------------------------------------------------------------------------------------
TEST(ScenarioErrors, SyntaxMissingTypeValueUnknown) {
  expect_error(with(base_lines(), 13, "e = = 0.001"), 13, 0, "syntax");
  expect_error(with(base_lines(), 4, "# no duration"), 1, 1, "scenario.duration_s",
               "missing required key");
  expect_error(with(base_lines(), 4, "duration_s = \"long\""), 4, 14, "scenario.duration_s",
               "expected a number, got a string");
  expect_error(with(base_lines(), 4, "duration_s = -1.0"), 4, 14, "scenario.duration_s");
  expect_error(with(base_lines(), 4, "duration_s = 0.01"), 4, 14, "scenario.duration_s",
               "control period");
  expect_error(with(base_lines(), 5, "sead = 3"), 5, 8, "scenario.sead", "unknown key");
  expect_error(with(base_lines(), 5, "seed = -3"), 5, 8, "scenario.seed");
  expect_error(with(base_lines(), 5, "seed = 3.5"), 5, 8, "scenario.seed", "integer");
  expect_error(with(base_lines(), 2, "name = \"a/b\""), 2, 8, "scenario.name");
  expect_error(plus(base_lines(), {"[thrusters]", "count = 4"}), 26, 1, "thrusters",
               "unknown section");
  expect_error(plus(base_lines(), {"[sensors.lidar]", "rate_hz = 1"}), 26, 1, "sensors.lidar",
               "unknown section");
  expect_error(plus(base_lines(), {"[sensors]", "gyro = 1"}), 27, 8, "sensors.gyro");
  expect_error(plus(base_lines(), {"[[scenario]]", "name = \"x\""}), 26, 0, "syntax");
  expect_error(with(base_lines(), 9, "omega_BI_B = [0.0, \"x\", 0.0]"), 9, 20,
               "initial.omega_BI_B", "expected a number");
  expect_error(with(base_lines(), 9, "omega_BI_B = [0.0, 0.001]"), 9, 14, "initial.omega_BI_B",
               "array of 3");
  expect_error(with(base_lines(), 9, "omega_BI_B = [0.0, inf, 0.0]"), 9, 20, "initial.omega_BI_B",
               "finite");
}

TEST(ScenarioErrors, MissingSections) {
  auto lines = base_lines();
  lines.resize(21);  // no [target]
  expect_error(lines, 1, 1, "target", "missing required section");
  auto no_orbit = base_lines();
  for (int l = 11; l <= 17; ++l) {
    no_orbit[static_cast<std::size_t>(l - 1)] = "";
  }
  expect_error(no_orbit, 1, 1, "orbit", "missing required section");
}

TEST(ScenarioErrors, BadValues) {
  expect_error(with(base_lines(), 8, "lambda_IB = [1.0, 0.1, 0.0, 0.0]"), 8, 13,
               "initial.lambda_IB", "unit quaternion");
  expect_error(with(base_lines(), 12, "a_m = 7028.0"), 12, 7, "orbit.a_m", "inside the Earth");
  expect_error(with(base_lines(), 13, "e = 1.0"), 13, 5, "orbit.e");
  expect_error(with(base_lines(), 14, "i_rad = 82.5"), 14, 9, "orbit.i_rad", "radians");
  expect_error(with(base_lines(), 24, "lat_deg = 95.0"), 24, 11, "target.lat_deg");
  expect_error(with(base_lines(), 23, "kind = \"moon\""), 23, 8, "target.kind", "ground_station");
  expect_error(with(base_lines(), 25, "q_I = [1.0, 0.0, 0.0]"), 25, 7, "target.q_I",
               "only for kind = \"inertial_direction\"");
  expect_error(with(with(base_lines(), 24, "q_I = [1.0, 0.1, 0.0]"), 25, ""), 24, 7,
               "target.q_I", "only for");  // still a ground station
  auto inertial = with(with(with(base_lines(), 23, "kind = \"inertial_direction\""), 24,
                            "q_I = [1.0, 0.1, 0.0]"),
                       25, "");
  expect_error(inertial, 24, 7, "target.q_I", "unit vector");
  expect_error(plus(base_lines(), {"[sensors.gyro]", "dropout_probability = 1.5"}), 27, 23,
               "sensors.gyro.dropout_probability", "[0, 1]");
  expect_error(plus(base_lines(), {"[sensors.gyro]", "noise_sigma_rad_s = -1e-6"}), 27, 21,
               "sensors.gyro.noise_sigma_rad_s", ">= 0");
  expect_error(plus(base_lines(), {"[sensors.star_tracker]", "noise_sigma_rad = [1e-5, -1e-5, 0]"}),
               27, 0, "sensors.star_tracker.noise_sigma_rad", ">= 0");
  expect_error(plus(base_lines(), {"[sensors.direction]", "boresight_B = [0.0, 0.0, 2.0]"}), 27,
               15, "sensors.direction.boresight_B", "unit vector");
  expect_error(plus(base_lines(), {"[actuator]", "torque_limit_Nm = 0.0"}), 27, 19,
               "actuator.torque_limit_Nm", "> 0");
  expect_error(plus(base_lines(), {"[actuator]", "command_timeout_s = 0"}), 27, 21,
               "actuator.command_timeout_s");
  expect_error(plus(base_lines(), {"[vehicle]", "inertia_kg_m2 = [[1, 0, 0], [0, 1, 0], [0, 0, 5]]"}),
               27, 17, "vehicle.inertia_kg_m2");
  expect_error(plus(base_lines(), {"[vehicle]", "inertia_kg_m2 = [1, 2, 3]"}), 27, 0,
               "vehicle.inertia_kg_m2");
}

TEST(ScenarioErrors, OrbitAndEarthForms) {
  expect_error(with(base_lines(), 18, "r_I_m = [7.0e6, 0.0, 0.0]"), 18, 9, "orbit.r_I_m",
               "not both");
  auto neither = base_lines();
  for (int l = 12; l <= 17; ++l) {
    neither[static_cast<std::size_t>(l - 1)] = "";
  }
  expect_error(neither, 11, 1, "orbit", "give either");
  expect_error(with(base_lines(), 13, ""), 11, 1, "orbit.e", "Keplerian");
  expect_error(with(base_lines(), 21, "epoch_utc = \"2000-01-01T12:00:00Z\""), 21, 13,
               "earth.epoch_utc", "not both");
  expect_error(with(base_lines(), 20, ""), 19, 1, "earth", "theta0_deg or epoch_utc");
  expect_error(with(base_lines(), 20, "epoch_utc = \"2024-03-20T12:00:00+01:00\""), 20, 13,
               "earth.epoch_utc", "UTC");
  expect_error(with(base_lines(), 20, "epoch_utc = 42"), 20, 13, "earth.epoch_utc");
}

TEST(ScenarioErrors, Commands) {
  expect_error(plus(base_lines(), {"[[command]]", "t_s = 0.0", "mode = \"SAFE\"", "t1_s = 5.0"}),
               29, 8, "command[0].t1_s", "only for mode = \"REORIENT\"");
  expect_error(plus(base_lines(), {"[[command]]", "t_s = 0.0", "mode = \"SPIN\""}), 28, 8,
               "command[0].mode", "REORIENT");
  expect_error(plus(base_lines(), {"[[command]]", "t_s = 5.0", "mode = \"REORIENT\"",
                                   "t1_s = 4.0", "q_B_t1 = [0.0, 0.0, 1.0]"}),
               29, 8, "command[0].t1_s", "after the command time");
  expect_error(plus(base_lines(), {"[[command]]", "t_s = 0.0", "mode = \"REORIENT\"",
                                   "t1_s = 100.0"}),
               26, 1, "command[0].q_B_t1", "missing required key");
  expect_error(plus(base_lines(), {"[[command]]", "t_s = 0.0", "mode = \"REORIENT\"",
                                   "t1_s = 100.0", "q_B_t1 = [0.0, 0.0, 1.0]",
                                   "q_B_dot_t1 = [0.0, 5.0, 0.0]"}),
               26, 1, "command[0]", "rejected by the controller");
  expect_error(plus(base_lines(), {"[[command]]", "t_s = 5.0", "mode = \"SAFE\"", "[[command]]",
                                   "t_s = 1.0", "mode = \"STABILIZE\""}),
               30, 7, "command[1].t_s", "time order");
  expect_error(plus(base_lines(), {"[command]", "t_s = 0.0"}), 26, 1, "command",
               "array of tables");
}

TEST(ScenarioErrors, ControllerConfig) {
  expect_error(with(base_lines(), 3, "controller_config = \"no_such.toml\""), 3, 21,
               "scenario.controller_config", "no such file");
  // A bad controller configuration: the task loader's own file:line:column message.
  std::ifstream in(kSource + "/config/acs.toml");
  std::vector<std::string> ctrl;
  int bad_line = 0;
  for (std::string l; std::getline(in, l);) {
    if (bad_line == 0 && l.rfind("rate_hz = 10.0", 0) == 0) {
      l = "rate_hz = -1.0";
      bad_line = static_cast<int>(ctrl.size()) + 1;
    }
    ctrl.push_back(l);
  }
  ASSERT_GT(bad_line, 0);
  const std::string path =
      (std::filesystem::path(::testing::TempDir()) / "acs_bad_controller.toml").lexically_normal();
  std::ofstream(path) << join(ctrl);
  ScenarioSpec s;
  std::string err;
  ASSERT_FALSE(parse(with(base_lines(), 3, "controller_config = \"" + path + "\""), s, err));
  EXPECT_EQ(err.rfind(path + ":" + std::to_string(bad_line) + ":11: executive.rate_hz: ", 0), 0u)
      << err;
  EXPECT_NE(err.find("unit.toml:3:21: scenario.controller_config"), std::string::npos) << err;
}

TEST(ScenarioErrors, Files) {
  ScenarioSpec s;
  std::string err;
  EXPECT_FALSE(acs::sim::load_scenario("/nonexistent/scenario.toml", s, err));
  EXPECT_EQ(err.rfind("/nonexistent/scenario.toml: cannot open", 0), 0u) << err;
  EXPECT_FALSE(acs::sim::load_scenario(kScenarios, s, err));
  EXPECT_NE(err.find("directory"), std::string::npos) << err;
}

}  // namespace
