// SPDX-License-Identifier: Apache-2.0
// acs_ctl, the operator's console, against a running acs_task over DDS on loopback (issue 14
// items 5 and 6): each command waits for the acknowledgement of that command and exits 0
// accepted, 1 refused, 2 usage, 3 no answer; health and events as a late joiner sees them
// (TRANSIENT_LOCAL); bad input never reaches the bus; no task is a bounded wait.
// Isolation: this test process's own discovery tag (support/process.hpp), domains 70..73.
#include <gtest/gtest.h>
#include <signal.h>
#include <time.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "../support/process.hpp"

namespace {

namespace fs = std::filesystem;
using acs::test::ChildProcess;
using acs::test::read_file;
using nlohmann::json;

const std::string kSource = ACS_SOURCE_DIR;
const std::string kConfig = kSource + "/config/acs.toml";
const std::string kUri =
    "CYCLONEDDS_URI=" + acs::test::dds_uri(kSource + "/config/cyclonedds-loopback.xml");

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(ACS_BINARY_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct Result {
  int code = -1;
  std::string out;  // stdout and stderr
  double seconds = 0.0;
};

Result ctl(const fs::path& dir, const std::vector<std::string>& args, double limit_s = 30.0) {
  static int n = 0;
  const fs::path log = dir / ("ctl" + std::to_string(++n) + ".log");
  std::vector<std::string> argv = {ACS_CTL_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess p;
  Result r;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(p.start(argv, {kUri, "ACS_LOG_PRIORITY_PREFIX=0"}, log.string()));
  EXPECT_TRUE(p.wait(limit_s, r.code)) << "acs_ctl did not finish: " << read_file(log.string());
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.out = read_file(log.string());
  return r;
}

std::vector<std::string> base(int domain, double timeout_s = 5.0) {
  return {"--config", kConfig, "--domain", std::to_string(domain), "--timeout",
          std::to_string(timeout_s)};
}
std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

std::vector<json> json_lines(const std::string& text) {
  std::vector<json> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) {
    if (!line.empty() && line[0] == '{') {
      out.push_back(json::parse(line));
    }
  }
  return out;
}

class TaskOnDomain {
 public:
  TaskOnDomain(const fs::path& dir, int domain, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv = {ACS_TASK_EXE, "--config", kConfig, "--domain",
                                     std::to_string(domain), "--lockstep"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    log_ = (dir / "task.log").string();
    EXPECT_TRUE(task_.start(argv, {kUri, "ACS_LOG_PRIORITY_PREFIX=1"}, log_));
  }
  ~TaskOnDomain() { stop(); }
  int stop() {
    if (!stopped_) {
      stopped_ = true;
      task_.signal(SIGTERM);
      EXPECT_TRUE(task_.wait(15.0, code_));
    }
    return code_;
  }
  std::string log() const { return read_file(log_); }

 private:
  ChildProcess task_;
  std::string log_;
  bool stopped_ = false;
  int code_ = -1;
};

TEST(Ctl, BadInputIsUsageAndNothingIsSent) {
  const fs::path d = fresh_dir("ctl_bad_input");
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"axis", "0", "0", "2"}, "has norm 2: a unit vector is expected"},
      {{"axis", "1", "zero", "0"}, "'zero' is not a finite number"},
      {{"axis", "1", "0"}, "expected three numbers"},
      {{"target", "nan", "0", "1"}, "'nan' is not a finite number"},
      {{"target", "1e400", "0", "0"}, "'1e400' is not a finite number"},
      {{"mode", "fly"}, "'fly' is not one of standby, stabilize, safe"},
      {{"mode"}, "expected one of standby, stabilize, safe"},
      {{"reorient", "--t1", "100"}, "--t1 S and --q X Y Z are required"},
      {{"reorient", "--t1", "100", "--q", "0", "0", "0"}, "has norm 0"},
      {{"reorient", "--t1", "100", "--q", "1", "0", "0", "--qdot", "0.1", "0", "0"},
       "is not orthogonal to --q"},
      {{"reorient", "--t1", "inf", "--q", "1", "0", "0"}, "'inf' is not a finite number of seconds"},
      {{"health", "--table"}, "unknown argument '--table'"},
      {{"launch"}, "unknown command 'launch'"},
      {{}, "a command is required"},
  };
  for (const Case& c : cases) {
    const Result r = ctl(d, with(base(70, 1.0), c.args));
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << r.out;
    EXPECT_LT(r.seconds, 1.0) << "a usage error must not wait for the bus: " << r.out;
  }
  const Result dom = ctl(d, {"--config", kConfig, "--domain", "231", "health"});
  EXPECT_EQ(dom.code, 2);
  EXPECT_NE(dom.out.find("expected an integer 0..230, got '231'"), std::string::npos) << dom.out;
  const Result t = ctl(d, {"--config", kConfig, "--timeout", "0", "health"});
  EXPECT_EQ(t.code, 2);
  EXPECT_NE(t.out.find("--timeout: expected seconds 0.1..600"), std::string::npos) << t.out;
  const Result cfg = ctl(d, {"--config", (d / "missing.toml").string(), "health"});
  EXPECT_EQ(cfg.code, 2);
  EXPECT_NE(cfg.out.find("missing.toml"), std::string::npos) << cfg.out;
  const Result ver = ctl(d, {"--version"});
  EXPECT_EQ(ver.code, 0);
  EXPECT_TRUE(std::regex_search(ver.out, std::regex("^acs_ctl [0-9]+\\.[0-9]+\\.[0-9]+")))
      << ver.out;
}

