// SPDX-License-Identifier: Apache-2.0
// Fault injection across the loopback (acs_sim --fault-* against a real acs_task): for each
// fault the task never publishes a non-finite or out-of-limit torque, goes SAFE when it must
// and recovers, and counts in ControllerHealth exactly what the simulator injected.
#include <gtest/gtest.h>
#include <signal.h>
#include <time.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/process.hpp"

namespace {

namespace fs = std::filesystem;
using acs::test::ChildProcess;
using json = nlohmann::json;

const std::string kSource = ACS_SOURCE_DIR;
// The loopback XML with this test process's own discovery tag (isolation: support/process.hpp).
const std::string kUriValue = acs::test::dds_uri(kSource + "/config/cyclonedds-loopback.xml");
constexpr double kTorqueLimitNm = 2.0;  // config/acs.toml limits.torque_Nm

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(ACS_BINARY_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string replace_line(std::string text, const std::string& key_prefix, const std::string& line) {
  const std::size_t at = text.find("\n" + key_prefix);
  EXPECT_NE(at, std::string::npos) << key_prefix;
  if (at == std::string::npos) {
    return text;
  }
  const std::size_t end = text.find('\n', at + 1);
  return text.substr(0, at + 1) + line + text.substr(end);
}

// Example 1's controller with a reader history deep enough for the injector's bursts, and
// Example 1's scenario pointing at it, shortened to `duration_s`.
fs::path write_inputs(const fs::path& d, double duration_s, double sample_timeout_s = 0.0) {
  std::string cfg = acs::test::read_file(kSource + "/config/acs.toml");
  cfg = replace_line(cfg, "history_depth", "history_depth = 16");
  if (sample_timeout_s > 0.0) {
    cfg = replace_line(cfg, "sample_timeout_s", "sample_timeout_s = " + std::to_string(sample_timeout_s));
  }
  std::ofstream(d / "acs-faults.toml") << cfg;
  std::string sc = acs::test::read_file(kSource + "/config/scenarios/example1.toml");
  sc = replace_line(sc, "controller_config", "controller_config = \"acs-faults.toml\"");
  sc = replace_line(sc, "duration_s", "duration_s = " + std::to_string(duration_s));
  const fs::path p = d / "scenario.toml";
  std::ofstream(p) << sc;
  return p;
}

struct Telemetry {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) {
        return static_cast<int>(i);
      }
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

Telemetry read_csv(const fs::path& p) {
  Telemetry t;
  std::stringstream ss(acs::test::read_file(p.string()));
  std::string line;
  bool first = true;
  while (std::getline(ss, line)) {
    std::vector<std::string> row;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) {
      row.push_back(cell);
    }
    if (!line.empty() && line.back() == ',') {
      row.emplace_back();
    }
    if (first) {
      t.header = row;
      first = false;
    } else {
      t.rows.push_back(row);
    }
  }
  return t;
}

// Every commanded and applied torque finite and within the limit, on every step.
void expect_torques_bounded(const Telemetry& t) {
  const char* cols[] = {"torque_B_x", "torque_B_y", "torque_B_z",
                        "torque_cmd_B_x", "torque_cmd_B_y", "torque_cmd_B_z"};
  for (const char* c : cols) {
    const int k = t.col(c);
    for (const auto& r : t.rows) {
      const double v = std::strtod(r.at(static_cast<std::size_t>(k)).c_str(), nullptr);
      ASSERT_TRUE(std::isfinite(v)) << c << " at step " << r[0];
      ASSERT_LE(std::fabs(v), kTorqueLimitNm) << c << " at step " << r[0];
    }
  }
}

struct SimRun {
  int sim_code = -1;
  json summary;
  Telemetry telemetry;
  std::string sim_log;
};

SimRun run_with_faults(const std::string& name, int domain, double duration_s,
                    const std::vector<std::string>& fault_args) {
  SimRun out;
  const fs::path d = fresh_dir("faults_" + name);
  const fs::path scenario = write_inputs(d, duration_s);
  ChildProcess task;
  EXPECT_TRUE(task.start({ACS_TASK_EXE, "--config", (d / "acs-faults.toml").string(), "--lockstep",
                          "--domain", std::to_string(domain)},
                         {"CYCLONEDDS_URI=" + kUriValue}, (d / "task.log").string()));
  std::vector<std::string> argv = {ACS_SIM_EXE, "--scenario", scenario.string(), "--out",
                                   (d / "out").string(), "--no-plots", "--controller",
                                   "dds-lockstep", "--domain", std::to_string(domain)};
  argv.insert(argv.end(), fault_args.begin(), fault_args.end());
  ChildProcess sim;
  EXPECT_TRUE(sim.start(argv, {"CYCLONEDDS_URI=" + kUriValue}, (d / "sim.log").string()));
  EXPECT_TRUE(sim.wait(180.0, out.sim_code)) << "acs_sim did not finish";
  out.sim_log = acs::test::read_file((d / "sim.log").string());
  EXPECT_TRUE(task.signal(SIGTERM));
  int code = -1;
  EXPECT_TRUE(task.wait(10.0, code));
  EXPECT_EQ(code, 0) << acs::test::read_file((d / "task.log").string());
  const std::string s = acs::test::read_file((d / "out" / "summary.json").string());
  if (!s.empty()) {
    out.summary = json::parse(s);
  }
  out.telemetry = read_csv(d / "out" / "telemetry.csv");
  return out;
}

std::uint64_t u(const json& j, const char* a, const char* b) { return j.at(a).at(b).get<std::uint64_t>(); }

void expect_accounted(const SimRun& r) {
  ASSERT_EQ(r.sim_code, 0) << r.sim_log;
  const json& f = r.summary.at("faults");
  EXPECT_TRUE(f.at("counts_match").get<bool>()) << f.dump(2);
  for (const char* k : {"samples_received", "samples_rejected", "samples_out_of_order",
                        "samples_missing", "link_losses", "sequence_jumps",
                        "samples_other_writer", "simulator_torques_other_writer"}) {
    EXPECT_EQ(u(f, "expected_task_counts", k), u(f, "task_counts", k)) << k;
  }
  // Every in-order sample was answered; each step without a torque is an injected fault.
  EXPECT_EQ(u(f, "injected", "replies_missing_unexpected"), 0u);
  const json& inj = f.at("injected");
  EXPECT_EQ(inj.at("steps_without_torque").get<std::uint64_t>(),
            inj.at("dropped").get<std::uint64_t>() + inj.at("delayed").get<std::uint64_t>() +
                inj.at("reordered").get<std::uint64_t>() + inj.at("torques_lost").get<std::uint64_t>());
  EXPECT_EQ(r.summary.at("replies_missing").get<std::uint64_t>(),
            inj.at("steps_without_torque").get<std::uint64_t>());
  // The telemetry has every step, with its fault bits.
  ASSERT_EQ(r.telemetry.rows.size(), r.summary.at("steps").get<std::size_t>());
  expect_torques_bounded(r.telemetry);
}

struct FaultCase {
  const char* name;
  int domain;
  std::vector<std::string> args;
  const char* injected_key;  // must be > 0 after the run
};

void PrintTo(const FaultCase& c, std::ostream* os) { *os << c.name; }

class FaultKinds : public ::testing::TestWithParam<FaultCase> {};

TEST_P(FaultKinds, CountedAndBounded) {
  const FaultCase& c = GetParam();
  std::vector<std::string> args = c.args;
  args.insert(args.end(), {"--fault-seed", "7"});
  const SimRun r = run_with_faults(c.name, c.domain, 600.0, args);
  ASSERT_NO_FATAL_FAILURE(expect_accounted(r));
  EXPECT_GT(u(r.summary.at("faults"), "injected", c.injected_key), 0u);
  // Example 1 still settles through the faults (below 0.1° by 600 s; fault-free: 452 s).
  EXPECT_TRUE(r.summary.at("settled").get<bool>());
  EXPECT_LT(r.summary.at("psi_final_deg").get<double>(), 0.1);
}

INSTANTIATE_TEST_SUITE_P(
    Loopback, FaultKinds,
    ::testing::Values(
        FaultCase{"drop", 30, {"--fault-drop", "0.05"}, "dropped"},
        FaultCase{"drop_burst", 31, {"--fault-drop-burst", "0.01", "--fault-drop-burst-length", "12"},
                  "dropped_in_bursts"},
        FaultCase{"delay_jitter", 32, {"--fault-delay", "0.05", "--fault-delay-max", "4"}, "delayed"},
        FaultCase{"reorder", 33, {"--fault-reorder", "0.05"}, "reordered"},
        FaultCase{"duplicate", 34, {"--fault-duplicate", "0.05"}, "duplicated"},
        FaultCase{"corrupt", 35, {"--fault-corrupt", "0.05"}, "corrupted"},
        FaultCase{"torque_loss", 36, {"--fault-torque-loss", "0.05"}, "torques_lost"},
        // Issue 12: corrupt sequence numbers and times (far ahead, older, a year ahead, an
        // hour earlier) and a second sensor writer: each costs the glitching sample only.
        FaultCase{"glitch", 43, {"--fault-glitch", "0.05"}, "glitches"},
        FaultCase{"second_writer", 44, {"--fault-second-writer", "0.05"}, "second_writer_samples"},
        // A second controller answering samples: refused and counted by the simulator's port
        // (its marker torque is never applied: expect_accounted checks every torque's bound
        // and the counts, including the simulator's own count of refused torques).
        FaultCase{"second_controller", 45, {"--fault-second-controller", "0.05"},
                  "second_controller_torques"}),
    [](const ::testing::TestParamInfo<FaultCase>& i) { return std::string(i.param.name); });

// A burst of bad samples longer than invalid_steps_to_safe (5): the task latches SAFE, its
// telemetry shows SAFE, and it recovers to STABILIZE after valid_steps_to_recover good steps.
TEST(FaultInjection, CorruptBurstForcesSafeAndRecovers) {
  const SimRun r = run_with_faults("corrupt_burst", 37, 300.0,
                                {"--fault-corrupt-burst", "0.003", "--fault-corrupt-burst-length",
                                 "10", "--fault-seed", "3"});
  ASSERT_NO_FATAL_FAILURE(expect_accounted(r));
  const int mode = r.telemetry.col("mode");
  const int faults = r.telemetry.col("faults");
  bool saw_safe = false, recovered = false;
  for (const auto& row : r.telemetry.rows) {
    if (row.at(static_cast<std::size_t>(mode)) == "SAFE") {
      saw_safe = true;
    } else if (saw_safe && row.at(static_cast<std::size_t>(mode)) == "STABILIZE" &&
               row.at(static_cast<std::size_t>(faults)) == "0") {
      recovered = true;
    }
  }
  EXPECT_TRUE(saw_safe);
  EXPECT_TRUE(recovered);
  EXPECT_GE(r.summary.at("dds").at("task").at("safe_entries").get<std::uint64_t>(), 1u);
}

// The simulator stops sending for longer than the task's sample_timeout_s (1 s): the task
// declares the link lost once (counted), goes SAFE with zero torque, and recovers.
TEST(FaultInjection, OutageLinkLossSafeAndRecovery) {
  const SimRun r = run_with_faults("outage", 38, 200.0,
                                {"--fault-outage-at", "100", "--fault-outage", "2.5"});
  ASSERT_NO_FATAL_FAILURE(expect_accounted(r));
  EXPECT_EQ(r.summary.at("dds").at("task").at("link_losses").get<std::uint64_t>(), 1u);
  const int mode = r.telemetry.col("mode");
  const int t = r.telemetry.col("t_s");
  bool safe_after = false, stabilize_after_safe = false;
  for (const auto& row : r.telemetry.rows) {
    if (std::strtod(row.at(static_cast<std::size_t>(t)).c_str(), nullptr) < 100.0) {
      EXPECT_EQ(row.at(static_cast<std::size_t>(mode)), "STABILIZE");
      continue;
    }
    if (row.at(static_cast<std::size_t>(mode)) == "SAFE") {
      safe_after = true;
    } else if (safe_after && row.at(static_cast<std::size_t>(mode)) == "STABILIZE") {
      stabilize_after_safe = true;
    }
  }
  EXPECT_TRUE(safe_after);
  EXPECT_TRUE(stabilize_after_safe);
}

// Everything at once, the CLI's table included.
TEST(FaultInjection, AllFaultsTogether) {
  const SimRun r = run_with_faults(
      "all", 39, 600.0,
      {"--fault-drop", "0.02", "--fault-drop-burst", "0.002", "--fault-delay", "0.02",
       "--fault-reorder", "0.02", "--fault-duplicate", "0.02", "--fault-corrupt", "0.02",
       "--fault-corrupt-burst", "0.001", "--fault-torque-loss", "0.02", "--fault-outage-at", "300",
       "--fault-outage", "1.5", "--fault-seed", "11"});
  ASSERT_NO_FATAL_FAILURE(expect_accounted(r));
  EXPECT_NE(r.sim_log.find("samples received"), std::string::npos) << r.sim_log;
  EXPECT_EQ(r.sim_log.find("MISMATCH"), std::string::npos) << r.sim_log;
  EXPECT_LT(r.summary.at("psi_final_deg").get<double>(), 0.5);
}

// Fault options are refused where their accounting would not be exact.
TEST(FaultInjection, RefusedOutsideLockstepAndWithShallowHistory) {
  const fs::path d = fresh_dir("faults_refused");
  int code = -1;
  {
    ChildProcess sim;
    ASSERT_TRUE(sim.start({ACS_SIM_EXE, "--scenario", kSource + "/config/scenarios/example1.toml",
                           "--out", (d / "a").string(), "--no-plots", "--quiet", "--fault-drop", "0.1"},
                          {}, (d / "a.log").string()));
    ASSERT_TRUE(sim.wait(30.0, code));
    EXPECT_EQ(code, 2);
    EXPECT_NE(acs::test::read_file((d / "a.log").string()).find("needs --controller dds-lockstep"),
              std::string::npos);
  }
  {
    ChildProcess sim;  // config/acs.toml has history_depth = 1
    ASSERT_TRUE(sim.start({ACS_SIM_EXE, "--scenario", kSource + "/config/scenarios/example1.toml",
                           "--out", (d / "b").string(), "--no-plots", "--quiet", "--controller",
                           "dds-lockstep", "--fault-duplicate", "0.1"},
                          {}, (d / "b.log").string()));
    ASSERT_TRUE(sim.wait(30.0, code));
    EXPECT_EQ(code, 2);
    EXPECT_NE(acs::test::read_file((d / "b.log").string()).find("history_depth = 1 is too small"),
              std::string::npos);
  }
  {
    ChildProcess sim;
    ASSERT_TRUE(sim.start({ACS_SIM_EXE, "--scenario", kSource + "/config/scenarios/example1.toml",
                           "--out", (d / "c").string(), "--no-plots", "--quiet", "--controller",
                           "dds-lockstep", "--fault-drop", "1.5"},
                          {}, (d / "c.log").string()));
    ASSERT_TRUE(sim.wait(30.0, code));
    EXPECT_EQ(code, 2);
  }
}

// The simulator process restarting against a running task: the second run starts at sequence
// 1, the task restarts its controller and gives the same result as for the first run.
TEST(FaultInjection, SimulatorRestartGivesTheSameRun) {
  const fs::path d = fresh_dir("faults_sim_restart");
  // The second simulator must come back before the task's sample timeout, or the task rightly
  // counts a link loss and latches SAFE for its first steps: 10 s here (1 s by default), so
  // that a loaded machine's slow process start cannot make the runs differ.
  const fs::path scenario = write_inputs(d, 200.0, 10.0);
  ChildProcess task;
  ASSERT_TRUE(task.start({ACS_TASK_EXE, "--config", (d / "acs-faults.toml").string(), "--lockstep",
                          "--domain", "41"},
                         {"CYCLONEDDS_URI=" + kUriValue}, (d / "task.log").string()));
  for (const char* run : {"first", "second"}) {
    ChildProcess sim;
    ASSERT_TRUE(sim.start({ACS_SIM_EXE, "--scenario", scenario.string(), "--out",
                           (d / run).string(), "--no-plots", "--quiet", "--controller",
                           "dds-lockstep", "--domain", "41"},
                          {"CYCLONEDDS_URI=" + kUriValue}, (d / (std::string(run) + ".log")).string()));
    int code = -1;
    ASSERT_TRUE(sim.wait(120.0, code));
    ASSERT_EQ(code, 0) << acs::test::read_file((d / (std::string(run) + ".log")).string());
  }
  ASSERT_TRUE(task.signal(SIGTERM));
  int code = -1;
  ASSERT_TRUE(task.wait(10.0, code));
  const Telemetry a = read_csv(d / "first" / "telemetry.csv");
  const Telemetry b = read_csv(d / "second" / "telemetry.csv");
  ASSERT_EQ(a.rows.size(), b.rows.size());
  ASSERT_GT(a.rows.size(), 1000u);
  EXPECT_EQ(a.rows, b.rows);  // byte for byte: the restarted controller starts afresh
  const json s2 = json::parse(acs::test::read_file((d / "second" / "summary.json").string()));
  // The task's counters run on across the restart; nothing was refused.
  EXPECT_EQ(s2.at("dds").at("task").at("samples_received").get<std::uint64_t>(), 2 * a.rows.size());
  EXPECT_EQ(s2.at("dds").at("task").at("samples_out_of_order").get<std::uint64_t>(), 0u);
  EXPECT_EQ(s2.at("dds").at("task").at("link_losses").get<std::uint64_t>(), 0u);
  // The controller's own view of the station in its last health (navigation, the core's
  // geodetic horizon) against the simulator's truth at the last step (GeographicLib's).
  const json& tv = s2.at("dds").at("task").at("visibility");
  const std::vector<std::string>& last = b.rows.back();
  const double el_truth = std::stod(last.at(static_cast<std::size_t>(b.col("elevation_deg"))));
  EXPECT_NEAR(tv.at("elevation_deg").get<double>(), el_truth, 1e-6);
  EXPECT_EQ(tv.at("visible").get<bool>(), last.at(static_cast<std::size_t>(b.col("visible"))) == "1");
  EXPECT_NEAR(tv.at("range_m").get<double>() * 1e-3,
              std::stod(last.at(static_cast<std::size_t>(b.col("range_km")))), 1e-6);
}

// The task process killed and started again while the simulator runs in real time: the
// actuator times out to zero torque, the new task picks up the stream, torques stay bounded
// and the pointing carries on.
TEST(FaultInjection, TaskRestartMidRun) {
  const fs::path d = fresh_dir("faults_task_restart");
  const fs::path scenario = write_inputs(d, 12.0);
  const std::vector<std::string> task_argv = {ACS_TASK_EXE, "--config",
                                              (d / "acs-faults.toml").string(), "--domain", "42"};
  auto task = std::make_unique<ChildProcess>();
  ASSERT_TRUE(task->start(task_argv, {"CYCLONEDDS_URI=" + kUriValue}, (d / "task1.log").string()));
  ChildProcess sim;
  ASSERT_TRUE(sim.start({ACS_SIM_EXE, "--scenario", scenario.string(), "--out", (d / "out").string(),
                         "--no-plots", "--quiet", "--controller", "dds-realtime", "--domain", "42"},
                        {"CYCLONEDDS_URI=" + kUriValue}, (d / "sim.log").string()));
  const timespec pause{4, 0};
  nanosleep(&pause, nullptr);
  ASSERT_TRUE(task->signal(SIGKILL));
  int code = -1;
  ASSERT_TRUE(task->wait(5.0, code));
  const timespec gap{1, 500'000'000};
  nanosleep(&gap, nullptr);
  auto task2 = std::make_unique<ChildProcess>();
  ASSERT_TRUE(task2->start(task_argv, {"CYCLONEDDS_URI=" + kUriValue}, (d / "task2.log").string()));
  ASSERT_TRUE(sim.wait(60.0, code));
  ASSERT_EQ(code, 0) << acs::test::read_file((d / "sim.log").string());
  ASSERT_TRUE(task2->signal(SIGTERM));
  ASSERT_TRUE(task2->wait(10.0, code));
  EXPECT_EQ(code, 0);
  const Telemetry tel = read_csv(d / "out" / "telemetry.csv");
  ASSERT_NO_FATAL_FAILURE(expect_torques_bounded(tel));
  // Steps with no torque around the kill, then torques again from the new task.
  const int rx = tel.col("reply_received");
  const int tq = tel.col("torque_B_x");
  std::size_t first_gap = 0, answered_after = 0;
  bool zero_applied_in_gap = false;
  for (std::size_t i = 0; i < tel.rows.size(); ++i) {
    const bool got = tel.rows[i].at(static_cast<std::size_t>(rx)) == "1";
    if (!got && first_gap == 0 && i > 10) {
      first_gap = i;
    }
    if (first_gap != 0 && !got && std::strtod(tel.rows[i][static_cast<std::size_t>(tq)].c_str(), nullptr) == 0.0) {
      zero_applied_in_gap = true;  // the actuator's command timeout (1 s)
    }
    if (first_gap != 0 && got) {
      ++answered_after;
    }
  }
  EXPECT_GT(first_gap, 0u);
  EXPECT_TRUE(zero_applied_in_gap);
  EXPECT_GT(answered_after, 20u);
  const json s = json::parse(acs::test::read_file((d / "out" / "summary.json").string()));
  EXPECT_GE(s.at("actuator_timeouts").get<std::uint64_t>(), 1u);
  EXPECT_LT(s.at("psi_final_deg").get<double>(), s.at("psi0_deg").get<double>());
}

}  // namespace
