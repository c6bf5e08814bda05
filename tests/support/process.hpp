// SPDX-License-Identifier: Apache-2.0
// Child processes for the integration tests: spawn, signal, wait with a timeout.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace acs::test {

class ChildProcess {
 public:
  ChildProcess() = default;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();  // kills (SIGKILL) and reaps a child still running

  // Starts argv[0] with the extra environment entries ("NAME=value"); stdout and stderr go
  // to log_path (appended) when it is not empty. Returns false if the spawn failed.
  bool start(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env,
             const std::string& log_path);
  // Waits up to timeout_s for the child to exit; returns true and sets exit_code (the exit
  // status, or 128 + signal) if it did.
  bool wait(double timeout_s, int& exit_code);
  bool signal(int sig) const;
  bool running();
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
};

// DDS isolation of a test run. Every test process gets a discovery tag of its own (Cyclone
// DDS <Discovery><Tag>: participants with different tags ignore each other, whatever their
// domain), made of the process id, the time and random bits, so two test runs on one machine
// (two users, two build folders, ctest -j) never see each other's traffic even on the same
// domain. Every DDS process a test starts must get dds_uri(): the tag is the same for all of
// them in one test process.
const std::string& run_tag();
// The CYCLONEDDS_URI value: file://xml_path, the tag fragment, then `extra` (more XML
// fragments, e.g. the security tests' port base), comma-separated.
std::string dds_uri(const std::string& xml_path, const std::string& extra = "");
// dds_uri() with another tag (tests that show two tags do not meet).
std::string dds_uri_with_tag(const std::string& xml_path, const std::string& tag,
                             const std::string& extra = "");

// Reads a whole file ("" if missing).
std::string read_file(const std::string& path);

}  // namespace acs::test
