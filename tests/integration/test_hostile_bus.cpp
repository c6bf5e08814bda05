// SPDX-License-Identifier: Apache-2.0
// Issue 12, defects 1, 2, 5 and 10 end to end: the real acs_task over Cyclone DDS, the
// simulator side (acs::sim::DdsPort, the well-behaved sensor writer) and a second process on
// the bus (hostile_writer) that publishes what the test tells it.
//
// Each test has its own DDS domain (190..195, no other test uses them) and this test process's
// discovery tag (tests/support/process.hpp). Every wait is bounded; every child is stopped.
//
// The task binary: $ACS_TASK_EXE if set, else the one of this build. The assertions judge the
// task first by what the simulator side observes (answers, reply timeouts, the TorqueCommand
// mode, which of the hostile writer's samples were answered), then by its ControllerHealth,
// so the same test binary can be run against an older acs_task (whose ControllerHealth type
// differs: there the health assertions fail for want of health, after the observed ones).
#include <gtest/gtest.h>
#include <signal.h>
#include <time.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "../support/examples.hpp"
#include "../support/process.hpp"
#include "acs/controller.hpp"
#include "acs/status.hpp"
#include "acs_sim/dds_port.hpp"
#include "acs_sim/simulation.hpp"

namespace {

using acs::test::ChildProcess;

const std::string kSource = ACS_SOURCE_DIR;
const std::string kUri =
    "CYCLONEDDS_URI=" + acs::test::dds_uri(kSource + "/config/cyclonedds-loopback.xml");
const bool kUriSet = [] {
  return setenv("CYCLONEDDS_URI", kUri.substr(kUri.find('=') + 1).c_str(), 1) == 0;
}();

constexpr std::uint64_t kMaxU64 = 18446744073709551615ULL;
constexpr std::uint8_t kStandby = static_cast<std::uint8_t>(acs::Mode::kStandby);
constexpr std::uint8_t kStabilize = static_cast<std::uint8_t>(acs::Mode::kStabilize);
constexpr std::uint8_t kSafe = static_cast<std::uint8_t>(acs::Mode::kSafe);

std::string task_exe() {
  const char* e = std::getenv("ACS_TASK_EXE");
  return e != nullptr && *e != '\0' ? std::string(e) : std::string(ACS_TASK_EXE_DEFAULT);
}

std::string out_path(const std::string& name) {
  return std::string(ACS_BINARY_DIR) + "/hostile_" + name;
}

double mono_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

void pause_s(double s) {
  const timespec t{static_cast<time_t>(s), static_cast<long>((s - static_cast<double>(static_cast<time_t>(s))) * 1e9)};
  nanosleep(&t, nullptr);
}

bool log_has(const std::string& log, const std::string& what) {
  return acs::test::read_file(log).find(what) != std::string::npos;
}

// The last line of a log (the task's exit line with its counters).
std::string last_line(const std::string& log) {
  std::string s = acs::test::read_file(log);
  while (!s.empty() && s.back() == '\n') {
    s.pop_back();
  }
  const std::size_t at = s.rfind('\n');
  return at == std::string::npos ? s : s.substr(at + 1);
}

bool start_task(ChildProcess& p, int domain, const std::string& log, bool lockstep,
                const std::string& config = kSource + "/config/acs.toml") {
  std::remove(log.c_str());
  std::vector<std::string> argv = {task_exe(), "--config", config, "--domain", std::to_string(domain)};
  if (lockstep) {
    argv.push_back("--lockstep");
  }
  std::printf("acs_task: %s (domain %d%s)\n", task_exe().c_str(), domain, lockstep ? ", lockstep" : ", realtime");
  return p.start(argv, {kUri}, log);
}

void stop_child(ChildProcess& p, const std::string& what, const std::string& log) {
  if (p.pid() <= 0 || !p.running()) {
    return;
  }
  EXPECT_TRUE(p.signal(SIGTERM)) << what;
  int code = -1;
  if (!p.wait(10.0, code)) {
    ADD_FAILURE() << what << " did not stop on SIGTERM within 10 s";
    p.signal(SIGKILL);
    p.wait(5.0, code);
  }
  std::printf("%s exit %d: %s\n", what.c_str(), code, last_line(log).c_str());
}

void stop_task(ChildProcess& task, const std::string& log) {
  ASSERT_TRUE(task.signal(SIGTERM));
  int code = -1;
  const bool stopped = task.wait(10.0, code);
  if (!stopped) {
    task.signal(SIGKILL);
    task.wait(5.0, code);
  }
  EXPECT_TRUE(stopped) << "acs_task did not stop on SIGTERM within 10 s";
  EXPECT_EQ(code, 0) << acs::test::read_file(log);
  std::printf("acs_task exit line: %s\n", last_line(log).c_str());
}

// A hostile_writer child with the test's CYCLONEDDS_URI.
struct Hostile {
  ChildProcess p;
  std::string log;
  std::string go_file;
  bool start(const std::string& name, int domain, std::vector<std::string> args, bool with_go) {
    log = out_path(name + ".hostile.log");
    std::remove(log.c_str());
    std::vector<std::string> argv = {HOSTILE_WRITER_EXE, "--domain", std::to_string(domain)};
    if (with_go) {
      go_file = out_path(name + ".go");
      std::remove(go_file.c_str());
      argv.push_back("--go-file");
      argv.push_back(go_file);
    }
    argv.insert(argv.end(), args.begin(), args.end());
    return p.start(argv, {kUri}, log);
  }
  void go() const { std::fclose(std::fopen(go_file.c_str(), "w")); }
  bool has(const std::string& what) const { return log_has(log, what); }
  // The sample sequences the task answered, as the hostile writer saw them (0: SAFE zeros).
  std::set<std::uint64_t> answered() const {
    std::set<std::uint64_t> out;
    const std::string text = acs::test::read_file(log);
    const std::string key = "hostile_writer: reply sample_sequence=";
    for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
      out.insert(std::strtoull(text.c_str() + at + key.size(), nullptr, 10));
    }
    return out;
  }
  void finish() {
    int code = -1;
    if (p.pid() > 0 && !p.wait(10.0, code)) {
      ADD_FAILURE() << "hostile_writer did not finish within 10 s";
      stop_child(p, "hostile_writer", log);
    }
    if (!go_file.empty()) {
      std::remove(go_file.c_str());
    }
  }
  ~Hostile() {
    if (p.pid() > 0 && p.running()) {
      p.signal(SIGKILL);
      int code = 0;
      p.wait(5.0, code);
    }
  }
};

