// SPDX-License-Identifier: Apache-2.0
// The two programs as a user runs them: acs_task and acs_sim over DDS on loopback.
#include <gtest/gtest.h>
#include <signal.h>
#include <time.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "../support/process.hpp"
#include "acs/task/dds_io.hpp"

namespace {

namespace fs = std::filesystem;
using acs::test::ChildProcess;

const std::string kSource = ACS_SOURCE_DIR;
// The loopback XML with this test process's own discovery tag (isolation: support/process.hpp).
const std::string kUriValue = acs::test::dds_uri(kSource + "/config/cyclonedds-loopback.xml");
const bool kUriSet = setenv("CYCLONEDDS_URI", kUriValue.c_str(), 1) == 0;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(ACS_BINARY_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int run_to_end(const std::vector<std::string>& argv, const fs::path& log, double timeout_s) {
  ChildProcess p;
  EXPECT_TRUE(p.start(argv, {"CYCLONEDDS_URI=" + kUriValue}, log.string()));
  int code = -1;
  EXPECT_TRUE(p.wait(timeout_s, code)) << argv[0] << " did not finish";
  return code;
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream ss(acs::test::read_file(p.string()));
  std::string line;
  while (std::getline(ss, line)) {
    std::vector<std::string> row;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) {
      row.push_back(cell);
    }
    rows.push_back(row);
  }
  return rows;
}

// Example 2 through both programs, lockstep, against acs_sim in-process: same telemetry.
TEST(CliLoopback, LockstepTelemetryEqualsInProcess) {
  const fs::path d = fresh_dir("cli_lockstep");
  const std::string scenario = kSource + "/config/scenarios/example2.toml";
  ASSERT_EQ(run_to_end({ACS_SIM_EXE, "--scenario", scenario, "--out", (d / "local").string(),
                        "--no-plots", "--quiet"},
                       d / "local.log", 60.0),
            0);
  ChildProcess task;
  ASSERT_TRUE(task.start({ACS_TASK_EXE, "--config", kSource + "/config/acs-example2.toml",
                          "--lockstep", "--domain", "21"},
                         {"CYCLONEDDS_URI=" + kUriValue}, (d / "task.log").string()));
  ASSERT_EQ(run_to_end({ACS_SIM_EXE, "--scenario", scenario, "--out", (d / "dds").string(),
                        "--no-plots", "--quiet", "--controller", "dds-lockstep", "--domain", "21"},
                       d / "dds.log", 120.0),
            0)
      << acs::test::read_file((d / "dds.log").string());
  ASSERT_TRUE(task.signal(SIGTERM));
  int code = -1;
  ASSERT_TRUE(task.wait(10.0, code));
  EXPECT_EQ(code, 0);

  const auto a = read_csv(d / "local" / "telemetry.csv");
  const auto b = read_csv(d / "dds" / "telemetry.csv");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 10000u);
  ASSERT_EQ(a[0], b[0]);  // header
  double worst = 0.0;
  for (std::size_t i = 1; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), b[i].size()) << "row " << i;
    for (std::size_t k = 0; k < a[i].size(); ++k) {
      char* ea = nullptr;
      char* eb = nullptr;
      const double x = std::strtod(a[i][k].c_str(), &ea);
      const double y = std::strtod(b[i][k].c_str(), &eb);
      if (ea != a[i][k].c_str() && eb != b[i][k].c_str()) {
        worst = std::fmax(worst, std::fabs(x - y));
      } else {
        EXPECT_EQ(a[i][k], b[i][k]) << "row " << i << " column " << a[0][k];
      }
    }
  }
  EXPECT_LE(worst, 1e-9);
  std::printf("largest telemetry difference, DDS lockstep vs in-process: %.3e\n", worst);
}

