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

// Reads a whole file ("" if missing).
std::string read_file(const std::string& path);

}  // namespace acs::test