// The simulator side: DdsPort (the well-behaved sensor writer, a DDS writer of its own) and
// Example 1 stepped by hand, at a bounded wall-clock cadence so that the test can act between
// steps while the link stays up (sample_timeout_s 1 s).
class Flight {
 public:
  Flight(int domain, bool lockstep, const acs::task::TaskConfig& task_cfg) {
    acs::sim::DdsPortConfig c;
    c.domain_id = static_cast<std::uint32_t>(domain);
    c.lockstep = lockstep;
    c.reply_timeout_s = 1.0;
    c.connect_timeout_s = 20.0;
    c.no_answer_timeout_s = 120.0;  // the old task's silences are measured, not aborted
    std::string err;
    ok = port.open(c, &err);
    EXPECT_TRUE(ok) << err;
    if (!ok) {
      return;
    }
    acs::sim::SimulationConfig sc = acs::test::example1(task_cfg);
    sc.duration_s = 1500.0;
    ok = sim.configure(sc, port, &err);
    EXPECT_TRUE(ok) << err;
  }
  // One step; false when the run cannot go on (done, or the port gave up).
  bool step() {
    if (!ok || sim.done() || aborted) {
      return false;
    }
    try {
      const acs::sim::StepRecord& r = sim.step();
      ++steps;
      if (r.reply_received) {
        ++replies;
        modes.push_back(r.mode);
      } else {
        modes.push_back(0xFF);  // no answer this step
      }
    } catch (const acs::sim::DdsRunError& e) {
      aborted = true;
      abort_reason = e.what();
      return false;
    }
    return true;
  }
  // Steps every cadence_s until pred() holds, `max_steps` steps were made or max_wall_s passed.
  template <typename Pred>
  bool pump_until(Pred&& pred, int max_steps, double max_wall_s, double cadence_s = 0.02) {
    const double until = mono_s() + max_wall_s;
    for (int i = 0; i < max_steps && mono_s() < until; ++i) {
      if (pred()) {
        return true;
      }
      if (!step()) {
        break;
      }
      if (cadence_s > 0.0) {
        pause_s(cadence_s);
      }
    }
    return pred();
  }
  void pump(int n, double max_wall_s, double cadence_s = 0.02) {
    pump_until([] { return false; }, n, max_wall_s, cadence_s);
  }
  std::uint64_t timeouts() const { return port.stats().reply_timeouts; }
  const acs_msg_ControllerHealth& health() const { return port.stats().last_health; }
  bool have_health() const { return port.stats().have_health; }
  // Of the steps from `from` on: answered in `mode`, answered otherwise, unanswered.
  void tally(std::size_t from, std::uint8_t mode, int& in_mode, int& other, int& none) const {
    in_mode = other = none = 0;
    for (std::size_t i = from; i < modes.size(); ++i) {
      if (modes[i] == 0xFF) {
        ++none;
      } else if (modes[i] == mode) {
        ++in_mode;
      } else {
        ++other;
      }
    }
  }