// acs_task with config/acs.toml in lockstep on `domain` (plus `task_extra`), and acs_sim's
// Example 1 against it (plus `sim_extra`) to its end; returns acs_sim's exit status.
int lockstep_example1(const fs::path& d, ChildProcess& task, const std::string& domain,
                      const std::vector<std::string>& task_extra,
                      const std::vector<std::string>& sim_extra) {
  std::vector<std::string> targv = {ACS_TASK_EXE, "--config", kSource + "/config/acs.toml",
                                    "--lockstep", "--domain", domain};
  targv.insert(targv.end(), task_extra.begin(), task_extra.end());
  EXPECT_TRUE(task.start(targv, {"CYCLONEDDS_URI=" + kUriValue}, (d / "task.log").string()));
  std::vector<std::string> sargv = {ACS_SIM_EXE, "--scenario",
                                    kSource + "/config/scenarios/example1.toml", "--out",
                                    (d / "dds").string(), "--no-plots", "--quiet",
                                    "--controller", "dds-lockstep", "--domain", domain};
  sargv.insert(sargv.end(), sim_extra.begin(), sim_extra.end());
  return run_to_end(sargv, d / "dds.log", 120.0);
}

// acs_task --stage-timing and the simulator's round_trip_stages (issue 16 item 3): every cycle
// is timed once per stage, the quantiles are ordered, and the two sides' spans add up to the
// round trip the simulator measures on its own clock (a wrong clock or a wrong timestamp
// would be off by orders of magnitude). Domain 23.
TEST(CliLoopback, StageTimingCoversEveryCycleAndAddsUpToTheRoundTrip) {
  const fs::path d = fresh_dir("cli_stage_timing");
  ChildProcess task;
  ASSERT_EQ(lockstep_example1(d, task, "23", {"--stage-timing"}, {"--duration", "100"}), 0)
      << acs::test::read_file((d / "dds.log").string());
  ASSERT_TRUE(task.signal(SIGTERM));
  int code = -1;
  ASSERT_TRUE(task.wait(10.0, code));
  EXPECT_EQ(code, 0);

  const std::string log = acs::test::read_file((d / "task.log").string());
  std::smatch published;
  ASSERT_TRUE(std::regex_search(log, published, std::regex(R"( torques_published=(\d+))")));
  const std::string torques = published[1];
  for (const std::string stage : {"sample_delivery", "control", "handoff", "torque_write"}) {
    std::smatch m;
    ASSERT_TRUE(std::regex_search(log, m, std::regex(stage + R"( (\d+)/(\d+)/(\d+) over (\d+))")))
        << stage << " missing in:\n" << log;
    const long long p50 = std::stoll(m[1]);
    const long long p99 = std::stoll(m[2]);
    const long long max = std::stoll(m[3]);
    // 1001 samples taken and answered; the hand-off and the write cover every torque
    // published (the zero torque at the stop too).
    const std::string want = stage == "handoff" || stage == "torque_write" ? torques : "1001";
    EXPECT_EQ(m[4].str(), want) << stage;
    EXPECT_GT(p50, 0) << stage;
    EXPECT_LE(p50, p99) << stage;
    EXPECT_LE(p99 - 1000, max) << stage;  // quantiles are upper bin edges, 1 us wide
  }
  const nlohmann::json s =
      nlohmann::json::parse(acs::test::read_file((d / "dds" / "summary.json").string()))["dds"];
  const nlohmann::json& st = s["round_trip_stages"];
  for (const char* stage : {"sample_write", "controller", "torque_delivery", "plant"}) {
    ASSERT_TRUE(st.contains(stage)) << st.dump();
    EXPECT_GT(st[stage]["p50_s"].get<double>(), 0.0) << stage;
    EXPECT_LE(st[stage]["p50_s"].get<double>(), st[stage]["p99_s"].get<double>()) << stage;
  }
  const double rt = s["round_trip_p50_s"].get<double>();
  const double spans =
      st["controller"]["p50_s"].get<double>() + st["torque_delivery"]["p50_s"].get<double>();
  EXPECT_NEAR(spans, rt, 0.5 * rt) << "controller + torque delivery against the round trip";
  std::printf("round trip p50 %.1f us; controller %.1f + torque delivery %.1f us\n", rt * 1e6,
              st["controller"]["p50_s"].get<double>() * 1e6,
              st["torque_delivery"]["p50_s"].get<double>() * 1e6);
}

