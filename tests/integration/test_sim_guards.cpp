// SPDX-License-Identifier: Apache-2.0
// The simulator's guards (issue 12, defects 6, 7, 9 and 12): inputs that used to hang it, a
// second controller and a vanished task on the bus, command acknowledgement by the command's
// own counter, and the isolation of two loopback runs on one domain by their discovery tags.
// Engine tests call the engine; the others run acs_sim, acs_task and sim/loopback.sh as
// processes. DDS tests use domains 50..54 (no other test uses them) with this test process's
// own discovery tag (support/process.hpp), except where a test sets tags on purpose.
#include <gtest/gtest.h>
#include <signal.h>
#include <time.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "../support/process.hpp"
#include "acs_sim/actuator.hpp"
#include "acs_sim/plant.hpp"
#include "acs_sim/sensors.hpp"
#include "acs_sim/simulation.hpp"

namespace {

namespace fs = std::filesystem;
using acs::sim::Vec3;
using acs::test::ChildProcess;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

const std::string kSource = ACS_SOURCE_DIR;
const std::string kXml = kSource + "/config/cyclonedds-loopback.xml";
const std::string kUriValue = acs::test::dds_uri(kXml);

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(ACS_BINARY_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int run_to_end(const std::vector<std::string>& argv, const std::vector<std::string>& env,
               const fs::path& log, double timeout_s) {
  ChildProcess p;
  EXPECT_TRUE(p.start(argv, env, log.string()));
  int code = -1;
  if (!p.wait(timeout_s, code)) {
    ADD_FAILURE() << argv[0] << " did not finish within " << timeout_s << " s";
    return -1;  // the destructor kills it
  }
  return code;
}

json summary(const fs::path& dir) {
  const std::string text = acs::test::read_file((dir / "summary.json").string());
  return text.empty() ? json() : json::parse(text);
}

// example1.toml with the controller configuration by absolute path and `extra` appended.
fs::path scenario_with(const fs::path& d, const std::string& name, const std::string& extra) {
  std::string text = acs::test::read_file(kSource + "/config/scenarios/example1.toml");
  const std::string rel = "\"../acs.toml\"";
  const auto at = text.find(rel);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, rel.size(), "\"" + kSource + "/config/acs.toml\"");
  const fs::path p = d / (name + ".toml");
  std::ofstream(p) << text << "\n" << extra << "\n";
  return p;
}

// ---------------------------------------------------------------------------------------------
// Engine (defect 7): each of these used to loop for ever or for hours.

TEST(SimGuardsEngine, HugeSensorRateDoesNotHang) {
  for (const double rate : {1e300, 1e15, 20.0, 10.0, 9.999999, 3.0, 1e-300}) {
    acs::sim::SensorConfig c;
    c.gyro.timing.rate_hz = rate;
    c.star_tracker.timing.rate_hz = rate;
    acs::sim::SensorSuite s;
    std::string err;
    ASSERT_TRUE(s.configure(c, 1, 0.1, &err)) << err;
    const auto t0 = Clock::now();
    acs::sim::TruthSnapshot tr;
    std::uint64_t valid = 0;
    for (int k = 0; k < 2000; ++k) {
      tr.t_s = 0.1 * k;
      valid += s.sample(tr).omega_valid ? 1 : 0;
    }
    EXPECT_LT(seconds_since(t0), 2.0) << rate;
    EXPECT_EQ(s.counters().samples, 2000u);
    EXPECT_EQ(valid, 2000u) << rate;  // held between updates, valid throughout
  }
}

TEST(SimGuardsEngine, SensorAtOrAboveTheControlRateUpdatesEveryStep) {
  acs::sim::SensorConfig c;
  c.gyro.timing.rate_hz = 1e300;
  c.gyro.noise_sigma_rad_s = 1e-3;  // a new draw at each update: the values change every step
  acs::sim::SensorSuite s;
  ASSERT_TRUE(s.configure(c, 3, 0.1, nullptr));
  acs::sim::TruthSnapshot tr;
  Vec3 prev = Vec3::Constant(1e9);
  for (int k = 0; k < 100; ++k) {
    tr.t_s = 0.1 * k;
    const Vec3 w = s.sample(tr).omega_BI_B;
    EXPECT_NE(w, prev) << k;
    prev = w;
  }
}

acs::sim::SimulationConfig example_like() {
  acs::sim::SimulationConfig c;
  c.initial.r_I_m = Vec3(7.0e6, 0.0, 0.0);
  c.initial.v_I_m_s = Vec3(0.0, 7.5e3, 0.0);
  c.duration_s = 10.0;
  c.control_period_s = 0.1;
  return c;
}

class ZeroTorque final : public acs::sim::ControllerPort {
 public:
  explicit ZeroTorque(const Vec3& torque = Vec3::Zero()) : torque_(torque) {}
  void exchange(const acs::sim::SensorSample& s, acs::sim::TorqueReply& r) override {
    r = acs::sim::TorqueReply{};
    r.received = true;
    r.sample_sequence = s.sequence;
    r.torque_B_Nm = torque_;
  }
  bool command(const acs::sim::TimedCommand&) override { return true; }

