// SPDX-License-Identifier: Apache-2.0
// acs_task as a systemd Type=notify service, under a fake service manager (a datagram socket
// named by NOTIFY_SOCKET, as systemd's): READY=1 after init, WATCHDOG=1 while the control
// loop advances and none while the control thread is stopped (ptrace stops that one thread
// only: the process and its watchdog thread stay alive, as with a loop blocked in a call),
// STOPPING=1 on SIGTERM. And the log lines' syslog priority prefix when stderr is the
// journal (JOURNAL_STREAM). Timing bounds are generous (a loaded 2-core machine).
// Isolation: this test process's own discovery tag (support/process.hpp), domain 74.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/ptrace.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "../support/process.hpp"

namespace {

namespace fs = std::filesystem;
using acs::test::ChildProcess;
using acs::test::read_file;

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

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The service manager's end: what systemd would receive.
class NotifySocket {
 public:
  struct Message {
    double t = 0.0;
    std::string text;
  };
  explicit NotifySocket(const fs::path& path) : path_(path.string()) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path_.c_str(), sizeof a.sun_path - 1);
    ::unlink(path_.c_str());
    ok_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~NotifySocket() {
    if (fd_ >= 0) ::close(fd_);
    ::unlink(path_.c_str());
  }
  bool ok() const { return ok_; }
  // Everything received within `seconds`.
  std::vector<Message> collect(double seconds) {
    std::vector<Message> out;
    const double end = now_s() + seconds;
    while (true) {
      const double left = end - now_s();
      if (left <= 0) break;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left * 1000) + 1) > 0) {
        char buf[512];
        const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
        if (n > 0) out.push_back({now_s(), std::string(buf, static_cast<std::size_t>(n))});
      }
    }
    return out;
  }
  // Waits up to `seconds` for a message containing `what`; all received meanwhile in *seen.
  bool wait_for(const std::string& what, double seconds, std::vector<Message>* seen = nullptr) {
    const double end = now_s() + seconds;
    while (now_s() < end) {
      for (const Message& m : collect(0.05)) {
        if (seen != nullptr) seen->push_back(m);
        if (m.text.find(what) != std::string::npos) return true;
      }
    }
    return false;
  }

 private:
  std::string path_;
  int fd_ = -1;
  bool ok_ = false;
};

int count(const std::vector<NotifySocket::Message>& ms, const std::string& what, double after = 0.0) {
  int n = 0;
  for (const auto& m : ms) n += (m.t >= after && m.text.find(what) != std::string::npos) ? 1 : 0;
  return n;
}

TEST(Service, ReadyThenPingsOnlyWhileTheLoopAdvancesThenStopping) {
  const fs::path d = fresh_dir("service_watchdog");
  const fs::path sock = d / "notify.sock";
  NotifySocket manager(sock);
  ASSERT_TRUE(manager.ok()) << std::strerror(errno);
  ChildProcess task;
  const fs::path log = d / "task.log";
  // Realtime at 10 Hz; WatchdogSec=1 s: a look every 0.5 s.
  ASSERT_TRUE(task.start({ACS_TASK_EXE, "--config", kConfig, "--domain", "74"},
                         {kUri, "NOTIFY_SOCKET=" + sock.string(), "WATCHDOG_USEC=1000000",
                          "ACS_LOG_PRIORITY_PREFIX=1"},
                         log.string()));
  std::vector<NotifySocket::Message> seen;
  ASSERT_TRUE(manager.wait_for("READY=1", 15.0, &seen)) << read_file(log.string());
  EXPECT_EQ(count(seen, "WATCHDOG=1"), 0) << "no ping before READY";

  // Running: a ping per look.
  const std::vector<NotifySocket::Message> running = manager.collect(2.2);
  EXPECT_GE(count(running, "WATCHDOG=1"), 3) << read_file(log.string());

  // The control thread (the main thread: its tid is the pid) stopped, the rest running.
  const pid_t pid = task.pid();
  if (ptrace(PTRACE_SEIZE, pid, nullptr, nullptr) != 0) {
    GTEST_SKIP() << "ptrace not permitted here (" << std::strerror(errno)
                 << "): the stall cannot be made";
  }
  ASSERT_EQ(ptrace(PTRACE_INTERRUPT, pid, nullptr, nullptr), 0) << std::strerror(errno);
  int st = 0;
  ASSERT_EQ(waitpid(pid, &st, __WALL), pid);
  ASSERT_TRUE(WIFSTOPPED(st));
  const double stalled_at = now_s();
  const std::vector<NotifySocket::Message> stalled = manager.collect(3.0);
  // A look may have been under way as the thread stopped: none after the first second.
  EXPECT_EQ(count(stalled, "WATCHDOG=1", stalled_at + 1.0), 0);
  EXPECT_EQ(count(stalled, "STATUS=control loop stalled"), 1);
  ASSERT_EQ(ptrace(PTRACE_DETACH, pid, nullptr, nullptr), 0) << std::strerror(errno);

  // Resumed: pings again.
  const std::vector<NotifySocket::Message> resumed = manager.collect(2.2);
  EXPECT_GE(count(resumed, "WATCHDOG=1"), 2);
  EXPECT_EQ(count(resumed, "STATUS=running"), 1);

  ASSERT_TRUE(task.signal(SIGTERM));
  EXPECT_TRUE(manager.wait_for("STOPPING=1", 10.0));
  int code = -1;
  ASSERT_TRUE(task.wait(15.0, code));
  EXPECT_EQ(code, 0);
  const std::string text = read_file(log.string());
  EXPECT_NE(text.find("<3>acs_task: the control loop has not advanced for"), std::string::npos) << text;
  EXPECT_NE(text.find("LOOP_STALLED"), std::string::npos) << text;
  EXPECT_NE(text.find("<5>acs_task: the control loop advances again"), std::string::npos) << text;
  EXPECT_NE(text.find("LOOP_RESUMED"), std::string::npos) << text;
  EXPECT_NE(text.find("watchdog_withheld="), std::string::npos) << text;
  EXPECT_EQ(text.find("watchdog_withheld=0 "), std::string::npos) << text;
}

