// SPDX-License-Identifier: Apache-2.0
// The ACS task and the simulator engine as two processes over Cyclone DDS on loopback.
// Each test uses its own domain id, so tests can run in parallel.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "../support/examples.hpp"
#include "../support/process.hpp"
#include "acs/controller.hpp"
#include "acs_sim/dds_port.hpp"
#include "acs_sim/inprocess_port.hpp"
#include "acs_sim/simulation.hpp"

namespace {

using acs::sim::Vec3;
using acs::test::ChildProcess;

const std::string kSource = ACS_SOURCE_DIR;
// The loopback XML with this test process's own discovery tag (isolation: support/process.hpp).
const std::string kUri =
    "CYCLONEDDS_URI=" + acs::test::dds_uri(kSource + "/config/cyclonedds-loopback.xml");

// This process is the simulator side: it uses the same Cyclone configuration as the task.
const bool kUriSet = [] {
  return setenv("CYCLONEDDS_URI", kUri.substr(kUri.find('=') + 1).c_str(), 1) == 0;
}();

std::string log_path(const std::string& test) {
  return std::string(ACS_BINARY_DIR) + "/" + test + ".task.log";
}

// Starts acs_task on `domain`; `prefix` may delay it (a shell command before exec).
bool start_task(ChildProcess& p, const std::string& config, int domain, const std::string& log,
                bool lockstep = true, const std::string& exe = ACS_TASK_EXE,
                const std::vector<std::string>& extra = {}, double delay_s = 0.0) {
  std::remove(log.c_str());
  std::string cmd = exe + " --config " + config + " --domain " + std::to_string(domain);
  if (lockstep) {
    cmd += " --lockstep";
  }
  for (const std::string& e : extra) {
    cmd += " " + e;
  }
  if (delay_s > 0.0) {
    cmd = "sleep " + std::to_string(delay_s) + "; exec " + cmd;
  } else {
    cmd = "exec " + cmd;
  }
  return p.start({"/bin/sh", "-c", cmd}, {kUri}, log);
}

acs::sim::DdsPortConfig port_config(int domain, bool lockstep = true) {
  acs::sim::DdsPortConfig c;
  c.domain_id = static_cast<std::uint32_t>(domain);
  c.lockstep = lockstep;
  c.reply_timeout_s = 2.0;
  c.connect_timeout_s = 20.0;
  return c;
}

struct Trace {
  std::vector<double> psi_deg;
  std::vector<Vec3> torque;
  acs::sim::Summary summary;
};

Trace fly(acs::sim::SimulationConfig sc, acs::sim::ControllerPort& port, double duration_s) {
  sc.duration_s = duration_s;
  acs::sim::Simulation sim;
  std::string err;
  EXPECT_TRUE(sim.configure(sc, port, &err)) << err;
  Trace t;
  while (!sim.done()) {
    const acs::sim::StepRecord& r = sim.step();
    t.psi_deg.push_back(r.psi_deg);
    t.torque.push_back(r.torque_applied_B_Nm);
  }
  t.summary = sim.summary();
  return t;
}

void stop_task(ChildProcess& task, const std::string& log) {
  ASSERT_TRUE(task.signal(SIGTERM));
  int code = -1;
  ASSERT_TRUE(task.wait(10.0, code)) << "acs_task did not stop on SIGTERM";
  EXPECT_EQ(code, 0) << acs::test::read_file(log);
}

void expect_same(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.psi_deg.size(), b.psi_deg.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.psi_deg.size(); ++i) {
    worst = std::fmax(worst, std::fabs(a.psi_deg[i] - b.psi_deg[i]));
    worst = std::fmax(worst, (a.torque[i] - b.torque[i]).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 1e-9);
  std::printf("largest difference DDS vs in-process: %.3e\n", worst);
}

TEST(Loopback, LockstepExample1MatchesInProcess) {
  const auto task_cfg = acs::test::load_task_config_or_fail("acs.toml");
  const auto sc = acs::test::example1(task_cfg);
  acs::sim::InProcessPort local;
  ASSERT_TRUE(local.configure(task_cfg.controller));
  const Trace ref = fly(sc, local, 1500.0);

  ChildProcess task;
  const std::string log = log_path("lockstep_example1");
  ASSERT_TRUE(start_task(task, kSource + "/config/acs.toml", 11, log));
  acs::sim::DdsPort port;
  std::string err;
  ASSERT_TRUE(port.open(port_config(11), &err)) << err << acs::test::read_file(log);
  const Trace dds = fly(sc, port, 1500.0);
  EXPECT_EQ(port.stats().reply_timeouts, 0u);
  EXPECT_EQ(dds.summary.replies_missing, 0u);
  expect_same(ref, dds);
  EXPECT_LT(dds.summary.psi_final_deg, 1e-3);
  stop_task(task, log);
}

TEST(Loopback, LockstepExample2MatchesInProcess) {
  const auto task_cfg = acs::test::load_task_config_or_fail("acs-example2.toml");
  const auto sc = acs::test::example2(task_cfg);
  acs::sim::InProcessPort local;
  ASSERT_TRUE(local.configure(task_cfg.controller));
  const Trace ref = fly(sc, local, 1100.0);

  ChildProcess task;
  const std::string log = log_path("lockstep_example2");
  ASSERT_TRUE(start_task(task, kSource + "/config/acs-example2.toml", 12, log));
  acs::sim::DdsPort port;
  std::string err;
  ASSERT_TRUE(port.open(port_config(12), &err)) << err;
  const Trace dds = fly(sc, port, 1100.0);
  EXPECT_EQ(dds.summary.commands_refused, 0u);
  ASSERT_TRUE(dds.summary.has_terminal);
  EXPECT_LT(dds.summary.terminal_error_deg, 1e-3);
  expect_same(ref, dds);
  stop_task(task, log);
}

}  // namespace