 private:
  Vec3 torque_;
};

TEST(SimGuardsEngine, TinyIntegratorStepIsRefusedAtConfigure) {
  acs::sim::SimulationConfig c = example_like();
  c.plant.max_step_s = 1e-300;
  ZeroTorque port;
  acs::sim::Simulation sim;
  std::string err;
  EXPECT_FALSE(sim.configure(c, port, &err));
  EXPECT_NE(err.find("max_step_s"), std::string::npos) << err;
}

TEST(SimGuardsEngine, DurationPastTheLimitIsRefused) {
  ZeroTorque port;
  for (const double d : {1e300, 2e8}) {
    acs::sim::SimulationConfig c = example_like();
    c.duration_s = d;
    acs::sim::Simulation sim;
    std::string err;
    EXPECT_FALSE(sim.configure(c, port, &err)) << d;
    EXPECT_NE(err.find("limit"), std::string::npos) << err;
  }
  acs::sim::SimulationConfig c = example_like();
  c.duration_s = 1e8;
  c.control_period_s = 1e-3;  // 1e11 steps
  acs::sim::Simulation sim;
  std::string err;
  EXPECT_FALSE(sim.configure(c, port, &err));
  EXPECT_NE(err.find("control steps"), std::string::npos) << err;
}

TEST(SimGuardsEngine, TinyInertiaFailsWithinBoundedSteps) {
  acs::sim::SimulationConfig c = example_like();
  c.plant.J_B = Vec3::Constant(1e-6).asDiagonal().toDenseMatrix();
  ZeroTorque port(Vec3(2.0, -2.0, 1.0));  // a real actuator's torque on a 1e-6 kg m^2 body
  acs::sim::Simulation sim;
  std::string err;
  ASSERT_TRUE(sim.configure(c, port, &err)) << err;
  const auto t0 = Clock::now();
  std::string what;
  try {
    while (!sim.done()) {
      (void)sim.step();
    }
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  EXPECT_LT(seconds_since(t0), 10.0);
  EXPECT_NE(what.find("integrator"), std::string::npos) << "no integrator error: " << what;
}

TEST(SimGuardsEngine, DefaultActuatorLimitIsPhysical) {
  acs::sim::ActuatorConfig c;
  EXPECT_LE(c.torque_limit_Nm.maxCoeff(), 10.0);
  EXPECT_TRUE(acs::sim::default_torque_limit(c));
  acs::sim::Actuator a;
  ASSERT_TRUE(a.configure(c, nullptr));
  const Vec3 m = a.apply(0.0, 0.1, true, Vec3(1e9, -1e9, 5.0));
  EXPECT_EQ(m, Vec3(10.0, -10.0, 5.0));
  c.torque_limit_Nm = Vec3::Constant(1e9);  // no actuator is that strong
  EXPECT_FALSE(a.configure(c, nullptr));
}

// ---------------------------------------------------------------------------------------------
// The command line (defect 7): bounds, and the wall-clock guard.

TEST(SimGuardsCli, DurationPastTheScenarioCapExits2) {
  const fs::path d = fresh_dir("guards_duration");
  const auto t0 = Clock::now();
  EXPECT_EQ(run_to_end({ACS_SIM_EXE, "--scenario", kSource + "/config/scenarios/example1.toml",
                        "--duration", "1e300", "--out", (d / "out").string(), "--no-plots",
                        "--quiet"},
                       {}, d / "sim.log", 30.0),
            2);
  EXPECT_LT(seconds_since(t0), 10.0);
  const std::string log = acs::test::read_file((d / "sim.log").string());
  EXPECT_NE(log.find("--duration 1e+300: past the limit of 1e+08 s"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(d / "out" / "telemetry.csv"));
}

TEST(SimGuardsCli, MaxWallStopsALongRun) {
  const fs::path d = fresh_dir("guards_wall");
  const auto t0 = Clock::now();
  EXPECT_EQ(run_to_end({ACS_SIM_EXE, "--scenario", kSource + "/config/scenarios/example1.toml",
                        "--duration", "1e7", "--max-wall-s", "0.5", "--out", (d / "out").string(),
                        "--no-plots", "--quiet"},
                       {}, d / "sim.log", 60.0),
            1);
  EXPECT_LT(seconds_since(t0), 20.0);
  const std::string log = acs::test::read_file((d / "sim.log").string());
  EXPECT_NE(log.find("stopped by --max-wall-s 0.5"), std::string::npos) << log;
  const json s = summary(d / "out");
  ASSERT_TRUE(s.is_object());
  EXPECT_NE(s["status"].get<std::string>().find("--max-wall-s"), std::string::npos);
  EXPECT_LT(s["steps"].get<std::uint64_t>(), 100000000u);
}

// Values the scenario loader may refuse (exit 2, its own message) or let through: either way
// acs_sim must end quickly, never spin (before: the first three never ended).
struct BadScenario {
  const char* name;
  const char* extra;
  std::vector<int> allowed_exit;
};

class SimGuardsScenario : public ::testing::TestWithParam<BadScenario> {};

TEST_P(SimGuardsScenario, EndsQuickly) {
  const BadScenario& b = GetParam();
  const fs::path d = fresh_dir(std::string("guards_scenario_") + b.name);
  const fs::path scen = scenario_with(d, b.name, b.extra);
  const auto t0 = Clock::now();
  const int code = run_to_end({ACS_SIM_EXE, "--scenario", scen.string(), "--duration", "100",
                               "--out", (d / "out").string(), "--no-plots", "--quiet"},
                              {}, d / "sim.log", 60.0);
  EXPECT_LT(seconds_since(t0), 20.0);
  EXPECT_NE(std::find(b.allowed_exit.begin(), b.allowed_exit.end(), code), b.allowed_exit.end())
      << "exit " << code << ": " << acs::test::read_file((d / "sim.log").string());
}

INSTANTIATE_TEST_SUITE_P(
    Defect7, SimGuardsScenario,
    ::testing::Values(
        BadScenario{"gyro_rate_1e300", "[sensors.gyro]\nrate_hz = 1e300", {0, 2}},
        BadScenario{"max_step_1e-300", "[integrator]\nmax_step_s = 1e-300", {2}},
        BadScenario{"actuator_1e9", "[actuator]\ntorque_limit_Nm = 1e9", {2}}),
    [](const ::testing::TestParamInfo<BadScenario>& i) {
      std::string n = i.param.name;
      for (char& ch : n) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      }
      return n;
    });

TEST(SimGuardsCli, TinyTruthInertiaEndsWithAnError) {
  const fs::path d = fresh_dir("guards_inertia");
  std::string text = acs::test::read_file(scenario_with(d, "base", "").string());
  const std::string from = "inertia_kg_m2 = [[195.0, 0.0, 0.0],\n                 [0.0, 121.0, 0.0],\n                 [0.0, 0.0, 189.0]]";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "inertia_kg_m2 = [[1e-6, 0.0, 0.0], [0.0, 1e-6, 0.0], [0.0, 0.0, 1e-6]]");
  const fs::path scen = d / "tiny.toml";
  std::ofstream(scen) << text;
  const auto t0 = Clock::now();
  const int code = run_to_end({ACS_SIM_EXE, "--scenario", scen.string(), "--out",
                               (d / "out").string(), "--no-plots", "--quiet"},
                              {}, d / "sim.log", 60.0);
  EXPECT_LT(seconds_since(t0), 20.0);
  const std::string log = acs::test::read_file((d / "sim.log").string());
  // Refused by the loader (2), or flown until the integrator guard stops it (1).
  EXPECT_TRUE(code == 1 || code == 2) << code << ": " << log;
  if (code == 1) {
    EXPECT_NE(log.find("integrator needed more than"), std::string::npos) << log;
  }
}

// ---------------------------------------------------------------------------------------------
// DDS (defect 9): one controller, no answer, acknowledgement by counter (defect 6).

std::vector<std::string> task_argv(const std::string& config, int domain) {
  return {ACS_TASK_EXE, "--config", kSource + "/config/" + config, "--lockstep", "--domain",
          std::to_string(domain)};
}

void stop(ChildProcess& p) {
  if (p.running()) {
    p.signal(SIGTERM);
    int code = -1;
    if (!p.wait(10.0, code)) {
      p.signal(SIGKILL);
      p.wait(5.0, code);
    }
  }
}

TEST(SimGuardsDds, SecondControllerOnTheDomainFailsTheRun) {
  const fs::path d = fresh_dir("guards_second_controller");
  ChildProcess a, b;
  ASSERT_TRUE(a.start(task_argv("acs.toml", 52), {"CYCLONEDDS_URI=" + kUriValue},
                      (d / "task_a.log").string()));
  ASSERT_TRUE(b.start(task_argv("acs.toml", 52), {"CYCLONEDDS_URI=" + kUriValue},
                      (d / "task_b.log").string()));
  const timespec pause{1, 0};  // both up before the simulator (it takes the first one heard)
  nanosleep(&pause, nullptr);
  const auto t0 = Clock::now();
  const int code = run_to_end({ACS_SIM_EXE, "--scenario", kSource + "/config/scenarios/example1.toml",
                               "--duration", "300", "--out", (d / "out").string(), "--no-plots",
                               "--quiet", "--controller", "dds-lockstep", "--domain", "52"},
                              {"CYCLONEDDS_URI=" + kUriValue}, d / "sim.log", 120.0);
  stop(a);
  stop(b);
  EXPECT_EQ(code, 1);
  EXPECT_LT(seconds_since(t0), 60.0);
  const std::string log = acs::test::read_file((d / "sim.log").string());
  EXPECT_NE(log.find("a second controller answers on DDS domain 52"), std::string::npos) << log;
  const json s = summary(d / "out");
  ASSERT_TRUE(s.is_object()) << log;
  EXPECT_EQ(s["dds"]["controller"]["second_controller"], true);
  EXPECT_EQ(s["dds"]["controller"]["torque_writers_seen"], 2);
  EXPECT_LT(s["dds"]["unmatched_replies"].get<std::uint64_t>(), 20u);
}

TEST(SimGuardsDds, VanishedTaskStopsTheRunAfterTheNoAnswerTimeout) {
  const fs::path d = fresh_dir("guards_vanished");
  ChildProcess task;
  ASSERT_TRUE(task.start(task_argv("acs.toml", 53), {"CYCLONEDDS_URI=" + kUriValue},
                         (d / "task.log").string()));
  ChildProcess sim;
  ASSERT_TRUE(sim.start({ACS_SIM_EXE, "--scenario", kSource + "/config/scenarios/example1.toml",
                         "--duration", "1e6", "--out", (d / "out").string(), "--no-plots",
                         "--quiet", "--controller", "dds-lockstep", "--domain", "53",
                         "--reply-timeout", "0.5", "--no-answer-timeout-s", "3"},
                        {"CYCLONEDDS_URI=" + kUriValue}, (d / "sim.log").string()));
  const timespec run{3, 0};  // the run is under way (1e7 steps: many minutes)
  nanosleep(&run, nullptr);
  ASSERT_TRUE(sim.running()) << acs::test::read_file((d / "sim.log").string());
  ASSERT_TRUE(task.signal(SIGKILL));
  int code = -1;
  ASSERT_TRUE(task.wait(5.0, code));
  const auto t_kill = Clock::now();
  ASSERT_TRUE(sim.wait(30.0, code)) << "acs_sim waits for the vanished task";
  const double after = seconds_since(t_kill);
  EXPECT_EQ(code, 1);
  EXPECT_GE(after, 2.5);
  EXPECT_LT(after, 15.0);
  const std::string log = acs::test::read_file((d / "sim.log").string());
  EXPECT_NE(log.find("no answer from acs_task on DDS domain 53"), std::string::npos) << log;
  const json s = summary(d / "out");
  ASSERT_TRUE(s.is_object());
  EXPECT_EQ(s["dds"]["controller"]["no_answer"], true);
}

// Defect 6: Example 2 twice against one lockstep task. Whatever the task decides about the
// second run's REORIENT, the simulator reports what the task acknowledged: its refusals are
// exactly the task's own count of refused commands over that run (before: the second run said
// commands_refused 0 while the task had refused the REORIENT as a repeat).
TEST(SimGuardsDds, CommandAcknowledgedByItsOwnCounter) {
  const fs::path d = fresh_dir("guards_ack");
  ChildProcess task;
  ASSERT_TRUE(task.start(task_argv("acs-example2.toml", 54), {"CYCLONEDDS_URI=" + kUriValue},
                         (d / "task.log").string()));
  std::uint64_t task_refused_before = 0;
  for (const char* run : {"first", "second"}) {
    ASSERT_EQ(run_to_end({ACS_SIM_EXE, "--scenario", kSource + "/config/scenarios/example2.toml",
                          "--out", (d / run).string(), "--no-plots", "--quiet", "--controller",
                          "dds-lockstep", "--domain", "54"},
                         {"CYCLONEDDS_URI=" + kUriValue}, d / (std::string(run) + ".log"), 120.0),
              0)
        << acs::test::read_file((d / (std::string(run) + ".log")).string());
    const json s = summary(d / run);
    const json& c = s["dds"]["commands"];
    ASSERT_EQ(c["sent"], 1) << run;
    ASSERT_EQ(c["list"].size(), 1u);
    EXPECT_EQ(c["list"][0]["counter"], 1) << "the simulator's counter starts at 1 in every run";
    EXPECT_EQ(c["list"][0]["acknowledged"], true) << run;
    const bool accepted = c["list"][0]["status"] == "ok";
    EXPECT_EQ(c["accepted"], accepted ? 1 : 0);
    EXPECT_EQ(c["refused"], accepted ? 0 : 1);
    EXPECT_EQ(s["commands_refused"], accepted ? 0 : 1) << run;
    const json& t = s["dds"]["task"];
    const std::uint64_t task_refused =
        t["commands_rejected"].get<std::uint64_t>() + t["commands_replayed"].get<std::uint64_t>();
    EXPECT_EQ(task_refused - task_refused_before, accepted ? 0u : 1u) << run << ": " << t.dump();
    EXPECT_EQ(t["last_command_counter"], 1);
    task_refused_before = task_refused;
    std::printf("%s run: REORIENT %s (%s)\n", run, accepted ? "accepted" : "refused",
                c["list"][0]["status"].get<std::string>().c_str());
  }
  stop(task);
}

// ---------------------------------------------------------------------------------------------
// Isolation (defect 12): two sim/loopback.sh runs at once on the same domain, each with its own
// random discovery tag, do not see each other: each summary has exactly its own counts. The
// control gives both the same tag: then they meet (a second controller, the run fails).

struct LoopbackRun {
  ChildProcess p;
  fs::path out;
  fs::path log;
};

void start_loopback(LoopbackRun& r, const fs::path& d, const std::string& name, int domain,
                    const std::string& tag) {
  r.out = d / name;
  r.log = d / (name + ".log");
  std::vector<std::string> env = {"ACS_DOMAIN=" + std::to_string(domain),
                                  "ACS_LOOPBACK_NO_BUILD=1", "ACS_LOOPBACK_OUT=" + r.out.string(),
                                  std::string("ACS_TASK_EXE=") + ACS_TASK_EXE,
                                  std::string("ACS_SIM_EXE=") + ACS_SIM_EXE};
  if (!tag.empty()) {
    env.push_back("ACS_DDS_TAG=" + tag);
  }
  ASSERT_TRUE(r.p.start({"/bin/bash", kSource + "/sim/loopback.sh", "config/scenarios/example1.toml",
                         "--duration", "300", "--no-plots", "--quiet"},
                        env, r.log.string()));
}

TEST(LoopbackIsolation, TwoRunsOnOneDomainWithTheirOwnTagsDoNotMeet) {
  const fs::path d = fresh_dir("isolation_tags");
  LoopbackRun a, b;
  start_loopback(a, d, "a", 50, "");  // each picks its random tag
  start_loopback(b, d, "b", 50, "");
  for (LoopbackRun* r : {&a, &b}) {
    int code = -1;
    ASSERT_TRUE(r->p.wait(120.0, code)) << r->log;
    EXPECT_EQ(code, 0) << acs::test::read_file(r->log.string());
  }
  std::string tags[2];
  int i = 0;
  for (LoopbackRun* r : {&a, &b}) {
    const std::string log = acs::test::read_file(r->log.string());
    const auto at = log.find("discovery tag ");
    ASSERT_NE(at, std::string::npos) << log;
    tags[i++] = log.substr(at + 14, log.find(';', at) - at - 14);
    const json s = summary(r->out);
    ASSERT_TRUE(s.is_object()) << log;
    const json& dds = s["dds"];
    EXPECT_EQ(dds["domain_id"], 50);
    EXPECT_EQ(s["steps"], 3001);
    EXPECT_EQ(dds["samples_sent"], 3001);
    EXPECT_EQ(dds["replies"], 3001);
    EXPECT_EQ(dds["reply_timeouts"], 0);
    EXPECT_EQ(dds["unmatched_replies"], 0);
    EXPECT_EQ(dds["controller"]["torque_writers_seen"], 1);
    EXPECT_EQ(dds["controller"]["second_controller"], false);
    // The task saw this run's samples only.
    EXPECT_EQ(dds["task"]["samples_received"], 3001) << dds["task"].dump();
    EXPECT_EQ(dds["task"]["sample_writers_seen"], 1) << dds["task"].dump();
  }
  EXPECT_NE(tags[0], tags[1]);
}

TEST(LoopbackIsolation, ControlTheSameTagOnOneDomainMeets) {
  const fs::path d = fresh_dir("isolation_same_tag");
  const std::string tag = acs::test::run_tag() + "-shared";
  LoopbackRun a, b;
  start_loopback(a, d, "a", 51, tag);
  start_loopback(b, d, "b", 51, tag);
  int failed = 0;
  std::string logs;
  for (LoopbackRun* r : {&a, &b}) {
    int code = -1;
    ASSERT_TRUE(r->p.wait(120.0, code)) << r->log;
    const std::string log = acs::test::read_file(r->log.string());
    logs += log;
    failed += code != 0 ? 1 : 0;
  }
  EXPECT_GE(failed, 1) << "two runs with one tag did not meet:\n" << logs;
  EXPECT_NE(logs.find("a second controller answers on DDS domain 51"), std::string::npos) << logs;
}

}  // namespace