TEST(Service, AWatchdogTooShortForTheRateStopsStartUp) {
  const fs::path d = fresh_dir("service_short");
  NotifySocket manager(d / "notify.sock");
  ASSERT_TRUE(manager.ok());
  ChildProcess task;
  const fs::path log = d / "task.log";
  // 0.15 s: a look every 75 ms, the 10 Hz loop passes every 100 ms.
  ASSERT_TRUE(task.start({ACS_TASK_EXE, "--config", kConfig, "--domain", "74"},
                         {kUri, "NOTIFY_SOCKET=" + (d / "notify.sock").string(),
                          "WATCHDOG_USEC=150000"},
                         log.string()));
  int code = -1;
  ASSERT_TRUE(task.wait(15.0, code));
  EXPECT_EQ(code, 2);
  const std::string text = read_file(log.string());
  EXPECT_NE(text.find("WatchdogSec (0.150 s) is too short"), std::string::npos) << text;
  EXPECT_EQ(count(manager.collect(0.2), "READY=1"), 0);
}

TEST(Service, AMalformedNotifyEnvironmentStopsStartUpWithTheValue) {
  const fs::path d = fresh_dir("service_malformed");
  struct Case {
    std::vector<std::string> env;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"NOTIFY_SOCKET=relative/notify.sock"}, "NOTIFY_SOCKET='relative/notify.sock'"},
      {{"NOTIFY_SOCKET=/run/x.sock", "WATCHDOG_USEC=soon"}, "WATCHDOG_USEC='soon'"},
      {{"NOTIFY_SOCKET=/run/x.sock", "WATCHDOG_USEC=0"}, "WATCHDOG_USEC='0'"},
  };
  int i = 0;
  for (const Case& c : cases) {
    ChildProcess task;
    const fs::path log = d / ("task" + std::to_string(++i) + ".log");
    std::vector<std::string> env = c.env;
    env.push_back(kUri);
    ASSERT_TRUE(task.start({ACS_TASK_EXE, "--config", kConfig, "--domain", "74"}, env, log.string()));
    int code = -1;
    ASSERT_TRUE(task.wait(15.0, code));
    EXPECT_EQ(code, 2);
    EXPECT_NE(read_file(log.string()).find(c.message), std::string::npos) << read_file(log.string());
  }
}

TEST(Service, LogLinesCarryTheirPriorityOnlyWhenStderrIsTheJournal) {
  const fs::path d = fresh_dir("service_journal");
  // stderr is the log file; JOURNAL_STREAM names it (as systemd names its stream socket).
  const fs::path log = d / "journal.log";
  { std::FILE* f = std::fopen(log.c_str(), "w"); ASSERT_NE(f, nullptr); std::fclose(f); }
  struct stat s {};
  ASSERT_EQ(::stat(log.c_str(), &s), 0);
  const std::string mine = "JOURNAL_STREAM=" + std::to_string(s.st_dev) + ":" + std::to_string(s.st_ino);
  const std::string other = "JOURNAL_STREAM=" + std::to_string(s.st_dev) + ":" + std::to_string(s.st_ino + 1);
  const std::string missing = (d / "missing.toml").string();
  for (const auto& [env, prefix] :
       std::vector<std::pair<std::string, bool>>{{mine, true}, {other, false}, {"JOURNAL_STREAM=junk", false}}) {
    fs::remove(log);
    { std::FILE* f = std::fopen(log.c_str(), "w"); std::fclose(f); }
    struct stat s2 {};
    ::stat(log.c_str(), &s2);
    const std::string env_now =
        env == mine ? "JOURNAL_STREAM=" + std::to_string(s2.st_dev) + ":" + std::to_string(s2.st_ino) : env;
    ChildProcess task;
    ASSERT_TRUE(task.start({ACS_TASK_EXE, "--config", missing}, {env_now}, log.string()));
    int code = -1;
    ASSERT_TRUE(task.wait(15.0, code));
    EXPECT_EQ(code, 2);
    const std::string text = read_file(log.string());
    EXPECT_EQ(text.rfind(prefix ? "<3>acs_task: " : "acs_task: ", 0), 0u) << env_now << ": " << text;
    EXPECT_NE(text.find("missing.toml"), std::string::npos) << text;
  }
}

}  // namespace