namespace {

// Steps a simulation by hand so that a test can act between steps.
class Stepper {
 public:
  Stepper(acs::sim::SimulationConfig sc, acs::sim::ControllerPort& port, double duration_s) {
    sc.duration_s = duration_s;
    std::string err;
    ok = sim.configure(sc, port, &err);
    EXPECT_TRUE(ok) << err;
  }
  const acs::sim::StepRecord& step() { return sim.step(); }
  acs::sim::Simulation sim;
  bool ok = false;
};

TEST(LoopbackFaults, TaskKilledActuatorTimeoutZeroesTorque) {
  const auto task_cfg = acs::test::load_task_config_or_fail("acs.toml");
  auto sc = acs::test::example1(task_cfg);
  sc.actuator.command_timeout_s = 1.0;
  ChildProcess task;
  const std::string log = log_path("task_killed");
  ASSERT_TRUE(start_task(task, kSource + "/config/acs.toml", 13, log));
  acs::sim::DdsPortConfig pc = port_config(13);  // generous while the task is alive
  acs::sim::DdsPort port;
  std::string err;
  ASSERT_TRUE(port.open(pc, &err)) << err;
  Stepper s(sc, port, 100.0);
  for (int i = 0; i < 50; ++i) {
    const auto& r = s.step();
    ASSERT_TRUE(r.reply_received) << "step " << i;
    ASSERT_GT(r.torque_applied_B_Nm.norm(), 0.0);
  }
  port.set_reply_timeout(0.1);  // short once the task is gone: 30 steps take 3 s
  ASSERT_TRUE(task.signal(SIGKILL));
  int code = 0;
  ASSERT_TRUE(task.wait(5.0, code));
  int missing = 0;
  for (int i = 0; i < 30; ++i) {
    const auto& r = s.step();
    missing += r.reply_received ? 0 : 1;
    if (i >= 10) {  // one command timeout (1 s = 10 steps) after the last command
      EXPECT_EQ(r.torque_applied_B_Nm, Vec3::Zero()) << "step after kill " << i;
    }
  }
  EXPECT_EQ(missing, 30);
  EXPECT_GE(s.sim.summary().actuator_timeouts, 1u);
}

TEST(LoopbackFaults, SimulatorSilentTaskGoesSafeAndRecovers) {
  const auto task_cfg = acs::test::load_task_config_or_fail("acs.toml");
  const auto sc = acs::test::example1(task_cfg);
  ChildProcess task;
  const std::string log = log_path("sim_silent");
  ASSERT_TRUE(start_task(task, kSource + "/config/acs.toml", 14, log));
  acs::sim::DdsPort port;
  std::string err;
  ASSERT_TRUE(port.open(port_config(14), &err)) << err;
  Stepper s(sc, port, 100.0);
  for (int i = 0; i < 30; ++i) {
    ASSERT_EQ(s.step().mode, static_cast<std::uint8_t>(acs::Mode::kStabilize));
  }
  // The simulator stops talking for longer than sample_timeout_s (1 s).
  port.drain_health(2.5);
  ASSERT_TRUE(port.stats().have_health);
  const acs_msg_ControllerHealth h = port.stats().last_health;
  EXPECT_FALSE(h.link_ok);
  EXPECT_EQ(h.mode, static_cast<std::uint8_t>(acs::Mode::kSafe));
  EXPECT_EQ(h.link_losses, 1u);
  EXPECT_EQ(h.safe_entries, 1u);
  // Samples return: SAFE until valid_steps_to_recover good steps, then STABILIZE again.
  int safe_steps = 0;
  std::uint8_t last_mode = 0;
  for (int i = 0; i < 20; ++i) {
    last_mode = s.step().mode;
    safe_steps += last_mode == static_cast<std::uint8_t>(acs::Mode::kSafe) ? 1 : 0;
  }
  EXPECT_EQ(safe_steps, static_cast<int>(task_cfg.controller.valid_steps_to_recover) - 1);
  EXPECT_EQ(last_mode, static_cast<std::uint8_t>(acs::Mode::kStabilize));
  port.drain_health(0.3);
  EXPECT_TRUE(port.stats().last_health.link_ok);
  stop_task(task, log);
}

TEST(LoopbackFaults, BadModeCommandsAreRejectedAndCounted) {
  const auto task_cfg = acs::test::load_task_config_or_fail("acs.toml");
  ChildProcess task;
  const std::string log = log_path("bad_commands");
  ASSERT_TRUE(start_task(task, kSource + "/config/acs.toml", 15, log));
  acs::sim::DdsPort port;
  std::string err;
  ASSERT_TRUE(port.open(port_config(15), &err)) << err;
  Stepper s(acs::test::example1(task_cfg), port, 100.0);
  s.step();
  acs_msg_ModeCommand unknown{};
  unknown.kind = 99;
  EXPECT_FALSE(port.command_raw(unknown));
  acs_msg_ModeCommand not_unit{};
  not_unit.kind = acs_msg_MODE_REORIENT;
  not_unit.t1_s = 500.0;
  not_unit.q_B_t1[0] = 2.0;
  EXPECT_FALSE(port.command_raw(not_unit));
  acs_msg_ModeCommand nan_time = not_unit;
  nan_time.q_B_t1[0] = 1.0;
  nan_time.t1_s = std::nan("");
  EXPECT_FALSE(port.command_raw(nan_time));
  acs_msg_ModeCommand standby{};
  standby.kind = acs_msg_MODE_STANDBY;
  EXPECT_TRUE(port.command_raw(standby));
  const acs_msg_ControllerHealth& h = port.stats().last_health;
  EXPECT_EQ(h.commands_rejected, 3u);
  EXPECT_EQ(h.commands_accepted, 1u);
  // Each acknowledged by its own counter, with the task's status for it.
  const acs::sim::DdsPortStats& st = port.stats();
  ASSERT_EQ(st.commands.size(), 4u);
  EXPECT_EQ(st.commands_refused, 3u);
  EXPECT_EQ(st.commands_accepted, 1u);
  EXPECT_EQ(st.commands_unacknowledged, 0u);
  EXPECT_EQ(st.commands[0].status, static_cast<std::uint8_t>(acs::Status::kBadMode));
  EXPECT_EQ(st.commands[3].status, static_cast<std::uint8_t>(acs::Status::kOk));
  for (std::size_t i = 0; i < st.commands.size(); ++i) {
    EXPECT_EQ(st.commands[i].counter, i + 1);
    EXPECT_TRUE(st.commands[i].acknowledged) << i;
  }
  EXPECT_EQ(s.step().mode, static_cast<std::uint8_t>(acs::Mode::kStandby));
  stop_task(task, log);
}

TEST(LoopbackModes, ReorientCommandDuringStabilizeStartsTheManoeuvre) {
  const auto task_cfg = acs::test::load_task_config_or_fail("acs.toml");
  auto sc = acs::test::example1(task_cfg);
  acs::sim::TimedCommand cmd;
  cmd.t_s = 300.0;
  cmd.kind = acs::sim::TimedCommand::Kind::kReorient;
  cmd.t1_s = 900.0;
  cmd.q_B_t1 = Vec3(0.0, 0.6, -0.8);
  sc.commands.push_back(cmd);
  ChildProcess task;
  const std::string log = log_path("reorient_during_stabilize");
  ASSERT_TRUE(start_task(task, kSource + "/config/acs.toml", 16, log));
  acs::sim::DdsPort port;
  std::string err;
  ASSERT_TRUE(port.open(port_config(16), &err)) << err;
  Stepper s(sc, port, 1200.0);
  bool saw_plan = false;
  while (!s.sim.done()) {
    const auto& r = s.step();
    if (r.t_s < 299.95) {
      ASSERT_EQ(r.mode, static_cast<std::uint8_t>(acs::Mode::kStabilize));
    } else {
      ASSERT_EQ(r.mode, static_cast<std::uint8_t>(acs::Mode::kReorient)) << r.t_s;
      saw_plan = saw_plan || r.qhat_valid;
    }
  }
  EXPECT_TRUE(saw_plan);
  const acs::sim::Summary sum = s.sim.summary();
  ASSERT_TRUE(sum.has_terminal);
  EXPECT_LT(sum.terminal_error_deg, 1e-2);
  EXPECT_EQ(sum.commands_refused, 0u);
  stop_task(task, log);
}

TEST(LoopbackStartup, TaskStartedAfterTheSimulator) {
  const auto task_cfg = acs::test::load_task_config_or_fail("acs.toml");
  ChildProcess task;
  const std::string log = log_path("task_after_sim");
  ASSERT_TRUE(start_task(task, kSource + "/config/acs.toml", 17, log, true, ACS_TASK_EXE, {}, 2.0));
  acs::sim::DdsPort port;
  std::string err;
  ASSERT_TRUE(port.open(port_config(17), &err)) << err;  // waits for the task
  Stepper s(acs::test::example1(task_cfg), port, 20.0);
  while (!s.sim.done()) {
    ASSERT_TRUE(s.step().reply_received);
  }
  stop_task(task, log);
}

TEST(LoopbackStartup, TaskStartedBeforeTheSimulatorWaitsWithZeroTorque) {
  ChildProcess task;
  const std::string log = log_path("task_before_sim");
  ASSERT_TRUE(start_task(task, kSource + "/config/acs.toml", 18, log, false));  // realtime
  const timespec wait{2, 0};  // longer than sample_timeout_s: the never-received timer fires
  nanosleep(&wait, nullptr);
  acs::sim::DdsPortConfig pc = port_config(18, false);
  acs::sim::DdsPort port;
  std::string err;
  ASSERT_TRUE(port.open(pc, &err)) << err;
  port.drain_health(1.2);
  ASSERT_TRUE(port.stats().have_health);
  EXPECT_FALSE(port.stats().last_health.link_ok);
  // Never received: a start-up timeout, counted once, and no link loss (issue 14: a clean
  // start is not a loss).
  EXPECT_EQ(port.stats().last_health.startup_timeouts, 1u);
  EXPECT_EQ(port.stats().last_health.link_losses, 0u);
  EXPECT_EQ(port.stats().last_health.cycles, 0u);
  EXPECT_EQ(port.stats().last_health.safe_entries, 0u);  // no stream lost: no SAFE latch
  stop_task(task, log);
}

TEST(LoopbackRealtime, FiftyHertzForTenSecondsKeepsRate) {
  // A 50 Hz copy of the Example 1 controller configuration.
  std::string text = acs::test::read_file(kSource + "/config/acs.toml");
  const std::string from = "rate_hz = 10.0";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "rate_hz = 50.0");
  const std::string cfg_path = std::string(ACS_BINARY_DIR) + "/acs-50hz.toml";
  std::ofstream(cfg_path) << text;
  acs::task::TaskConfig task_cfg;
  acs::task::ConfigError cerr;
  ASSERT_TRUE(acs::task::load_task_config(cfg_path.c_str(), task_cfg, cerr)) << cerr.message;