TEST(Ctl, NoTaskIsNoAnswerWithinTheTimeout) {
  const fs::path d = fresh_dir("ctl_no_task");
  for (const std::vector<std::string>& cmd :
       {std::vector<std::string>{"mode", "safe"}, {"health"}, {"events"}, {"axis", "0", "0", "1"}}) {
    const Result r = ctl(d, with(base(71, 1.0), cmd));
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(r.out.find("no answer"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("domain 71"), std::string::npos) << r.out;
    EXPECT_GE(r.seconds, 0.9) << r.out;
    EXPECT_LT(r.seconds, 4.0) << "the wait is bounded by --timeout: " << r.out;
  }
}

TEST(Ctl, CommandsAreAcknowledgedAcceptedOrRefusedAndEventsReachALateConsole) {
  const fs::path d = fresh_dir("ctl_commands");
  TaskOnDomain task(d, 72);
  // Accepted: exit 0, the counter printed.
  const Result safe = ctl(d, with(base(72), {"mode", "safe"}));
  ASSERT_EQ(safe.code, 0) << safe.out << task.log();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(safe.out, m, std::regex("accepted \\(counter ([0-9]+), mode SAFE\\)")))
      << safe.out;
  const std::string safe_counter = m[1];
  const Result stab = ctl(d, with(base(72), {"mode", "stabilize"}));
  EXPECT_EQ(stab.code, 0) << stab.out;
  EXPECT_NE(stab.out.find("mode STABILIZE"), std::string::npos) << stab.out;
  // Within the tolerance a vector is normalized and sent.
  const Result axis = ctl(d, with(base(72), {"axis", "0", "0", "1.0005"}));
  EXPECT_EQ(axis.code, 0) << axis.out;
  // Refused by the task (the configuration tracks a ground station): exit 1 with the reason.
  const Result target = ctl(d, with(base(72), {"target", "1", "0", "0"}));
  EXPECT_EQ(target.code, 1) << target.out;
  EXPECT_NE(target.out.find("refused: bad_guidance"), std::string::npos) << target.out;
  // t1 not after the task's clock: refused by the console, nothing sent.
  const Result past = ctl(d, with(base(72), {"reorient", "--t1", "-1", "--q", "0", "1", "0"}));
  EXPECT_EQ(past.code, 2) << past.out;
  EXPECT_NE(past.out.find("is not after the task's time"), std::string::npos) << past.out;

  // Health: a late joiner gets the newest at once (TRANSIENT_LOCAL), as a table or JSON.
  const Result table = ctl(d, with(base(72), {"health"}));
  EXPECT_EQ(table.code, 0) << table.out;
  // No sample yet: the torque is zero and the health says SAFE (the events say the mode the
  // controller is in, STABILIZE: nothing has been lost).
  EXPECT_NE(table.out.find("mode              SAFE"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("link              no sample yet"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("commands_rejected"), std::string::npos) << table.out;
  const Result hj = ctl(d, with(base(72), {"health", "--json"}));
  ASSERT_EQ(hj.code, 0) << hj.out;
  const std::vector<json> h = json_lines(hj.out);
  ASSERT_EQ(h.size(), 1u) << hj.out;
  EXPECT_EQ(h[0]["mode"], "SAFE");
  EXPECT_EQ(h[0]["link_ok"], false);
  EXPECT_EQ(h[0]["cycles"], 0);
  EXPECT_EQ(h[0]["commands_accepted"], 3);
  EXPECT_EQ(h[0]["commands_rejected"], 1);
  EXPECT_EQ(h[0]["last_command_status"], "bad_guidance");

  // Events: the history since start, numbered without a gap, with the acknowledgements.
  const Result ev = ctl(d, with(base(72), {"events", "--json"}));
  ASSERT_EQ(ev.code, 0) << ev.out;
  const std::vector<json> e = json_lines(ev.out);
  ASSERT_GE(e.size(), 8u) << ev.out;
  for (std::size_t i = 0; i < e.size(); ++i) {
    EXPECT_EQ(e[i]["sequence"], i + 1) << ev.out;
  }
  EXPECT_EQ(e[0]["name"], "CONFIG_LOADED");
  EXPECT_EQ(e[1]["name"], "TASK_STARTED");
  int accepted = 0;
  int refused = 0;
  bool safe_entered_by_command = false;
  for (const json& x : e) {
    if (x["name"] == "COMMAND_ACCEPTED") {
      ++accepted;
      if (std::to_string(x["a"][0].get<long long>()) == safe_counter) {
        EXPECT_EQ(x["mode"], "SAFE");
      }
    }
    refused += x["name"] == "COMMAND_REFUSED" ? 1 : 0;
    if (x["name"] == "SAFE_ENTERED") {
      EXPECT_EQ(x["severity"], "warning");
      safe_entered_by_command = x["text"].get<std::string>().find("cause=command") != std::string::npos;
    }
    EXPECT_EQ(x["name"] == "LINK_LOST", false) << "no link existed, none was lost: " << x;
  }
  EXPECT_EQ(accepted, 3);
  EXPECT_EQ(refused, 1);
  EXPECT_TRUE(safe_entered_by_command) << ev.out;

  // The task logged the same events with their syslog priorities.
  EXPECT_EQ(task.stop(), 0);
  const std::string log = task.log();
  EXPECT_NE(log.find("<6>acs_task: event #1 "), std::string::npos) << log;
  EXPECT_TRUE(std::regex_search(log, std::regex("<4>acs_task: event #[0-9]+ t=[0-9.]+ s SAFE_ENTERED cause=command")))
      << log;
  EXPECT_TRUE(std::regex_search(log, std::regex("<4>acs_task: event #[0-9]+ t=[0-9.]+ s COMMAND_REFUSED")))
      << log;
  EXPECT_NE(log.find("<5>acs_task: event"), std::string::npos) << log;  // NO_SAMPLES_YET, TASK_STOPPING
}

// A task flying its samples and torques over shared memory ([dds] shared_memory: no deadline
// QoS on those two) still answers a console that knows nothing of it: commands, health and
// events keep their QoS. Domain 77.
TEST(Ctl, AConsoleMatchesATaskOnSharedMemory) {
  const fs::path d = fresh_dir("ctl_shared_memory");
  TaskOnDomain task(d, 77, {"--shared-memory"});
  const Result h = ctl(d, with(base(77), {"health"}));
  EXPECT_EQ(h.code, 0) << h.out << task.log();
  EXPECT_NE(h.out.find("mode              SAFE"), std::string::npos) << h.out;
  const Result safe = ctl(d, with(base(77), {"mode", "safe"}));
  EXPECT_EQ(safe.code, 0) << safe.out << task.log();
  const Result ev = ctl(d, with(base(77), {"events"}));
  EXPECT_EQ(ev.code, 0) << ev.out;
  EXPECT_NE(ev.out.find("CONFIG_LOADED"), std::string::npos) << ev.out;
}

TEST(Ctl, FollowPrintsNewEventsAsTheyHappen) {
  const fs::path d = fresh_dir("ctl_follow");
  TaskOnDomain task(d, 73);
  ChildProcess follow;
  const fs::path log = d / "follow.log";
  ASSERT_TRUE(follow.start({ACS_CTL_EXE, "--config", kConfig, "--domain", "73", "events", "--follow"},
                           {kUri}, log.string()));
  // Wait until the follower has the history (CONFIG_LOADED), then command.
  for (int i = 0; i < 100 && read_file(log.string()).find("CONFIG_LOADED") == std::string::npos; ++i) {
    const timespec p{0, 50'000'000};
    nanosleep(&p, nullptr);
  }
  const Result safe = ctl(d, with(base(73), {"mode", "safe"}));
  ASSERT_EQ(safe.code, 0) << safe.out;
  std::string text;
  for (int i = 0; i < 100; ++i) {
    text = read_file(log.string());
    if (text.find("COMMAND_ACCEPTED") != std::string::npos) break;
    const timespec p{0, 50'000'000};
    nanosleep(&p, nullptr);
  }
  EXPECT_NE(text.find("SAFE_ENTERED cause=command"), std::string::npos) << text;
  EXPECT_NE(text.find("COMMAND_ACCEPTED"), std::string::npos) << text;
  ASSERT_TRUE(follow.signal(SIGINT));
  int code = -1;
  ASSERT_TRUE(follow.wait(5.0, code)) << "--follow must end on SIGINT";
  EXPECT_EQ(code, 0);
}

}  // namespace