  acs::sim::DdsPort port;      // declared before sim: destroyed after it
  acs::sim::Simulation sim;
  bool ok = false;
  bool aborted = false;
  std::string abort_reason;
  std::uint64_t steps = 0;
  std::uint64_t replies = 0;
  std::vector<std::uint8_t> modes;  // per step: the answer's mode, 0xFF when unanswered
};

void print_health(const char* when, const Flight& f) {
  if (!f.have_health()) {
    std::printf("%s: no ControllerHealth received\n", when);
    return;
  }
  const acs_msg_ControllerHealth& h = f.health();
  std::printf("%s: health mode %u link_ok %d cycles %llu received %llu other_writer %llu missing %llu "
              "out_of_order %llu jumps %llu ahead %llu switches %llu restarts %llu resyncs %llu "
              "cmd accepted %llu rejected %llu replayed %llu last cmd %llu/%llx/%u\n",
              when, h.mode, h.link_ok ? 1 : 0, (unsigned long long)h.cycles,
              (unsigned long long)h.samples_received, (unsigned long long)h.samples_other_writer,
              (unsigned long long)h.samples_missing, (unsigned long long)h.samples_out_of_order,
              (unsigned long long)h.sequence_jumps, (unsigned long long)h.samples_ahead,
              (unsigned long long)h.sample_writer_switches, (unsigned long long)h.stream_restarts,
              (unsigned long long)h.resyncs, (unsigned long long)h.commands_accepted,
              (unsigned long long)h.commands_rejected, (unsigned long long)h.commands_replayed,
              (unsigned long long)h.last_command_counter, (unsigned long long)h.last_command_writer,
              h.last_command_status);
}

// ---------------------------------------------------------------------------------------------
// Defect 1: one sample (sequence 2^64-1, time 9e18) from another writer must not lock the
// well-behaved writer out.

