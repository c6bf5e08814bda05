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
const std::string kUri = "CYCLONEDDS_URI=file://" + kSource + "/config/cyclonedds-loopback.xml";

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
