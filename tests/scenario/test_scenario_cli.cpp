// SPDX-License-Identifier: Apache-2.0
// acs_sim end to end through its command line: the paper's examples and the realistic
// scenario (summary.json, telemetry.csv, plots, determinism), the options, and every kind of
// bad input (exit code 2, FILE:LINE:COLUMN: key on stderr, nothing run).
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "scenario_test_support.hpp"

namespace {

using namespace scenario_test;
namespace fs = std::filesystem;
using nlohmann::json;

const std::string kExe = ACS_SIM_EXE;
const std::string kSource = ACS_SOURCE_DIR;
const std::string kScenarios = kSource + "/config/scenarios";

struct Outcome {
  int rc = -1;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// A fresh directory per test.
fs::path temp_dir() {
  const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(t->test_suite_name()) + "." + t->name();
  for (char& c : name) {
    c = (c == '/') ? '_' : c;
  }
  const fs::path d = fs::path(::testing::TempDir()) / ("acs_sim_cli." + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs acs_sim with `args` in `cwd`; stdout/stderr captured through files.
Outcome run(const std::vector<std::string>& args, const fs::path& cwd) {
  const fs::path out = cwd / ".stdout";
  const fs::path err = cwd / ".stderr";
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(cwd.c_str()) != 0) {
      ::_exit(125);
    }
    const int fo = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int fe = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fo, STDOUT_FILENO);
    ::dup2(fe, STDERR_FILENO);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(kExe.c_str()));
    for (const std::string& a : args) {
      argv.push_back(const_cast<char*>(a.c_str()));
    }
    argv.push_back(nullptr);
    ::execv(kExe.c_str(), argv.data());
    ::_exit(127);
  }
  Outcome r;
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

json summary(const fs::path& dir) { return json::parse(slurp(dir / "summary.json")); }

std::size_t fields(const std::string& line) {
  return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
}

void expect_plots(const fs::path& dir) {
  for (const char* png : {"psi.png", "rates.png", "q_B.png", "torque.png"}) {
    ASSERT_TRUE(fs::exists(dir / png)) << dir / png;
    EXPECT_GT(fs::file_size(dir / png), 1000u) << png;
    const std::string head = slurp(dir / png).substr(0, 8);
    EXPECT_EQ(head, std::string("\x89PNG\r\n\x1a\n", 8)) << png;
  }
}

// ---------------------------------------------------------------------------------------------
TEST(AcsSimCli, Example1PointsTheAntenna) {
  const fs::path d = temp_dir();
  const Outcome r = run({"--scenario", kScenarios + "/example1.toml", "--out", "ex1", "--quiet"}, d);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;  // --quiet
  const json s = summary(d / "ex1");
  EXPECT_EQ(s["scenario"], "example1");
  EXPECT_EQ(s["status"], "ok");
  EXPECT_EQ(s["seed"], 1);
  EXPECT_NEAR(s["psi0_deg"].get<double>(), 58.769179, 1e-6);
  EXPECT_LT(s["psi_final_deg"].get<double>(), 1e-3);
  EXPECT_TRUE(s["settled"].get<bool>());
  ASSERT_TRUE(s["settle_time_s"].is_number());
  EXPECT_GT(s["settle_time_s"].get<double>(), 100.0);
  EXPECT_LT(s["settle_time_s"].get<double>(), 1000.0);
  EXPECT_TRUE(s["terminal_error_deg"].is_null());
  EXPECT_FALSE(s["has_terminal"].get<bool>());
  EXPECT_EQ(s["steps"], 15001);
  EXPECT_EQ(s["saturated_steps"], 0);
  EXPECT_EQ(s["replies_missing"], 0);
  for (const char* k : {"max_torque_Nm", "torque_energy", "wall_s", "simulated_s"}) {
    EXPECT_TRUE(s[k].is_number()) << k;
  }
  EXPECT_GT(s["max_torque_Nm"].get<double>(), 0.0);

  const std::vector<std::string> csv = lines_of(slurp(d / "ex1" / "telemetry.csv"));
  ASSERT_EQ(csv.size(), 15001u + 1u);
  const std::string& h = csv[0];
  for (const char* col :
       {"t_s", "psi_deg", "omega_BI_B_x", "omega_BI_B_y", "omega_BI_B_z", "torque_B_x",
        "torque_B_y", "torque_B_z", "torque_cmd_B_x", "q_B_x", "q_B_y", "q_B_z", "qhat_B_x",
        "qhat_B_y", "qhat_B_z", "mode", "saturated", "status", "reply_received",
        "time_to_go_s"}) {
    EXPECT_NE(("," + h + ",").find("," + std::string(col) + ","), std::string::npos) << col;
  }
  for (std::size_t i = 1; i < csv.size(); i += 1000) {
    EXPECT_EQ(fields(csv[i]), fields(h)) << csv[i];
  }
  EXPECT_EQ(csv[1].rfind("0,0,58.769178867", 0), 0u) << csv[1];
  EXPECT_NE(csv[1].find(",,,,STABILIZE,ok,0,"), std::string::npos) << csv[1];  // no q̂_B
  EXPECT_EQ(csv.back().rfind("15000,1500,", 0), 0u) << csv.back();
  expect_plots(d / "ex1");
  // The paper's geometry is below the station's horizon for the whole run (issue 13): no pass,
  // elevation −7.7° at t0 (the core's own StationVisibility gives the same, test_core_guidance).
  const json& v = s["visibility"];
  ASSERT_TRUE(v.is_object()) << s.dump();
  EXPECT_TRUE(v["passes"].empty());
  EXPECT_EQ(v["visible_s"].get<double>(), 0.0);
  EXPECT_NEAR(v["max_elevation_deg"].get<double>(), -7.7, 0.05);
  EXPECT_EQ(v["max_elevation_t_s"].get<double>(), 0.0);
  EXPECT_NE(v["note"].get<std::string>().find("no pass"), std::string::npos);
  EXPECT_NE(h.find(",elevation_deg,range_km,range_rate_m_s,visible"), std::string::npos) << h;
}

// Six hours of Example 1's orbit bring the station into view: every pass has AOS before LOS,
// rises above the mask, and the telemetry's visible column says so at each row.
TEST(AcsSimCli, PassesAreFoundAndMatchTheTelemetry) {
  const fs::path d = temp_dir();
  const Outcome r = run({"--scenario", kScenarios + "/example1.toml", "--out", "long", "--quiet",
                         "--no-plots", "--duration", "21600"}, d);
  ASSERT_EQ(r.rc, 0) << r.err;
  const json s = summary(d / "long");
  const json& v = s["visibility"];
  ASSERT_FALSE(v["passes"].empty()) << v.dump();
  const double mask = v["elevation_mask_deg"].get<double>();
  EXPECT_EQ(mask, 5.0);
  double visible_s = 0.0;
  for (const json& p : v["passes"]) {
    EXPECT_LT(p["first_visible_s"].get<double>(), p["last_visible_s"].get<double>()) << p.dump();
    EXPECT_GE(p["max_elevation_deg"].get<double>(), mask) << p.dump();
    EXPECT_LE(p["max_elevation_deg"].get<double>(), 90.0) << p.dump();
    visible_s += p["last_visible_s"].get<double>() - p["first_visible_s"].get<double>() + 0.1;
  }
  EXPECT_NEAR(v["visible_s"].get<double>(), visible_s, 1e-6);
  const std::vector<std::string> csv = lines_of(slurp(d / "long" / "telemetry.csv"));
  ASSERT_EQ(csv.size(), 216001u + 1u);
  // Columns from the end: ..., elevation_deg, range_km, range_rate_m_s, visible.
  std::size_t rows_visible = 0;
  double prev_range_km = 0.0, prev_rate = 0.0;
  for (std::size_t i = 1; i < csv.size(); ++i) {
    const std::string& line = csv[i];
    const std::size_t c3 = line.rfind(','), c2 = line.rfind(',', c3 - 1),
                      c1 = line.rfind(',', c2 - 1), c0 = line.rfind(',', c1 - 1);
    const double el = std::stod(line.substr(c0 + 1, c1 - c0 - 1));
    const double range_km = std::stod(line.substr(c1 + 1, c2 - c1 - 1));
    const double rate = std::stod(line.substr(c2 + 1, c3 - c2 - 1));
    const bool vis = line.substr(c3 + 1) == "1";
    ASSERT_EQ(vis, el >= mask) << line;
    rows_visible += vis ? 1 : 0;
    if (i > 1) {  // the range rate is the derivative of the range (trapezoid over 0.1 s)
      EXPECT_NEAR((range_km - prev_range_km) * 1e3 / 0.1, 0.5 * (rate + prev_rate), 0.5) << line;
    }
    prev_range_km = range_km;
    prev_rate = rate;
  }
  EXPECT_NEAR(static_cast<double>(rows_visible) * 0.1, v["visible_s"].get<double>(), 1e-6);
}

// A real pass through the command line: the per-pass figures in summary.json and pass.png
// (Ψ and the elevation with the AOS/LOS marks).
TEST(AcsSimCli, APassScenarioReportsItsPassAndPlotsIt) {
  const fs::path d = temp_dir();
  const Outcome r = run({"--scenario", kScenarios + "/pass-overhead.toml", "--out", "pass"}, d);
  ASSERT_EQ(r.rc, 0) << r.err;
  const json s = summary(d / "pass");
  const json& passes = s["visibility"]["passes"];
  ASSERT_EQ(passes.size(), 1u) << passes.dump();
  const json& p = passes[0];
  ASSERT_FALSE(p["aos_s"].is_null());
  ASSERT_FALSE(p["los_s"].is_null());
  EXPECT_GT(p["max_elevation_deg"].get<double>(), 80.0);
  EXPECT_LE(p["psi_aos_deg"].get<double>(), 0.1);
  EXPECT_LE(p["worst_psi_deg"].get<double>(), 0.1);
  EXPECT_GT(p["max_torque_Nm"].get<double>(), 0.0);
  EXPECT_LT(p["max_torque_Nm"].get<double>(), 0.1);
  EXPECT_EQ(p["saturated_steps"].get<std::uint64_t>(), 0u);
  EXPECT_NE(r.out.find("pass.png"), std::string::npos) << r.out;
  EXPECT_GT(fs::file_size(d / "pass" / "pass.png"), 10000u);
  const std::string gp = slurp(d / "pass" / "plots.gp");
  EXPECT_NE(gp.find("set label 'AOS' at " + std::to_string(p["aos_s"].get<double>()).substr(0, 4)),
            std::string::npos);
  EXPECT_NE(gp.find("'LOS'"), std::string::npos);
}

TEST(AcsSimCli, Example2ReachesTheTerminalDirection) {
  const fs::path d = temp_dir();
  const Outcome r = run({"--scenario", kScenarios + "/example2.toml", "--out", "ex2"}, d);
  ASSERT_EQ(r.rc, 0) << r.err;
  const json s = summary(d / "ex2");
  EXPECT_NEAR(s["psi0_deg"].get<double>(), 27.315436, 1e-6);
  ASSERT_TRUE(s["has_terminal"].get<bool>());
  ASSERT_TRUE(s["terminal_error_deg"].is_number());
  EXPECT_LT(s["terminal_error_deg"].get<double>(), 1e-3);
  EXPECT_LT(s["psi_final_deg"].get<double>(), 1e-3);
  EXPECT_EQ(s["commands_refused"], 0);
  // The stdout summary.
  for (const char* k : {"psi0", "final psi", "settle time", "peak torque", "terminal err",
                        "simulated s per wall s"}) {
    EXPECT_NE(r.out.find(k), std::string::npos) << k << " in\n" << r.out;
  }
  // q̂_B is written while the plan is active.
  const std::vector<std::string> csv = lines_of(slurp(d / "ex2" / "telemetry.csv"));
  ASSERT_EQ(csv.size(), 15002u);
  EXPECT_NE(csv[5001].find("REORIENT"), std::string::npos) << csv[5001];  // t = 500 s
  // Every field is filled but the four visibility columns at the end (an inertial target).
  const std::string& row = csv[5001];
  ASSERT_GT(row.size(), 4u);
  EXPECT_EQ(row.substr(row.size() - 4), ",,,,") << row;
  EXPECT_EQ(row.substr(0, row.size() - 4).find(",,"), std::string::npos) << row;
  EXPECT_FALSE(s.contains("visibility")) << "no station, no visibility";
  expect_plots(d / "ex2");
}

TEST(AcsSimCli, RealisticSaturatesAtTheStartAndSettles) {
  const fs::path d = temp_dir();
  const Outcome r = run({"--scenario", kScenarios + "/realistic.toml", "--out", "real", "-q"}, d);
  ASSERT_EQ(r.rc, 0) << r.err;
  const json s = summary(d / "real");
  EXPECT_GT(s["saturated_steps"].get<int>(), 0);
  EXPECT_TRUE(s["settled"].get<bool>());
  EXPECT_LT(s["psi_final_deg"].get<double>(), 0.1);
  EXPECT_LE(s["max_torque_Nm"].get<double>(), 0.01 + 1e-15);
  EXPECT_GT(s["sensors"]["gyro_dropouts"].get<int>(), 0);
  EXPECT_GT(s["sensors"]["direction_out_of_fov"].get<int>(), 0);
  const std::vector<std::string> csv = lines_of(slurp(d / "real" / "telemetry.csv"));
  ASSERT_GT(csv.size(), 2u);
  // Saturated from the first step: the column after mode and status.
  std::stringstream row(csv[1]);
  std::vector<std::string> cells;
  for (std::string c; std::getline(row, c, ',');) {
    cells.push_back(c);
  }
  std::stringstream head(csv[0]);
  std::size_t col = 0;
  for (std::string c; std::getline(head, c, ','); ++col) {
    if (c == "saturated") {
      break;
    }
  }
  ASSERT_LT(col, cells.size());
  EXPECT_EQ(cells[col], "1") << csv[1];
  expect_plots(d / "real");
}

TEST(AcsSimCli, TheSameSeedGivesByteIdenticalTelemetry) {
  const fs::path d = temp_dir();
  const std::string sc = kScenarios + "/realistic.toml";
  ASSERT_EQ(run({"--scenario", sc, "--out", "a", "-q", "--no-plots", "--duration", "200"}, d).rc, 0);
  ASSERT_EQ(run({"--scenario", sc, "--out", "b", "-q", "--no-plots", "--duration", "200"}, d).rc, 0);
  ASSERT_EQ(run({"--scenario", sc, "--out", "c", "-q", "--no-plots", "--duration", "200",
                 "--seed", "7"}, d).rc, 0);
  const std::string a = slurp(d / "a" / "telemetry.csv");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == slurp(d / "b" / "telemetry.csv"));
  EXPECT_FALSE(a == slurp(d / "c" / "telemetry.csv"));  // the seed does reach the noise
  EXPECT_EQ(summary(d / "c")["seed"], 7);
  EXPECT_FALSE(fs::exists(d / "a" / "psi.png"));       // --no-plots
  // And the noise-free example 1, twice.
  const std::string e1 = kScenarios + "/example1.toml";
  ASSERT_EQ(run({"--scenario", e1, "--out", "e", "-q", "--no-plots", "--duration", "100"}, d).rc, 0);
  ASSERT_EQ(run({"--scenario", e1, "--out", "f", "-q", "--no-plots", "--duration", "100"}, d).rc, 0);
  EXPECT_TRUE(slurp(d / "e" / "telemetry.csv") == slurp(d / "f" / "telemetry.csv"));
}