void lockstep_one_wild_sample(int domain, bool nan, const std::string& name) {
  const auto task_cfg = acs::test::load_task_config_or_fail("acs.toml");
  ChildProcess task;
  const std::string log = out_path(name + ".task.log");
  ASSERT_TRUE(start_task(task, domain, log, true));
  {
    Flight f(domain, true, task_cfg);
    ASSERT_TRUE(f.ok) << acs::test::read_file(log);
    f.pump(30, 10.0);
    ASSERT_EQ(f.replies, 30u) << "before the hostile sample";

    Hostile h;
    std::vector<std::string> args = {"--sample", std::to_string(kMaxU64) + ",9000000000000000000" +
                                                     (nan ? ",nan" : ""),
                                     "--linger", "0.3"};
    ASSERT_TRUE(h.start(name, domain, args, true));
    // Keep flying (the link stays up) while it joins the bus.
    EXPECT_TRUE(f.pump_until([&] { return h.has("hostile_writer: matched"); }, 100000, 30.0))
        << acs::test::read_file(h.log);
    // Between two steps (no good sample in flight: the keyless KEEP_LAST 1 history must not
    // lose one of them to the hostile sample): publish it, let the task take it.
    h.go();
    const double until = mono_s() + 5.0;
    while (!h.has("hostile_writer: wrote sample") && mono_s() < until) {
      pause_s(0.005);
    }
    EXPECT_TRUE(h.has("hostile_writer: wrote sample")) << acs::test::read_file(h.log);
    pause_s(0.1);
    const std::uint64_t timeouts_before = f.timeouts();
    const std::size_t from = f.modes.size();
    f.pump(40, 12.0);
    h.finish();
    f.pump(20, 8.0);
    int stabilize = 0, other = 0, none = 0;
    f.tally(from, kStabilize, stabilize, other, none);
    const std::uint64_t new_timeouts = f.timeouts() - timeouts_before;
    std::printf("%s: after the hostile sample: %zu steps, %d answered STABILIZE, %d answered in "
                "another mode, %d unanswered, %llu reply timeouts%s%s\n",
                name.c_str(), f.modes.size() - from, stabilize, other, none,
                (unsigned long long)new_timeouts, f.aborted ? "; aborted: " : "",
                f.abort_reason.c_str());
    // What the simulator side observes: every sample of the real sensor still answered, in
    // STABILIZE, with no reply timeout (another writer: not even the resync window applies).
    EXPECT_FALSE(f.aborted) << f.abort_reason;
    EXPECT_EQ(new_timeouts, 0u);
    EXPECT_EQ(none, 0);
    EXPECT_EQ(other, 0);
    EXPECT_EQ(stabilize, 60);
    // The hostile sample itself was not answered (refused before the controller).
    EXPECT_EQ(h.answered().count(kMaxU64), 0u) << acs::test::read_file(h.log);
    // The task's own account of it.
    f.port.drain_health(0.3);
    print_health(name.c_str(), f);
    EXPECT_TRUE(f.have_health()) << "no ControllerHealth (an acs_task of another type?)";
    if (f.have_health()) {
      EXPECT_GE(f.health().samples_other_writer, 1u);
      EXPECT_LT(f.health().samples_missing, 1000u);
      EXPECT_EQ(f.health().mode, kStabilize);
      EXPECT_TRUE(f.health().link_ok);
    }
  }
  stop_task(task, log);
}

TEST(HostileBus, Defect1LockstepWildSampleWithNaNDataDoesNotLockOut) {
  lockstep_one_wild_sample(190, true, "d1_lockstep_nan");
}

TEST(HostileBus, Defect1LockstepWildSampleWithValidDataDoesNotLockOut) {
  lockstep_one_wild_sample(191, false, "d1_lockstep_valid");
}