  ChildProcess task;
  const std::string log = log_path("realtime_50hz");
  ASSERT_TRUE(start_task(task, cfg_path, 19, log, false));
  acs::sim::DdsPortConfig pc = port_config(19, false);
  pc.control_period_s = 0.02;
  acs::sim::DdsPort port;
  std::string err;
  ASSERT_TRUE(port.open(pc, &err)) << err;
  Stepper s(acs::test::example1(task_cfg), port, 10.0);
  while (!s.sim.done()) {
    s.step();
  }
  port.drain_health(0.3);
  const acs_msg_ControllerHealth& h = port.stats().last_health;
  std::printf("realtime 50 Hz: cycles %llu, slips %llu, max wake late %.3f ms, max exec %.3f ms\n",
              static_cast<unsigned long long>(h.cycles),
              static_cast<unsigned long long>(h.cycle_slips), h.max_wake_late_ns * 1e-6,
              h.max_exec_ns * 1e-6);
  // 10 s at 50 Hz is 500 ticks; the bounds are generous (shared 2-core machine).
  EXPECT_GE(h.cycles, 400u);
  EXPECT_LE(h.cycle_slips, 50u);
  EXPECT_GE(port.stats().replies, 400u);
  EXPECT_LT(s.sim.summary().psi_final_deg, s.sim.summary().psi0_deg);
  stop_task(task, log);
}

