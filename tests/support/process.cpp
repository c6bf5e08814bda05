// SPDX-License-Identifier: Apache-2.0
#include "process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <random>
#include <fstream>
#include <sstream>

extern char** environ;

namespace acs::test {

ChildProcess::~ChildProcess() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int st = 0;
    ::waitpid(pid_, &st, 0);
  }
}

bool ChildProcess::start(const std::vector<std::string>& argv,
                         const std::vector<std::string>& extra_env, const std::string& log_path) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    env.emplace_back(*e);
  }
  for (const std::string& x : extra_env) {
    const std::string name = x.substr(0, x.find('=') + 1);
    for (auto it = env.begin(); it != env.end();) {
      it = it->rfind(name, 0) == 0 ? env.erase(it) : it + 1;
    }
    env.push_back(x);
  }
  std::vector<char*> cargv;
  for (const std::string& a : argv) {
    cargv.push_back(const_cast<char*>(a.c_str()));
  }
  cargv.push_back(nullptr);
  std::vector<char*> cenv;
  for (const std::string& e : env) {
    cenv.push_back(const_cast<char*>(e.c_str()));
  }
  cenv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!log_path.empty()) {
    posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
  }
  const int rc = posix_spawn(&pid_, cargv[0], &fa, nullptr, cargv.data(), cenv.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    pid_ = -1;
    return false;
  }
  return true;
}

bool ChildProcess::wait(double timeout_s, int& exit_code) {
  if (pid_ <= 0) {
    return false;
  }
  timespec start{};
  clock_gettime(CLOCK_MONOTONIC, &start);
  while (true) {
    int st = 0;
    const pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      pid_ = -1;
      return true;
    }
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const double elapsed = static_cast<double>(now.tv_sec - start.tv_sec) +
                           1e-9 * static_cast<double>(now.tv_nsec - start.tv_nsec);
    if (elapsed > timeout_s) {
      return false;
    }
    const timespec pause{0, 5'000'000};
    nanosleep(&pause, nullptr);
  }
}

bool ChildProcess::signal(int sig) const { return pid_ > 0 && ::kill(pid_, sig) == 0; }

bool ChildProcess::running() {
  if (pid_ <= 0) {
    return false;
  }
  int st = 0;
  const pid_t r = ::waitpid(pid_, &st, WNOHANG);
  if (r == pid_) {
    pid_ = -1;
    return false;
  }
  return true;
}

const std::string& run_tag() {
  static const std::string tag = [] {
    std::random_device rd;
    timespec now{};
    clock_gettime(CLOCK_REALTIME, &now);
    char b[80];
    std::snprintf(b, sizeof b, "acs-test-%ld-%lx-%08x%08x", static_cast<long>(::getpid()),
                  static_cast<unsigned long>(now.tv_sec) ^ static_cast<unsigned long>(now.tv_nsec),
                  rd(), rd());
    return std::string(b);
  }();
  return tag;
}

std::string dds_uri_with_tag(const std::string& xml_path, const std::string& tag,
                             const std::string& extra) {
  std::string uri = "file://" + xml_path + ",<Discovery><Tag>" + tag + "</Tag></Discovery>";
  if (!extra.empty()) {
    uri += "," + extra;
  }
  return uri;
}

std::string dds_uri(const std::string& xml_path, const std::string& extra) {
  return dds_uri_with_tag(xml_path, run_tag(), extra);
}

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace acs::test