TEST(HostileBus, Defect1RealtimeWildSampleDoesNotHoldSafe) {
  const auto task_cfg = acs::test::load_task_config_or_fail("acs.toml");
  const int domain = 192;
  const std::string name = "d1_realtime";
  // acs.toml with a sample history of 8: in realtime the task takes at its own tick, and with
  // the default KEEP_LAST 1 the next sample of the real sensor would usually replace the
  // hostile one in the (keyless) history before the task sees it. With 8 the task surely
  // takes it, in a batch with the real sensor's samples.
  std::string text = acs::test::read_file(kSource + "/config/acs.toml");
  const std::string from_text = "history_depth = 1 ";
  ASSERT_NE(text.find(from_text), std::string::npos);
  text.replace(text.find(from_text), from_text.size(), "history_depth = 8 ");
  const std::string cfg_path = out_path(name + ".toml");
  {
    FILE* out = std::fopen(cfg_path.c_str(), "w");
    ASSERT_NE(out, nullptr);
    std::fputs(text.c_str(), out);
    std::fclose(out);
  }
  ChildProcess task;
  const std::string log = out_path(name + ".task.log");
  ASSERT_TRUE(start_task(task, domain, log, false, cfg_path));
  {
    Flight f(domain, false, task_cfg);  // realtime: paced by the port at 10 Hz
    ASSERT_TRUE(f.ok) << acs::test::read_file(log);
    f.pump(30, 10.0, 0.0);
    int in_mode = 0, other = 0, none = 0;
    f.tally(10, kStabilize, in_mode, other, none);
    EXPECT_GE(in_mode, 15) << "STABILIZE before the hostile sample";

    Hostile h;
    ASSERT_TRUE(h.start(name, domain, {"--sample", std::to_string(kMaxU64) + ",9000000000000000000",
                                      "--linger", "0.3"}, false));
    EXPECT_TRUE(f.pump_until([&] { return h.has("hostile_writer: wrote sample"); }, 300, 30.0, 0.0))
        << acs::test::read_file(h.log);
    // 1.5 s (more than the link timeout, as long as the resync window plus margin) to settle,
    // then 4 s that must be STABILIZE throughout.
    f.pump(15, 5.0, 0.0);
    const std::size_t from = f.modes.size();
    f.pump(40, 10.0, 0.0);
    h.finish();
    int stabilize = 0, safe = 0;
    f.tally(from, kStabilize, stabilize, other, none);
    for (std::size_t i = from; i < f.modes.size(); ++i) {
      safe += f.modes[i] == kSafe ? 1 : 0;
    }
    std::printf("%s: from 1.5 s after the hostile sample: %zu steps, %d answered STABILIZE, %d SAFE, "
                "%d other, %d without a torque\n",
                name.c_str(), f.modes.size() - from, stabilize, safe, other - safe, none);
    EXPECT_FALSE(f.aborted) << f.abort_reason;
    EXPECT_EQ(safe, 0);
    EXPECT_GE(stabilize, 34) << "of 40 steps (a tick may miss one on a loaded machine)";
    // The last health seen while flying (at least one a second): after the flight stops the
    // link would time out.
    print_health(name.c_str(), f);
    EXPECT_TRUE(f.have_health()) << "no ControllerHealth (an acs_task of another type?)";
    if (f.have_health()) {
      EXPECT_GE(f.health().samples_other_writer, 1u);
      EXPECT_LT(f.health().samples_missing, 1000u);
      EXPECT_EQ(f.health().mode, kStabilize);
    }
  }
  stop_task(task, log);
}

// ---------------------------------------------------------------------------------------------
// Defect 2: a sensor restart (a new writer whose sequence starts at 1 and time at 0) keeps the
// operator's STANDBY.