TEST(AcsSimCli, OptionsDurationAndDefaultOutputDirectory) {
  const fs::path d = temp_dir();
  const Outcome r = run({"--scenario", kScenarios + "/example1.toml", "--duration", "10",
                     "--no-plots"}, d);
  ASSERT_EQ(r.rc, 0) << r.err;
  ASSERT_TRUE(fs::exists(d / "out" / "example1" / "summary.json"));
  const json s = summary(d / "out" / "example1");
  EXPECT_EQ(s["steps"], 101);
  EXPECT_DOUBLE_EQ(s["duration_s"].get<double>(), 10.0);
  EXPECT_TRUE(r.err.empty()) << r.err;  // no progress bar when stderr is not a terminal
}

TEST(AcsSimCli, HelpDocumentsEveryOption) {
  const fs::path d = temp_dir();
  const Outcome r = run({"--help"}, d);
  EXPECT_EQ(r.rc, 0);
  for (const char* opt : {"--scenario", "--duration", "--out", "--seed", "--quiet", "--no-plots",
                          "--controller", "in-process", "dds-lockstep", "dds-realtime",
                          "--psi-scale", "Exit status"}) {
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt << " in\n" << r.out;
  }
}

TEST(AcsSimCli, CommandLineErrorsExitWith2) {
  const fs::path d = temp_dir();
  const std::string sc = kScenarios + "/example1.toml";
  // DDS modes with no acs_task on the domain: a runtime failure (1) after the connect
  // timeout, with a message that says what to check.
  // A build without DDS (ACS_WITH_DDS=OFF, e.g. the sanitizer step's) refuses them: bad input.
  for (const char* mode : {"dds-lockstep", "dds-realtime"}) {
    const Outcome r = run({"--scenario", sc, "--controller", mode, "--domain", "229",
                           "--connect-timeout", "0.5", "--out", "x", "--quiet"}, d);
#if ACS_TEST_WITH_DDS
    EXPECT_EQ(r.rc, 1) << mode;
    EXPECT_NE(r.err.find("no acs_task answered on DDS domain 229"), std::string::npos) << r.err;
#else
    EXPECT_EQ(r.rc, 2) << mode;
    EXPECT_NE(r.err.find("this build has no DDS (ACS_WITH_DDS=OFF)"), std::string::npos) << r.err;
#endif
  }
  EXPECT_EQ(run({"--scenario", sc, "--controller", "dds-lockstep", "--domain", "999"}, d).rc, 2);
  EXPECT_EQ(run({"--scenario", sc, "--controller", "telepathy", "--out", "x"}, d).rc, 2);
  EXPECT_EQ(run({"--out", "x"}, d).rc, 2);                                       // no --scenario
  EXPECT_EQ(run({"--scenario", sc, "--duration", "-5", "--out", "x"}, d).rc, 2);
  EXPECT_EQ(run({"--scenario", sc, "--seed", "many", "--out", "x"}, d).rc, 2);
  EXPECT_EQ(run({"--scenario", sc, "--bogus"}, d).rc, 2);
  const Outcome missing = run({"--scenario", "no_such.toml", "--out", "x"}, d);
  EXPECT_EQ(missing.rc, 2);
  EXPECT_NE(missing.err.find("no_such.toml: cannot open"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(d / "x"));
}

TEST(AcsSimCli, AnOutputDirectoryThatCannotBeCreatedIsARuntimeFailure) {
  const fs::path d = temp_dir();
  std::ofstream(d / "file") << "x";
  const Outcome r = run({"--scenario", kScenarios + "/example1.toml", "--out", "file/sub", "-q"}, d);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("cannot create the output directory"), std::string::npos) << r.err;
}