// A task and a simulator whose [dds] settings differ (here: --shared-memory on the task only,
// so its torques offer no deadline while the simulator requests one) never match: the
// simulator says so and names the policy instead of "no acs_task answered". Domain 24.
TEST(CliLoopback, MismatchedQosIsNamedBySimulator) {
  const fs::path d = fresh_dir("cli_qos_mismatch");
  ChildProcess task;
  EXPECT_EQ(lockstep_example1(d, task, "24", {"--shared-memory"},
                              {"--duration", "10", "--connect-timeout", "3"}),
            1);
  const std::string out = acs::test::read_file((d / "dds.log").string());
  EXPECT_NE(out.find("offers TorqueCommands with a QoS incompatible with this reader's (policy "
                     "deadline)"),
            std::string::npos)
      << out;
  ASSERT_TRUE(task.signal(SIGTERM));
  int code = -1;
  ASSERT_TRUE(task.wait(10.0, code));
}

// The simulator process killed mid-run: the task goes SAFE and says so in its health.
// (Recovery when samples return is LoopbackFaults.SimulatorSilentTaskGoesSafeAndRecovers.)
TEST(CliLoopback, SimulatorKilledTaskGoesSafe) {
  const fs::path d = fresh_dir("cli_sim_killed");
  ChildProcess task;
  ASSERT_TRUE(task.start({ACS_TASK_EXE, "--config", kSource + "/config/acs.toml", "--lockstep",
                          "--domain", "22"},
                         {"CYCLONEDDS_URI=" + kUriValue}, (d / "task.log").string()));
  // A health listener of our own on the same domain.
  acs::task::DdsIo io;
  char err[256];
  ASSERT_TRUE(io.open(acs::task::DdsIo::Role::kPlant, 22, acs::task::DdsConfig{}, err, sizeof err))
      << err;
  ChildProcess sim;
  ASSERT_TRUE(sim.start({ACS_SIM_EXE, "--scenario", kSource + "/config/scenarios/example1.toml",
                         "--out", (d / "out").string(), "--no-plots", "--quiet", "--controller",
                         "dds-realtime", "--time-scale", "1", "--domain", "22"},
                        {"CYCLONEDDS_URI=" + kUriValue}, (d / "sim.log").string()));
  // Let it run for 3 s of wall time, then kill it hard.
  acs_msg_ControllerHealth h[acs::task::DdsIo::kMaxTake];
  acs_msg_ControllerHealth last{};
  bool saw_running = false;
  const timespec step{0, 100'000'000};
  for (int i = 0; i < 30; ++i) {
    nanosleep(&step, nullptr);
    const int n = io.take_health(h, acs::task::DdsIo::kMaxTake);
    if (n > 0) {
      last = h[n - 1];
      saw_running = saw_running || (last.link_ok && last.cycles > 0);
    }
  }
  ASSERT_TRUE(saw_running) << acs::test::read_file((d / "sim.log").string());
  ASSERT_TRUE(sim.signal(SIGKILL));
  int code = 0;
  ASSERT_TRUE(sim.wait(5.0, code));
  // Within sample_timeout_s (1 s) plus the health period the task reports the loss.
  bool saw_safe = false;
  for (int i = 0; i < 40 && !saw_safe; ++i) {
    nanosleep(&step, nullptr);
    const int n = io.take_health(h, acs::task::DdsIo::kMaxTake);
    for (int k = 0; k < n; ++k) {
      last = h[k];
      saw_safe = saw_safe || (!last.link_ok && last.mode == 3 /* SAFE */);
    }
  }
  EXPECT_TRUE(saw_safe);
  EXPECT_EQ(last.link_losses, 1u);
  EXPECT_GE(last.safe_entries, 1u);
  ASSERT_TRUE(task.signal(SIGTERM));
  ASSERT_TRUE(task.wait(10.0, code));
  EXPECT_EQ(code, 0);
}

}  // namespace