TEST(HostileBus, Defect2SensorRestartKeepsOperatorStandby) {
  const auto task_cfg = acs::test::load_task_config_or_fail("acs.toml");
  const int domain = 193;
  const std::string name = "d2_restart";
  ChildProcess task;
  const std::string log = out_path(name + ".task.log");
  ASSERT_TRUE(start_task(task, domain, log, true));
  {
    auto first = std::make_unique<Flight>(domain, true, task_cfg);
    ASSERT_TRUE(first->ok) << acs::test::read_file(log);
    first->pump(20, 10.0);
    acs_msg_ModeCommand standby{};
    standby.kind = acs_msg_MODE_STANDBY;
    first->port.set_reply_timeout(0.3);  // the acknowledgement; short, so the link stays up
    const bool accepted = first->port.command_raw(standby);
    first->port.set_reply_timeout(1.0);
    EXPECT_TRUE(accepted) << "STANDBY acknowledged as accepted";
    const std::size_t from = first->modes.size();
    first->pump(10, 10.0);
    int standby_steps = 0, other = 0, none = 0;
    first->tally(from, kStandby, standby_steps, other, none);
    std::printf("%s: before the restart: %d steps answered STANDBY, %d otherwise, %d unanswered\n",
                name.c_str(), standby_steps, other, none);
    ASSERT_EQ(standby_steps, 10) << "the operator's STANDBY took effect";
    first.reset();  // the sensor process goes away...

    Flight second(domain, true, task_cfg);  // ...and starts again: a new writer, sequence 1, t 0
    ASSERT_TRUE(second.ok) << acs::test::read_file(log);
    second.pump(40, 20.0);
    int after_standby = 0, after_other = 0, after_none = 0;
    second.tally(0, kStandby, after_standby, after_other, after_none);
    std::printf("%s: after the restart: %zu steps, %d answered STANDBY, %d answered in another mode "
                "(first of them: %u), %d unanswered, %llu reply timeouts\n",
                name.c_str(), second.modes.size(), after_standby, after_other,
                [&] {
                  for (std::uint8_t m : second.modes) {
                    if (m != 0xFF && m != kStandby) return static_cast<unsigned>(m);
                  }
                  return 0xFFu;
                }(),
                after_none, (unsigned long long)second.timeouts());
    EXPECT_FALSE(second.aborted) << second.abort_reason;
    EXPECT_EQ(after_other, 0) << "a restart must not change the commanded mode";
    EXPECT_GE(after_standby, 30) << "of 40 steps (the resync window may cost the first ones)";
    EXPECT_LE(second.timeouts(), 2u) << "at most the resynchronization window (1 s)";
    second.port.drain_health(0.3);
    print_health(name.c_str(), second);
    EXPECT_TRUE(second.have_health()) << "no ControllerHealth (an acs_task of another type?)";
    if (second.have_health()) {
      EXPECT_EQ(second.health().mode, kStandby);
      EXPECT_GE(second.health().sample_writer_switches, 1u);
    }
  }
  stop_task(task, log);
}

// ---------------------------------------------------------------------------------------------
// Defect 5: a ModeCommand counter of 2^64-1 from one writer must not lock a later operator
// out; a repeat from the same writer is still refused.

TEST(HostileBus, Defect5HugeCommandCounterDoesNotLockOutANewOperator) {
  const auto task_cfg = acs::test::load_task_config_or_fail("acs.toml");
  const int domain = 194;
  const std::string name = "d5_commands";
  ChildProcess task;
  const std::string log = out_path(name + ".task.log");
  ASSERT_TRUE(start_task(task, domain, log, true));
  {
    Flight f(domain, true, task_cfg);
    ASSERT_TRUE(f.ok) << acs::test::read_file(log);
    f.pump(20, 10.0);

    // Writer A: STABILIZE (the mode it is in: no visible change) with counter 2^64-1.
    Hostile a;
    ASSERT_TRUE(a.start(name + "_a", domain,
                        {"--command", std::to_string(kMaxU64) + ",1", "--linger", "0.3"}, false));
    EXPECT_TRUE(f.pump_until([&] { return a.has("hostile_writer: done"); }, 100000, 30.0))
        << acs::test::read_file(a.log);
    a.finish();
    f.pump(10, 5.0);
    print_health("after writer A", f);
    const std::uint64_t writer_a =
        f.have_health() && f.health().last_command_counter == kMaxU64 ? f.health().last_command_writer : 0;

    // Writer B, a fresh operator: STANDBY with counter 1, then SAFE with counter 1 again.
    Hostile b;
    ASSERT_TRUE(b.start(name + "_b", domain,
                        {"--command", "1,0", "--sleep", "1.5", "--command", "1,3", "--linger", "0.5"},
                        false));
    std::set<std::tuple<std::uint64_t, std::uint64_t, unsigned>> acks;  // counter, writer, status
    auto record = [&] {
      if (f.have_health()) {
        const acs_msg_ControllerHealth& hh = f.health();
        acks.insert({hh.last_command_counter, hh.last_command_writer, hh.last_command_status});
      }
      return b.has("hostile_writer: done");
    };
    EXPECT_TRUE(f.pump_until(record, 100000, 30.0)) << acs::test::read_file(b.log);
    b.finish();
    const std::size_t from = f.modes.size();
    f.pump(10, 5.0);
    record();
    int standby_steps = 0, other = 0, none = 0;
    f.tally(from, kStandby, standby_steps, other, none);
    unsigned last_mode = 0xFF;
    for (std::uint8_t m : f.modes) {
      last_mode = m != 0xFF ? m : last_mode;
    }
    std::printf("%s: after writer B: last 10 steps %d answered STANDBY, %d otherwise, %d unanswered "
                "(last mode %u)\n", name.c_str(), standby_steps, other, none, last_mode);
    for (const auto& [counter, writer, status] : acks) {
      std::printf("%s: acknowledged counter %llu writer %llx status %u\n", name.c_str(),
                  (unsigned long long)counter, (unsigned long long)writer, status);
    }
    // The simulator side: B's STANDBY took effect, B's repeated counter (SAFE) did not.
    EXPECT_EQ(standby_steps, 10) << "last mode " << last_mode;
    EXPECT_EQ(other, 0);
    // The task's acknowledgements.
    f.port.drain_health(0.3);
    print_health(name.c_str(), f);
    EXPECT_TRUE(f.have_health()) << "no ControllerHealth (an acs_task of another type?)";
    if (f.have_health()) {
      EXPECT_NE(writer_a, 0u) << "writer A's command acknowledged as accepted";
      std::uint64_t writer_b = 0;
      for (const auto& [counter, writer, status] : acks) {
        if (counter == 1 && status == 0 && writer != 0 && writer != writer_a) {
          writer_b = writer;
        }
      }
      EXPECT_NE(writer_b, 0u) << "writer B's counter 1 acknowledged as accepted";
      EXPECT_EQ(acks.count({1, writer_b, static_cast<unsigned>(acs::Status::kRepeatedCommand)}), 1u)
          << "writer B's repeat refused as a repeat";
      EXPECT_EQ(f.health().commands_accepted, 2u);
      EXPECT_EQ(f.health().commands_replayed, 1u);
      EXPECT_EQ(f.health().mode, kStandby);
    }
  }
  stop_task(task, log);
}