// ---------------------------------------------------------------------------------------------
// Bad scenarios: each is a valid base (scenario_test_support.hpp) with one line changed or
// appended.
std::vector<std::string> base_lines(const std::string& controller) {
  return scenario_lines("bad", controller);
}

struct BadCase {
  const char* name;
  int line;                // replace this line (1-based) ...
  const char* text;        // ... with this text; line 0: append `text` (lines split on '\n')
  int error_line;
  int error_column;        // 0: not checked
  const char* key;
  const char* reason;      // a part of the reason
};

const BadCase kBad[] = {
    {"missing_key", 4, "# duration_s left out", 1, 1, "scenario.duration_s", "missing required key"},
    {"wrong_type", 4, "duration_s = \"long\"", 4, 14, "scenario.duration_s", "expected a number"},
    {"negative_duration", 4, "duration_s = -10.0", 4, 14, "scenario.duration_s", "must be in"},
    {"non_unit_quaternion", 8, "lambda_IB = [1.0, 0.2, 0.0, 0.0]", 8, 13, "initial.lambda_IB",
     "unit quaternion"},
    {"probability_above_1", 0, "[sensors.gyro]\ndropout_probability = 1.5", 27, 23,
     "sensors.gyro.dropout_probability", "[0, 1]"},
    {"unknown_key", 5, "sead = 3", 5, 8, "scenario.sead", "unknown key"},
    {"unknown_section", 0, "[thrusters]\ncount = 4", 26, 1, "thrusters", "unknown section"},
    {"syntax_error", 13, "e = = 0.001", 13, 0, "syntax", ""},
    {"nonexistent_controller_config", 3, "controller_config = \"no/such/acs.toml\"", 3, 21,
     "scenario.controller_config", "no such file"},
    {"epoch_theta0_mismatch", 20, "epoch_utc = \"2024-03-20T12:00:00Z\"", 20, 13, "earth.epoch_utc",
     "disagrees with the controller's guidance.theta0_deg = 0 deg"},
    {"both_orbit_forms", 18, "r_I_m = [7.0e6, 0.0, 0.0]", 18, 9, "orbit.r_I_m", "not both"},
    {"both_earth_forms", 21, "epoch_utc = \"2000-01-01T12:00:00Z\"", 21, 13, "earth.epoch_utc",
     "not both"},
    {"missing_kepler_element", 15, "", 11, 1, "orbit.raan_rad", "missing required key"},
    {"bad_target_kind", 23, "kind = \"moon\"", 23, 8, "target.kind", "unknown value"},
    {"command_key_for_wrong_mode", 0, "[[command]]\nt_s = 1.0\nmode = \"SAFE\"\nt1_s = 5.0", 29, 8,
     "command[0].t1_s", "only for mode"},
    {"bad_actuator_limit", 0, "[actuator]\ntorque_limit_Nm = -0.01", 27, 19,
     "actuator.torque_limit_Nm", "> 0"},
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class AcsSimBadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(AcsSimBadScenario, ExitsWith2AndPointsAtTheLine) {
  const BadCase& c = GetParam();
  const fs::path d = temp_dir();
  const std::vector<std::string> base = base_lines(kSource + "/config/acs.toml");
  // line 0: append `text` (split on '\n')
  const std::vector<std::string> lines =
      c.line > 0 ? with(base, c.line, c.text) : plus(base, lines_of(c.text));
  const std::string file = std::string(c.name) + ".toml";
  std::ofstream(d / file) << join(lines);
  const Outcome r = run({"--scenario", file, "--out", "o"}, d);
  EXPECT_EQ(r.rc, 2) << r.err;
  std::string where = file + ":" + std::to_string(c.error_line) + ":";
  if (c.error_column > 0) {
    where += std::to_string(c.error_column) + ":";
  }
  EXPECT_EQ(r.err.rfind(where, 0), 0u) << "expected " << where << " at the start of: " << r.err;
  EXPECT_NE(r.err.find(std::string(" ") + c.key + ": "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(c.reason), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;  // one line
  EXPECT_FALSE(fs::exists(d / "o")) << "nothing may run for a bad scenario";
}

INSTANTIATE_TEST_SUITE_P(Cases, AcsSimBadScenario, ::testing::ValuesIn(kBad),
                         [](const ::testing::TestParamInfo<BadCase>& i) { return i.param.name; });

TEST(AcsSimBadScenario, ABadControllerConfigReportsTheTaskLoadersLine) {
  const fs::path d = temp_dir();
  std::ifstream in(kSource + "/config/acs.toml");
  std::string ctrl;
  int line = 0;
  int bad_line = 0;
  for (std::string l; std::getline(in, l);) {
    ++line;
    if (bad_line == 0 && l.rfind("k1 = [4.0e-4", 0) == 0) {
      l = "k1 = [4.0e-4, -4.0e-4, 4.0e-4]";
      bad_line = line;
    }
    ctrl += l + "\n";
  }
  ASSERT_GT(bad_line, 0);
  std::ofstream(d / "ctrl.toml") << ctrl;
  std::ofstream(d / "s.toml") << join(base_lines("ctrl.toml"));  // relative to the scenario file
  const Outcome r = run({"--scenario", "s.toml", "--out", "o"}, d);
  EXPECT_EQ(r.rc, 2);
  const std::string where = (d / "ctrl.toml").string() + ":" + std::to_string(bad_line) + ":";
  EXPECT_EQ(r.err.rfind(where, 0), 0u) << "expected " << where << " in: " << r.err;
  EXPECT_NE(r.err.find("stabilization.k1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("s.toml:3:21: scenario.controller_config"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "o"));
}

}  // namespace