#ifdef ACS_NO_ALLOC_COUNT
TEST(LoopbackHeap, NoAllocationOnTheControlThreadAfterWarmup) {
  GTEST_SKIP() << "sanitizer build: ASan replaces malloc; the probe runs in ordinary builds";
}
#else
TEST(LoopbackHeap, NoAllocationOnTheControlThreadAfterWarmup) {
  const auto task_cfg = acs::test::load_task_config_or_fail("acs.toml");
  ChildProcess task;
  const std::string log = log_path("alloc_probe");
  ASSERT_TRUE(start_task(task, kSource + "/config/acs.toml", 20, log, true, ACS_TASK_PROBE_EXE,
                         {"--alloc-probe-warmup", "300"}));
  acs::sim::DdsPort port;
  std::string err;
  ASSERT_TRUE(port.open(port_config(20), &err)) << err;
  // 300 warm-up cycles, then 10 500 counted (1080 s at 10 Hz).
  const Trace t = fly(acs::test::example1(task_cfg), port, 1080.0);
  EXPECT_EQ(port.stats().reply_timeouts, 0u);
  ASSERT_EQ(t.psi_deg.size(), 10801u);
  stop_task(task, log);
  const std::string out = acs::test::read_file(log);
  EXPECT_NE(out.find("alloc_probe: counting on the control thread"), std::string::npos) << out;
  // Nothing allocates on the control thread, Cyclone included: the control thread takes by
  // reference and hands the torques and the loans' release to the bus's output thread, so it
  // never touches Cyclone's free lists (docs/allocations.md). The probe also counts the
  // control thread's calls into Cyclone's write and take paths and fails on any.
  const std::size_t at = out.find("alloc_probe: allocations=");
  ASSERT_NE(at, std::string::npos) << out;
  unsigned long long all = 0, project = 0, cyclone = 0;
  ASSERT_EQ(std::sscanf(out.c_str() + at, "alloc_probe: allocations=%llu project=%llu cyclone=%llu",
                        &all, &project, &cyclone), 3) << out;
  std::printf("control-thread allocations over 10 500 cycles: project %llu, Cyclone %llu\n",
              project, cyclone);
  EXPECT_EQ(project, 0u) << out;
  EXPECT_EQ(cyclone, 0u) << out;
}

#endif

}  // namespace