// ---------------------------------------------------------------------------------------------
// Defect 10: a sample whose source timestamp is 10 s in the future is refused and counted.

TEST(HostileBus, Defect10SourceTimestampInTheFutureIsRefused) {
  const auto task_cfg = acs::test::load_task_config_or_fail("acs.toml");
  const int domain = 195;
  const std::string name = "d10_ahead";
  ChildProcess task;
  const std::string log = out_path(name + ".task.log");
  ASSERT_TRUE(start_task(task, domain, log, true));
  {
    // The simulator side only listens (health); the hostile writer is the only sensor writer,
    // so its samples are judged by their own stream and clock.
    Flight f(domain, true, task_cfg);
    ASSERT_TRUE(f.ok) << acs::test::read_file(log);
    Hostile h;
    ASSERT_TRUE(h.start(name, domain,
                        {"--sample", "1,100000000", "--sleep", "0.2", "--sample",
                         "2,200000000,ahead=10", "--sleep", "0.2", "--sample", "3,300000000",
                         "--linger", "0.5"},
                        false));
    h.finish();
    EXPECT_TRUE(h.has("hostile_writer: done")) << acs::test::read_file(h.log);
    const std::set<std::uint64_t> answered = h.answered();
    std::string list;
    for (std::uint64_t s : answered) {
      list += " " + std::to_string(s);
    }
    std::printf("%s: answered sample sequences:%s\n", name.c_str(), list.c_str());
    EXPECT_EQ(answered.count(1), 1u) << list;
    EXPECT_EQ(answered.count(2), 0u) << "the sample 10 s ahead was answered:" << list;
    EXPECT_EQ(answered.count(3), 1u) << list;
    f.port.drain_health(0.5);
    print_health(name.c_str(), f);
    EXPECT_TRUE(f.have_health()) << "no ControllerHealth (an acs_task of another type?)";
    if (f.have_health()) {
      EXPECT_EQ(f.health().samples_ahead, 1u);
      EXPECT_EQ(f.health().cycles, 2u);
    }
  }
  stop_task(task, log);
}

}  // namespace
